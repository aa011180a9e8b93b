#pragma once
// A running connection to one arm for a front end (the console, tests): owns the Arm, the control
// cycle and the control thread, and turns snapshots into Qt signals on the owner's thread.
// QtCore only. The GUI never calls the controller: it posts Commands and reads snapshots.

#include <QObject>
#include <QTimer>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "core/model/arm_model.h"
#include "core/hw/arm.h"
#include "core/runtime/arm_snapshot.h"
#include "core/runtime/control_cycle.h"
#include "core/runtime/control_loop.h"
#include "core/record/recorder.h"

namespace cdhm::env {
class Fixture;
}

namespace cdhm::session {

class Session : public QObject {
  Q_OBJECT
 public:
  /// A session for `model` on the arm `make_arm` builds; nothing runs until start().
  Session(const model::ArmModel& model, const hw::ArmFactory& make_arm, QObject* parent = nullptr);
  ~Session() override;

  /// Another arm for the same model (the console's Arm menu): stops the control thread and any
  /// recording, destroys the present arm (a CanArm disables its drives and closes its interfaces),
  /// and builds the one `make_arm` makes. Everything starts over as at construction: Disconnected,
  /// no target, gain, latch or motion carried over; start() connects the new arm. `make_arm` must
  /// not throw.
  void replaceArm(const hw::ArmFactory& make_arm);

  /// The place the arm works in (docs/environments.md), before start(): every cycle the measured
  /// body's clearance goes into the snapshot, and the virtual fixture admits every motion source's
  /// targets (held at the margin, told in the event log). Kept across replaceArm(); null: none.
  /// The simulated arm's factory takes it separately (sim::simulatedArmFactory).
  void setEnvironment(std::shared_ptr<const env::Environment> environment);
  const std::shared_ptr<const env::Environment>& environment() const { return m_env; }

  /// Connects the arm and starts the control thread; pulls snapshots at `refresh_hz` (GUI rate).
  /// Returns false with a message when the arm does not connect.
  bool start(std::string& error, double refresh_hz = 30.0);
  /// The same, with the connect on a thread of its own while the calling thread goes on handling
  /// its events (a local event loop): the console's window stays responsive for as long as a CAN
  /// arm takes to connect, up to its timeouts. Meanwhile connecting() is true and replaceArm() and
  /// another start must not be called (the console's ArmConnection refuses them).
  bool startServingEvents(std::string& error, double refresh_hz = 30.0);
  bool connecting() const { return m_connecting; }
  void stop();

  /// Queues a command for the control thread; false (and an event) when the queue is full.
  bool post(const runtime::Command& command);
  /// E-stop: seen by the control thread at its next cycle, whatever is queued.
  void emergencyStop();
  /// Convenience: desired angles (rad, [α1, β1, …]); clamped to the soft limits by the loop.
  bool setTargets(const Eigen::Ref<const Eigen::VectorXd>& targets_rad);
  /// A target sequence (a preset, the generator) for the control thread, from `base_rad` or around
  /// the desired angles it has then. Sent with the stop count of the newest snapshot pulled: if the
  /// arm was stopped after that, the control thread refuses it (nothing asked before a stop acts
  /// after it).
  bool startSequence(const planning::TargetSequence& sequence, const Eigen::Ref<const Eigen::VectorXd>& base_rad, bool base_is_desired);
  /// Steering live (steer_source.h): begins from the present targets and feed; the operator's
  /// command now (send it on every change and at least every 0.1 s while the dead-man is held: the
  /// loop releases after SteerSource::kInputTimeout_s without one); releases and ends at rest.
  bool beginSteering(runtime::ArmSnapshot::SteerState::Mode mode = runtime::ArmSnapshot::SteerState::Mode::kFollow) {
    runtime::Command c = runtime::Command::of(runtime::Command::Kind::kSteerBegin);
    c.steer_mode = static_cast<std::uint8_t>(mode);
    return post(c);
  }
  bool steer(const planning::SteerCommand& command) {
    runtime::Command c = runtime::Command::of(runtime::Command::Kind::kSteerInput);
    c.steer = command;
    return post(c);
  }
  /// The tip's command in pointing ((0, yaw, pitch) rad/s) or jog (m/s in the base frame) mode.
  bool moveTip(const Eigen::Vector3d& command) {
    runtime::Command c = runtime::Command::of(runtime::Command::Kind::kSteerInput);
    c.tip_command = {command.x(), command.y(), command.z()};
    return post(c);
  }
  bool endSteering() { return post(runtime::Command::of(runtime::Command::Kind::kSteerEnd)); }
  /// Ends the running target sequence (the arm keeps its present targets).
  bool stopSequence() { return post(runtime::Command::of(runtime::Command::Kind::kSequenceStop)); }
  /// The path the control thread traces on the path commands (ControlLoop::setPath): built for
  /// model() and checked by the caller; nullptr drops it. The previous one is destroyed here, on the
  /// caller's thread. A new arm (replaceArm) starts without a path.
  void setPath(std::unique_ptr<planning::PathExecution> path);

