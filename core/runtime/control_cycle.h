#pragma once
// One control cycle, read → update → write, with the operating states of architecture.md. The
// threaded ControlLoop and the lockstep experiment runner both drive this same code.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>

#include "core/control/cable_controller.h"
#include "core/model/arm_model.h"
#include "core/model/event_ring.h"
#include "core/hw/arm.h"
#include "core/control/sensor_consistency.h"
#include "core/observer/observer.h"

namespace cdhm::env {
class Fixture;
}

namespace cdhm::runtime {

enum class State : std::uint8_t { kDisconnected, kConnected, kPretensioning, kReady, kRunning, kHolding, kFault, kEStopped };
const char* stateName(State s);

/// A change of state with its cause (architecture.md: every transition is an event).
struct Transition {
  State from = State::kDisconnected, to = State::kDisconnected;
  double t_s = 0;
  std::array<char, 120> cause{};
};

/// Owns the controller and the state machine for one Arm. Not thread-safe: one thread drives it.
class ControlCycle {
 public:
  ControlCycle(const model::ArmModel& model, hw::Arm& arm);

  // Operator actions; each returns false (and changes nothing) where the state does not allow it.
  bool connect(std::string& error);          ///< Disconnected → Connected
  /// Connected/Ready → Pretensioning; refused on an arm that does not measure tension
  /// (Arm::capabilities(): CAN), which is latched as found instead (latchWithoutPretension).
  bool beginPretension();
  bool start();                              ///< Ready/Holding → Running (or right after a pending latch)
  bool hold();                               ///< Running → Holding (every motor where it is)
  void emergencyStop();                      ///< any → EStopped, motors held where the next read finds them
  bool acknowledge();                        ///< Fault/EStopped → Ready (resynchronised); refused for
                                             ///< a fault that needs a reconnect (ArmFault::reconnect)
  /// Skips the pretension step: latches the state measured at the next cycle as the initial status
  /// (Connected → Ready at that cycle).
  bool latchWithoutPretension();

  /// Desired angles; each is clamped to ±soft limit. Returns how many were clamped. Ignored (0)
  /// while Fault or EStopped (acceptsTargets()): a stop is final until acknowledged.
  int setDesired(const Eigen::Ref<const Eigen::VectorXd>& desired_rad);
  void setParams(const model::ControllerParams& params) { m_controller.setParams(params); }
  /// The feed's setpoint, clamped to its travel; ignored while Fault or EStopped.
  void setFeedSetpoint(double feed_m);
  /// False while Fault or EStopped: targets and feed setpoints wait for the acknowledge.
  bool acceptsTargets() const { return m_state != State::kFault && m_state != State::kEStopped; }
  /// How many times the arm was stopped: transitions into Holding, Fault or EStopped. A stop holds
  /// every motor and the feed where they are and sets the desired angles to the measured pose (and
  /// the acknowledge does again), so nothing moves on by itself afterwards.
  std::uint64_t stopCount() const { return m_stops; }

  /// The virtual fixture (env/fixture.h; not owned, may be null): while Running, the targets and
  /// the feed setpoint reach the controller and the feed only as far as it admits them; where it
  /// refuses, the arm is held at the margin under control (fixture()->stops() counts, stopText()
  /// says why). Set before the arm runs; the same thread steps both.
  void setFixture(env::Fixture* fixture) { m_fixture = fixture; }
  /// The known solids (the environment file), for the observer's expected contacts. Not real-time.
  void setEnvironment(std::shared_ptr<const env::Environment> environment) { m_observer.setEnvironment(std::move(environment)); }
  /// The state observer (core/observer): updated every cycle once the initial status is latched.
  /// An unexpected contact holds the arm in that cycle (Holding, unless observer.on_contact is
  /// "report"); a cable that breaks, slips or passes max_tension_N faults it (Fault, kind kOther).
  const observer::Observer& observer() const { return m_observer; }
  void setObserverParams(const model::ObserverParams& params) { m_observer.setParams(params); }
  /// Wall time of the observer's last update (µs), and how many stops it caused.
  double observerCostUs() const { return m_observer_cost_us; }
  std::uint64_t observerStops() const { return m_observer_stops; }
  const env::Fixture* fixture() const { return m_fixture; }

  /// One cycle at time t with period dt. @note real-time safe.
  void step(double t_s, double dt_s);

