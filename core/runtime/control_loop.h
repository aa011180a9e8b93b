#pragma once
// The control thread (architecture.md): read → update → write at a fixed rate, sleeping to absolute
// deadlines, counting overruns and measuring jitter; or the same loop on simulated time (lockstep).
// Other threads talk to it only through a bounded command queue, an e-stop flag and the newest
// snapshot.

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "core/model/kinematics.h"
#include "core/runtime/arm_snapshot.h"
#include "core/runtime/control_cycle.h"
#include "core/runtime/latest_value_box.h"
#include "core/runtime/spsc_queue.h"
#include "core/runtime/steer_source.h"

namespace cdhm::runtime {

class CycleSink;
struct CycleRecord;

class ControlLoop {
 public:
  /// The loop drives `cycle` (which owns the controller and talks to the Arm). Not started.
  ControlLoop(const model::ArmModel& model, ControlCycle& cycle, double rate_hz);
  /// Stops and joins the thread.
  ~ControlLoop();
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  /// Starts the real-time thread: cycle k starts at start + k·period (steady clock).
  void start();
  /// Stops the thread (the arm keeps the last setpoints) and joins it.
  void stop();
  bool running() const { return m_thread.joinable(); }

  /// Lockstep: runs `cycles` cycles on simulated time in the calling thread, as fast as the CPU
  /// allows; deterministic. Not while the thread runs.
  void runLockstep(long cycles);

  /// Any thread except the loop's: queue a command. False when the queue is full (nothing blocks).
  bool post(const Command& command) { return m_commands.push(command); }
  /// Any thread: e-stop, seen at the start of the next cycle whatever is queued.
  void emergencyStop() { m_estop.store(true, std::memory_order_release); }

  /// One reader thread (the GUI's): the next state transition, in order, if there is one.
  bool takeTransition(Transition& out) { return m_transitions.pop(out); }
  /// One reader thread (the GUI's): the next sensor-consistency warning, in order, if there is one.
  bool takeSensorWarning(control::SensorWarning& out) { return m_sensor_warnings.pop(out); }
  /// One reader thread (the GUI's): the next event the observer decided, in order, if there is one.
  bool takeObserverEvent(observer::ObserverEvent& out) { return m_observer_events.pop(out); }
  /// One reader thread (the GUI's): takes the newest snapshot if there is one.
  bool updateSnapshot() { return m_box.update(); }
  const ArmSnapshot& snapshot() const { return m_box.read(); }

  double period() const { return m_period; }

  /// Before start(): the environment's clearance, computed for the measured body every cycle into
  /// the snapshot, and the fixture the cycle admits its targets through (ControlCycle::setFixture;
  /// either may be null). Both are the caller's and outlive the loop's use of them.
  void setEnvironment(env::Clearance* clearance, const env::Fixture* fixture) {
    m_clearance = clearance;
    m_fixture = fixture;
  }

  /// Any thread but the loop's: the path to trace from the next cycle on (built and checked by the
  /// caller: PathExecution's constructor is not real-time), or nullptr to drop it. The previous one
  /// is returned once the loop no longer uses it (the caller destroys it, off the loop's thread).
  /// While the arm is not Running a moving path is paused; kPathStart starts it from the arm's
  /// present angles (refused far from its first pose: snapshot().path.refusal says why).
  std::unique_ptr<planning::PathExecution> setPath(std::unique_ptr<planning::PathExecution> path);

  /// Any thread: from the next cycle on, every cycle's record goes to `sink` (a recording; the
  /// first one with the controller's state after it, for the replay).
  void setSink(CycleSink* sink) {
    m_capture_state.store(true);
    m_sink.store(sink);
  }
  /// Any thread but the loop's: detaches the sink and returns once the loop no longer uses it (it
  /// may then be destroyed).
  void detachSink();

 private:
  void threadMain();
  void cycleOnce(double t_s);
  void applyCommands();
  void publish(double t_s);
  void recordTiming(double t_s, double lateness_s, double cycle_time_s);

  const model::ArmModel& m_arm;
  ControlCycle& m_cycle;
  double m_period;
  long m_sim_cycle = 0;
  std::thread m_thread;
  std::atomic<bool> m_stop{false}, m_estop{false};
  SpscQueue<Command> m_commands{64};
  SpscQueue<Transition> m_transitions{256};
  std::uint64_t m_next_transition = 0;
  SpscQueue<control::SensorWarning> m_sensor_warnings{64};
  std::uint64_t m_next_sensor_warning = 0;
  SpscQueue<observer::ObserverEvent> m_observer_events{64};
  std::uint64_t m_next_observer_event = 0;
  Command m_scratch;
  Eigen::VectorXd m_targets;
  LatestValueBox<ArmSnapshot> m_box;
  model::ArmPose m_pose;
  env::Clearance* m_clearance = nullptr;
  const env::Fixture* m_fixture = nullptr;
  env::ArmBody m_body;
  void publishClearance(ArmSnapshot& s);
  void pauseSourcesAtTheFixture();
  std::uint64_t m_fixture_stops_seen = 0;
  // Motion sources (architecture.md: everything that moves the arm over time is owned by the
  // cycle): the path of setPath, the target sequence of kSequenceStart and steering (kSteerBegin).
  // Each cycle they set the targets while Running, one at a time; the cycle that leaves Running (a
  // stop) ends them all.
  void stepSources();
  void endSources();
  void startSequence(const Command& c);
  void endSequence(ArmSnapshot::SequenceState::End how, const char* cause);
  bool refuseStale(const Command& c);
  // A path feeding, reversing, paused or still braking.
  bool pathMoving() const;
  planning::TargetSequence m_seq;
  bool m_seq_active = false;
  long m_seq_cycles = 0;  // cycles since its start: its time is m_seq_cycles · period (no drift)
  Eigen::VectorXd m_seq_base, m_seq_out;
  ArmSnapshot::SequenceState m_seq_state;
  std::uint32_t m_stale_commands = 0, m_refused_targets = 0, m_refused_pretensions = 0;
  std::atomic<planning::PathExecution*> m_path_next{nullptr};
  std::atomic<bool> m_path_swap{false};
  std::atomic<int> m_path_users{0};
  planning::PathExecution* m_path = nullptr;  // the loop's; owned by m_path_owner
  std::unique_ptr<planning::PathExecution> m_path_owner, m_retired_path;
  ArmSnapshot::PathState m_path_state;
  SteerSource m_steer;
  std::atomic<CycleSink*> m_sink{nullptr};
  std::atomic<int> m_sink_users{0};
  std::unique_ptr<CycleRecord> m_record;  // the cycle's one record, preallocated (it is large)
  std::vector<double> m_controller_state;  // preallocated: CableController::saveState's
  std::atomic<bool> m_capture_state{false};
  LoopStats m_stats;
  // Timing window (preallocated ring) for the percentiles.
  std::vector<double> m_lateness, m_sorted;
  std::size_t m_window_pos = 0, m_window_fill = 0;
  double m_window_start_s = 0;
  std::uint64_t m_window_cycles = 0;
  std::uint64_t m_sequence = 0;
};

}  // namespace cdhm::runtime