  /// Records every cycle to `dir` (recorder.h) until stopRecording(), on a CAN arm with its CAN
  /// traffic (can.log). False with `error` when the directory or its files cannot be written; the
  /// loop is not affected either way.
  bool startRecording(const std::string& dir, std::string& error);
  void stopRecording();
  /// The recorder while recording (rows written, dropped, a write error), else nullptr.
  const record::Recorder* recorder() const { return m_recorder && m_recorder->recording() ? m_recorder.get() : nullptr; }
  /// Any thread: a tip-camera image (JPEG) for the recording's MCAP file (Recorder::image).
  void recordImage(double t_s, std::string jpeg);

  const model::ArmModel& model() const { return m_model; }
  /// The newest snapshot pulled (GUI thread).
  const runtime::ArmSnapshot& snapshot() const { return m_loop->snapshot(); }
  /// Ground truth of a simulated arm (nullptr on hardware). Read only from the GUI thread for
  /// display; the values may be one cycle old.
  const hw::ArmTruth* truth() const { return m_arm->truth(); }
  /// What the present arm can do (pretension, ground truth): what the panels offer follows it.
  hw::ArmCapabilities capabilities() const { return m_arm->capabilities(); }

  /// "joint 3 β" for sensor index 5, translated.
  static QString sensorName(int sensor);
  /// A state's name, translated ("Running", "运行中").
  static QString stateDisplayName(runtime::State s);
  /// A target sequence's name for the operator ("six-joint" → "Six-joint sequence (each 0→10°, 2 s
  /// apart)"), translated; an unknown name as it is.
  static QString sequenceDisplayName(const std::string& name);
  /// A cause the control thread gives in English (a stop, a refusal), translated where it is one of
  /// the fixed ones; "fault: …" keeps the fault's own text after the translated word.
  static QString causeText(const char* cause);
  /// The event-log text of a sensor-consistency warning, translated.
  static QString sensorWarningText(const control::SensorWarning& w);
  /// The event-log text of what the observer decided (a contact, a cable's fault), translated:
  /// "unexpected contact on link 6: 8.6 N toward −y; the arm holds".
  static QString observerEventText(const observer::ObserverEvent& e);

 signals:
  /// A newer snapshot is available (emitted at most at the refresh rate).
  void snapshotUpdated(const cdhm::runtime::ArmSnapshot& snapshot);
  /// A state transition or another event for the log, with its cause.
  void eventLogged(const QString& text);
  /// The observer decided something (also logged, as observerEventText): the status bar's
  /// indicator keeps the last one.
  void observerEvent(const cdhm::observer::ObserverEvent& event);
  /// setEnvironment() changed it (the view draws the new one).
  void environmentChanged();
  /// A recording started into `dir`, or (empty) stopped: what the console adds to it follows (the
  /// tip camera's snapshots).
  void recordingChanged(const QString& dir);

 private:
  // The arm's connectNotes() to the event log, after a connect.
  void reportConnectNotes();
  void pull();
  void reportSnapshotEvents(const runtime::ArmSnapshot& s);
  void attachEnvironment();  // the clearance and fixture to the present cycle and loop
  model::ArmModel m_model;
  // What of the snapshot's counters the log has told (reset with the arm: a new loop counts from 0).
  std::uint32_t m_told_sequence_ends = 0, m_told_stale = 0, m_told_refused = 0, m_told_pretensions = 0;
  std::uint32_t m_told_steer_stops = 0, m_told_steer_clamps = 0, m_told_steer_refusals = 0, m_told_steer_ends = 0;
  bool m_told_steering = false, m_told_steer_timeout = false;
  std::uint64_t m_told_fixture_stops = 0;
  runtime::ArmSnapshot::SteerState::Mode m_told_steer_mode = runtime::ArmSnapshot::SteerState::Mode::kFollow;
  std::unique_ptr<record::Recorder> m_recorder;  // before the loop: it outlives the loop's use of it
  std::mutex m_recorder_mutex;  // m_recorder made and dropped against recordImage's threads
  std::shared_ptr<const env::Environment> m_env;  // and its clearance and fixture, before the loop too
  std::unique_ptr<env::Clearance> m_clearance;
  std::unique_ptr<env::Fixture> m_fixture;
  // The arm and what drives it, rebuilt together by replaceArm() (destroyed loop first).
  std::unique_ptr<hw::Arm> m_arm;
  std::unique_ptr<runtime::ControlCycle> m_cycle;
  std::unique_ptr<runtime::ControlLoop> m_loop;
  QTimer m_timer;
  bool m_connecting = false;
};

}  // namespace cdhm::session