  State state() const { return m_state; }
  const hw::ArmReading& reading() const { return m_reading; }
  const hw::ArmCommand& command() const { return m_command; }
  const control::CableController& controller() const { return m_controller; }
  const Eigen::VectorXd& desired() const { return m_desired; }
  const hw::ArmFault& lastFault() const { return m_fault; }
  /// θ_0: the angles of the last latch (the initial status the motors' travel is counted from).
  const Eigen::VectorXd& initialAngles() const { return m_theta0; }
  /// When the arm reported lastFault() (control time), or -1.
  double lastFaultTime() const { return m_fault_t_s; }
  /// The controller calls of the last step, in order, with those made between it and the step
  /// before (start, acknowledge): 'r' resync on the previous step's reading, 'R' resync on this
  /// step's reading, 'L' latch on this step's reading, 'T' pretension cycle, 'U' control cycle.
  /// NUL-terminated; "" when the step left the controller alone. For recordings and their replay.
  const char* controllerCalls() const { return m_calls.data(); }
  /// The desired angles the last step passed to the controller ('T': the pretension pose; 'U':
  /// the targets), or the targets when it made neither call.
  const Eigen::VectorXd& controllerDesired() const { return *m_controller_desired; }
  /// Whether the arm reports ground truth (a simulated arm): tensions are true values then.
  bool hasTruth() const { return m_capabilities.ground_truth; }
  const hw::ArmCapabilities& capabilities() const { return m_capabilities; }
  /// The transition numbered `next` (counting from 0), if there is one; advances `next`. Skips
  /// ahead past transitions overwritten in the 32-entry ring.
  bool takeTransition(std::uint64_t& next, Transition& out) const { return m_transitions.take(next, out); }
  /// The sensor-model consistency monitor, evaluated while Running (every 10 ms of control time).
  /// A drift is a warning; a sensor found stuck holds the arm (Fault, kind kSensor): the angle loop,
  /// blind on that axis, would drive the joint on past its limit.
  const control::SensorConsistency& sensorConsistency() const { return m_consistency; }
  /// A pretension step that has not reached its tension after this long faults the arm.
  static constexpr double kPretensionTimeoutS = 8.0;

 private:
  // The parts of step(), each real-time safe.
  void latchPending();
  /// θ_0 and the motors latched as the initial status (l_jm = 0) on this step's reading → Ready.
  void latchInitialStatus(const char* cause);
  void stepPretension(double t_s, double dt_s);
  void stepRunning(double t_s, double dt_s);
  /// The fixture's admission of this cycle's targets into the controller's and the feed's.
  void admitThroughFixture(double dt_s);
  void holdMotors();
  void desiredToPose();
  void transition(State to, const char* cause);
  void stepObserver(double t_s, double dt_s);
  void noteCall(char call);
  const model::ArmModel& m_arm;
  hw::Arm& m_hw;
  const hw::ArmCapabilities m_capabilities;  // asked once: they do not change while it is connected
  control::CableController m_controller;
  hw::ArmReading m_reading;
  hw::ArmCommand m_command;
  Eigen::VectorXd m_desired, m_hold_angles, m_pretension_pose;
  env::Fixture* m_fixture = nullptr;
  bool m_fixture_reset = true;  // admission starts from the measured pose at the next Running cycle
  double m_feed_target = 0;     // the feed setpoint asked for (the fixture admits it into m_command)
  State m_state = State::kDisconnected;
  hw::ArmFault m_fault;
  double m_fault_t_s = -1;
  bool m_first_read = true;
  bool m_hold_pending = false, m_pose_pending = false, m_latch_pending = false, m_start_pending = false;
  double m_pretension_started = -1, m_pretension_ok_since = -1;
  // Controller calls (controllerCalls()): those since the last step, and the last step's.
  std::array<char, 16> m_calls_pending{}, m_calls{};
  std::size_t m_calls_count = 0;
  bool m_in_step = false;  // between this step's read and its end
  const Eigen::VectorXd* m_controller_desired = &m_desired;
  // Sensor consistency: the monitor and the stretch model it is given (ε_ff, or ε_d per cable).
  control::SensorConsistency m_consistency;
  Eigen::VectorXd m_eps_model, m_theta0;  // θ_0: the angles of the last latch
  std::uint64_t m_consistency_seen = 0;  // sensor warnings looked at (a stuck one holds the arm)
  model::EventRing<Transition, 32> m_transitions;
  std::uint64_t m_stops = 0;
  observer::Observer m_observer;
  std::uint64_t m_observer_seen = 0, m_observer_stops = 0;
  double m_observer_cost_us = 0;
};

}  // namespace cdhm::runtime
