#include "core/session/session.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QJsonObject>
#include <QRegularExpression>
#include <cmath>
#include <thread>

#include "core/env/fixture.h"

namespace cdhm::session {

Session::Session(const model::ArmModel& model, const hw::ArmFactory& make_arm, QObject* parent)
    : QObject(parent),
      m_model(model),
      m_arm(make_arm(m_model)),
      m_cycle(std::make_unique<runtime::ControlCycle>(m_model, *m_arm)),
      m_loop(std::make_unique<runtime::ControlLoop>(m_model, *m_cycle, m_model.controller.rate_hz)) {
  connect(&m_timer, &QTimer::timeout, this, &Session::pull);
}

void Session::replaceArm(const hw::ArmFactory& make_arm) {
  stop();
  pull();  // the old arm's last transitions, for the log
  stopRecording();
  m_loop.reset();
  m_cycle.reset();
  m_arm->disconnect();  // before the new one: both may want the same interfaces
  m_arm.reset();
  m_arm = make_arm(m_model);
  m_cycle = std::make_unique<runtime::ControlCycle>(m_model, *m_arm);
  m_loop = std::make_unique<runtime::ControlLoop>(m_model, *m_cycle, m_model.controller.rate_hz);
  m_told_sequence_ends = m_told_stale = m_told_refused = 0;
  m_told_steer_stops = m_told_steer_clamps = m_told_steer_refusals = m_told_steer_ends = 0;
  m_told_steering = m_told_steer_timeout = false;
  m_told_fixture_stops = m_fixture ? m_fixture->stops() : 0;  // the fixture outlives the arm: told already
  attachEnvironment();
}

void Session::setEnvironment(std::shared_ptr<const env::Environment> environment) {
  stop();
  m_cycle->setFixture(nullptr);
  m_loop->setEnvironment(nullptr, nullptr);
  m_fixture.reset();
  m_clearance.reset();
  m_env = std::move(environment);
  if (m_env) {
    m_clearance = std::make_unique<env::Clearance>(*m_env, m_model);
    m_fixture = std::make_unique<env::Fixture>(*m_clearance, env::FixtureSettings{.margin_m = m_env->margin_m});
  }
  attachEnvironment();
  emit environmentChanged();
}

void Session::attachEnvironment() {
  m_cycle->setFixture(m_fixture.get());
  m_cycle->setEnvironment(m_env);  // the observer's known solids: a contact with one is expected
  m_loop->setEnvironment(m_clearance.get(), m_fixture.get());
}

Session::~Session() {
  stop();
  stopRecording();
}

bool Session::startRecording(const std::string& dir, std::string& error) {
  stopRecording();
  {
    std::lock_guard lock(m_recorder_mutex);
    m_recorder = std::make_unique<record::Recorder>(m_model);
  }
  const QJsonObject extra{{"controller", QJsonObject{{"k_theta_per_s", m_model.controller.k_theta_per_s},
                                                     {"k_eps_per_s", m_model.controller.k_eps_per_s},
                                                     {"rate_hz", m_model.controller.rate_hz}}},
                          {"simulated", m_arm->capabilities().ground_truth}};
  // An arm with bus traffic (CAN) records it too (can.log, from the arm's I/O thread).
  if (!m_recorder->start(dir, extra, error, m_arm->capabilities().traffic_log ? m_arm.get() : nullptr)) {
    emit eventLogged(tr("Recording not started: %1").arg(QString::fromStdString(error)));
    std::lock_guard lock(m_recorder_mutex);
    m_recorder.reset();
    return false;
  }
  m_loop->setSink(m_recorder.get());
  emit eventLogged(tr("Recording to %1").arg(QString::fromStdString(dir)));
  emit recordingChanged(QString::fromStdString(dir));
  return true;
}

void Session::stopRecording() {
  if (!m_recorder) return;
  // Said first, so that what writes into the recording from other threads (the tip camera's
  // snapshots) finishes while it is open.
  emit recordingChanged(QString());
  m_loop->detachSink();
  m_recorder->stop();
  const auto rows = m_recorder->rowsWritten(), dropped = m_recorder->dropped();
  emit eventLogged(tr("Recording stopped: %1 rows written, %2 dropped").arg(rows).arg(dropped));
  if (const auto& can = m_recorder->canLogTotals(); can.lines > 0)
    emit eventLogged(tr("CAN log of the recording: %1 frames").arg(can.lines));
  std::lock_guard lock(m_recorder_mutex);
  m_recorder.reset();
}

void Session::recordImage(double t_s, std::string jpeg) {
  std::lock_guard lock(m_recorder_mutex);
  if (m_recorder) m_recorder->image(t_s, std::move(jpeg));
}

bool Session::start(std::string& error, double refresh_hz) {
  if (m_loop->running()) return true;
  if (m_cycle->state() == runtime::State::kDisconnected) {
    if (!m_cycle->connect(error)) {
      emit eventLogged(tr("Connection failed: %1").arg(QString::fromStdString(error)));
      return false;
    }
    reportConnectNotes();
  }
  m_loop->start();
  m_timer.start(static_cast<int>(1000.0 / refresh_hz));
  return true;
}

bool Session::startServingEvents(std::string& error, double refresh_hz) {
  if (m_loop->running() || m_connecting) return m_loop->running();
  if (m_cycle->state() == runtime::State::kDisconnected) {
    // Nothing else touches the arm or its cycle until the thread is joined: the loop is not
    // running and the refresh timer is stopped (replaceArm and stop leave it so).
    m_connecting = true;
    QEventLoop wait;
    bool ok = false;
    std::string why;
    std::thread connecting([&] {
      ok = m_cycle->connect(why);
      QMetaObject::invokeMethod(&wait, &QEventLoop::quit, Qt::QueuedConnection);
    });
    wait.exec();
    connecting.join();
    m_connecting = false;
    if (!ok) {
      error = why;
      emit eventLogged(tr("Connection failed: %1").arg(QString::fromStdString(error)));
      return false;
    }
    reportConnectNotes();
  }
  return start(error, refresh_hz);
}

void Session::reportConnectNotes() {
  for (const std::string& note : m_arm->connectNotes()) emit eventLogged(QString::fromStdString(note));
}

void Session::stop() {
  m_timer.stop();
  m_loop->stop();
}

bool Session::post(const runtime::Command& command) {
  if (m_loop->post(command)) return true;
  emit eventLogged(tr("Command dropped: the control thread's queue is full"));
  return false;
}

void Session::emergencyStop() {
  m_loop->emergencyStop();
  emit eventLogged(tr("E-STOP pressed"));
}

bool Session::setTargets(const Eigen::Ref<const Eigen::VectorXd>& targets_rad) {
  runtime::Command c = runtime::Command::of(runtime::Command::Kind::kSetTargets);
  for (int k = 0; k < m_model.angles() && k < static_cast<int>(c.targets_rad.size()); ++k) c.targets_rad[k] = targets_rad[k];
  return post(c);
}

bool Session::startSequence(const planning::TargetSequence& sequence, const Eigen::Ref<const Eigen::VectorXd>& base_rad,
                            bool base_is_desired) {
  runtime::Command c = runtime::Command::of(runtime::Command::Kind::kSequenceStart);
  c.targets_sequence = sequence;
  c.base_is_desired = base_is_desired;
  for (int k = 0; k < m_model.angles() && k < base_rad.size() && k < static_cast<int>(c.targets_rad.size()); ++k)
    c.targets_rad[k] = base_rad[k];
  c.expect_stops = snapshot().stops;
  return post(c);
}

void Session::setPath(std::unique_ptr<planning::PathExecution> path) { m_loop->setPath(std::move(path)); }

QString Session::sensorName(int sensor) {
  return tr("joint %1 %2").arg(sensor / 2 + 1).arg(sensor % 2 == 0 ? QStringLiteral("\u03b1") : QStringLiteral("\u03b2"));
}

QString Session::stateDisplayName(runtime::State s) {
  switch (s) {
    case runtime::State::kDisconnected: return tr("Disconnected");
    case runtime::State::kConnected: return tr("Connected");
    case runtime::State::kPretensioning: return tr("Pretensioning");
    case runtime::State::kReady: return tr("Ready");
    case runtime::State::kRunning: return tr("Running");
    case runtime::State::kHolding: return tr("Holding");
    case runtime::State::kFault: return tr("Fault");
    case runtime::State::kEStopped: return tr("E-stopped");
  }
  return QString::fromUtf8(runtime::stateName(s));
}

QString Session::sequenceDisplayName(const std::string& name) {
  if (name == "alpha-step") return tr("Single-joint step (α1 0→10°)");
  if (name == "beta-step") return tr("Single-joint step (β1 0→10°)");
  if (name == "six-joint") return tr("Six-joint sequence (each 0→10°, 2 s apart)");
  if (name == "sine") return tr("Single-joint sine (α1 ±10°, 8 s)");
  if (name == "gen-step") return tr("Generator step");
  if (name == "gen-sine") return tr("Generator sine");
  return QString::fromStdString(name);
}

namespace {
// The fixed causes of control_cycle.cpp and control_loop.cpp (what the control thread says), for
// lupdate; translated where they are shown.
[[maybe_unused]] constexpr const char* kCauses[] = {
    QT_TRANSLATE_NOOP("Cause", "E-STOP"),
    QT_TRANSLATE_NOOP("Cause", "Hold"),
    QT_TRANSLATE_NOOP("Cause", "operator: stop"),
    QT_TRANSLATE_NOOP("Cause", "operator: new targets"),
    QT_TRANSLATE_NOOP("Cause", "operator: hold"),
    QT_TRANSLATE_NOOP("Cause", "operator: start"),
    QT_TRANSLATE_NOOP("Cause", "operator: acknowledge"),
    QT_TRANSLATE_NOOP("Cause", "operator: pretension"),
    QT_TRANSLATE_NOOP("Cause", "arm connected"),
    QT_TRANSLATE_NOOP("Cause", "another sequence was asked for"),
    QT_TRANSLATE_NOOP("Cause", "the arm is not running: start it first"),
    QT_TRANSLATE_NOOP("Cause", "a path is being traced: stop it first"),
    QT_TRANSLATE_NOOP("Cause", "initial status latched without pretension"),
    QT_TRANSLATE_NOOP("Cause", "pretension reached; initial status latched"),
    QT_TRANSLATE_NOOP("Cause", "the arm is not running: pretension and start it first"),
    QT_TRANSLATE_NOOP("Cause", "a target sequence is running: stop it first"),
    QT_TRANSLATE_NOOP("Cause", "steering is active: end it first"),
    QT_TRANSLATE_NOOP("Cause", "steering is moving the arm: release it before setting joint targets"),
    QT_TRANSLATE_NOOP("Cause", "steering moves the feed: end it before setting the feed"),
    QT_TRANSLATE_NOOP("Cause", "operator: new joint targets"),
    QT_TRANSLATE_NOOP("Cause", "operator: end"),
    QT_TRANSLATE_NOOP("Cause", "steering is moving the arm: release it before changing the mode"),
    QT_TRANSLATE_NOOP("Cause", "the new mode could not begin"),
    QT_TRANSLATE_NOOP("Cause", "operator: another mode"),
};
}  // namespace

QString Session::causeText(const char* cause) {
  const QString c = QString::fromUtf8(cause);
  if (c.startsWith(QLatin1String("fault: "))) return tr("fault: %1").arg(c.mid(7));
  // The observer's own causes (observer.cpp's texts), translated from their numbers.
  static const QRegularExpression contact(R"(^(un)?expected contact on link (\d+): ([\d.]+) N \(observer\)$)"),
      broke(R"(^cable (\d+) broke: (\d+) N of tension lost \(observer\)$)"),
      slipped(R"(^cable (\d+) slipped ([\d.]+) mm: (\d+) N of tension lost \(observer\)$)");
  if (const QRegularExpressionMatch m = contact.match(c); m.hasMatch())
    return (m.captured(1).isEmpty() ? tr("expected contact on link %1: %2 N (observer)") : tr("unexpected contact on link %1: %2 N (observer)"))
        .arg(m.captured(2), m.captured(3));
  if (const QRegularExpressionMatch m = broke.match(c); m.hasMatch())
    return tr("cable %1 broke: %2 N of tension lost (observer)").arg(m.captured(1), m.captured(2));
  if (const QRegularExpressionMatch m = slipped.match(c); m.hasMatch())
    return tr("cable %1 slipped %2 mm: %3 N of tension lost (observer)").arg(m.captured(1), m.captured(2), m.captured(3));
  return QCoreApplication::translate("Cause", cause);
}

QString Session::observerEventText(const observer::ObserverEvent& e) {
  using K = observer::ObserverEvent::Kind;
  const QString holds = e.holds ? tr("; the arm holds") : QString();
  switch (e.kind) {
    case K::kContact:
      return (e.expected ? tr("expected contact on link %1 (a known solid there): %2 N, direction (%3, %4, %5)%6")
                         : tr("unexpected contact on link %1: %2 N, direction (%3, %4, %5)%6"))
          .arg(e.link)
          .arg(e.force_N, 0, 'f', 1)
          .arg(e.direction.x(), 0, 'f', 2)
          .arg(e.direction.y(), 0, 'f', 2)
          .arg(e.direction.z(), 0, 'f', 2)
          .arg(holds);
    case K::kCableBreak:
      return tr("cable %1 broke: %2 N of tension lost%3").arg(e.cable + 1).arg(e.force_N, 0, 'f', 0).arg(holds);
    case K::kCableSlip:
      return tr("cable %1 slipped %2 mm: %3 N of tension lost%4").arg(e.cable + 1).arg(e.slip_mm, 0, 'f', 1).arg(e.force_N, 0, 'f', 0).arg(holds);
    case K::kOverTension:
      return tr("cable %1 at %2 N, beyond its safe load%3").arg(e.cable + 1).arg(e.force_N, 0, 'f', 0).arg(holds);
    case K::kSensor:
      return tr("observer: the %1 sensor disagrees with the cables (the consistency monitor judges it)").arg(sensorName(e.sensor));
  }
  return QString::fromUtf8(e.text.data());
}

QString Session::sensorWarningText(const control::SensorWarning& w) {
  const QString name = sensorName(w.sensor);
  switch (w.kind) {
    case control::SensorWarning::Kind::kDrift:
      return tr("sensor warning: %1 drifts: measured − implied %2° for %3 s")
          .arg(name)
          .arg(w.residual_deg, 0, 'f', 2)
          .arg(w.persisted_s, 0, 'f', 1);
    case control::SensorWarning::Kind::kStuck:
      return tr("sensor warning: %1 is stuck: its count did not change while the implied angle moved %2°")
          .arg(name)
          .arg(w.implied_move_deg, 0, 'f', 2);
    case control::SensorWarning::Kind::kCleared:
      return tr("sensor %1 consistent again (measured − implied %2°)").arg(name).arg(w.residual_deg, 0, 'f', 2);
  }
  return QString::fromUtf8(w.text.data());
}

void Session::pull() {
  runtime::Transition t;
  while (m_loop->takeTransition(t)) {
    const QString text = tr("t = %1 s: %2 → %3 (%4)")
                             .arg(t.t_s, 0, 'f', 2)
                             .arg(stateDisplayName(t.from), stateDisplayName(t.to), causeText(t.cause.data()));
    if (m_recorder) m_recorder->event(text.toStdString());
    emit eventLogged(text);
  }
  // Sensor-consistency warnings, for the log and the recording (a stuck sensor has also held the
  // arm: its fault comes as a transition above).
  control::SensorWarning w;
  while (m_loop->takeSensorWarning(w)) {
    const QString text = tr("t = %1 s: %2").arg(w.t_s, 0, 'f', 2).arg(sensorWarningText(w));
    if (m_recorder) m_recorder->event(text.toStdString());
    emit eventLogged(text);
  }
  // What the observer decided (a contact, a cable's fault; what held the arm comes as a
  // transition above too).
  observer::ObserverEvent oe;
  while (m_loop->takeObserverEvent(oe)) {
    const QString text = tr("t = %1 s: %2").arg(oe.t_s, 0, 'f', 2).arg(observerEventText(oe));
    if (m_recorder) m_recorder->event(text.toStdString());
    emit eventLogged(text);
    emit observerEvent(oe);
  }
  // A recording that failed (disk full, unwritable) says so once, and the loop goes on.
  if (m_recorder && !m_recorder->recording() && !m_recorder->error().empty()) {
    emit eventLogged(tr("Recording error: %1").arg(QString::fromStdString(m_recorder->error())));
    m_loop->detachSink();
    m_recorder.reset();
  }
  if (!m_loop->updateSnapshot()) return;
  reportSnapshotEvents(m_loop->snapshot());
  emit snapshotUpdated(m_loop->snapshot());
}

void Session::reportSnapshotEvents(const runtime::ArmSnapshot& s) {
  auto tell = [this](const QString& text) {
    if (m_recorder) m_recorder->event(text.toStdString());
    emit eventLogged(text);
  };
  // How the last target sequence ended (several in one refresh: the last one is told).
  const runtime::ArmSnapshot::SequenceState& q = s.targets_sequence;
  if (q.ended != m_told_sequence_ends) {
    m_told_sequence_ends = q.ended;
    const QString name = sequenceDisplayName(q.name.data());
    using End = runtime::ArmSnapshot::SequenceState::End;
    if (q.last_end == End::kDone) tell(tr("t = %1 s: %2 done after %3 s").arg(s.t_s, 0, 'f', 2).arg(name).arg(q.elapsed_s, 0, 'f', 2));
    else if (q.last_end == End::kCancelled)
      tell(tr("t = %1 s: %2 stopped at %3 s: %4").arg(s.t_s, 0, 'f', 2).arg(name).arg(q.elapsed_s, 0, 'f', 2).arg(causeText(q.last_cause.data())));
    else if (q.last_end == End::kRefused)
      tell(tr("t = %1 s: %2 refused: %3").arg(s.t_s, 0, 'f', 2).arg(name, causeText(q.last_cause.data())));
  }
  if (s.stale_commands != m_told_stale) {
    tell(tr("t = %1 s: %n command(s) asked before the last stop refused", nullptr, int(s.stale_commands - m_told_stale)).arg(s.t_s, 0, 'f', 2));
    m_told_stale = s.stale_commands;
  }
  if (s.refused_targets != m_told_refused) {
    tell(tr("t = %1 s: %n target(s) refused while stopped: acknowledge first", nullptr, int(s.refused_targets - m_told_refused)).arg(s.t_s, 0, 'f', 2));
    m_told_refused = s.refused_targets;
  }
  // The virtual fixture: each approach it stopped, with the part, the solid and the distance.
  if (s.clearance.fixture_stops != m_told_fixture_stops) {
    m_told_fixture_stops = s.clearance.fixture_stops;
    tell(tr("t = %1 s: virtual fixture: %2").arg(s.t_s, 0, 'f', 2).arg(QString::fromUtf8(s.clearance.fixture_text.data())));
  }
  // Steering: its begin, stops (with the reason), clamps, refusals, a lost input and its end.
  const runtime::ArmSnapshot::SteerState& st = s.steer;
  if (st.active && (!m_told_steering || st.mode != m_told_steer_mode)) {
    using Mode = runtime::ArmSnapshot::SteerState::Mode;
    if (st.mode == Mode::kFollow)
      tell(tr("t = %1 s: steering began at feed %2 mm (curvature limit %3 deg/m)")
               .arg(s.t_s, 0, 'f', 2).arg(1000.0 * st.feed_begin_m, 0, 'f', 1).arg(st.curvature_limit_per_m * 180.0 / 3.14159265358979, 0, 'f', 1));
    else
      tell(tr("t = %1 s: %2 began at feed %3 mm").arg(s.t_s, 0, 'f', 2)
               .arg(st.mode == Mode::kPoint ? tr("tip pointing") : tr("Cartesian jog")).arg(1000.0 * s.feed_m, 0, 'f', 1));
    m_told_steer_mode = st.mode;
  }
  m_told_steering = st.active;
  if (st.stops != m_told_steer_stops) {
    tell(tr("t = %1 s: steering: the feed stopped: %2").arg(s.t_s, 0, 'f', 2).arg(QString::fromUtf8(st.last_stop.data())));
    m_told_steer_stops = st.stops;
  }
  if (st.clamps != m_told_steer_clamps) {
    tell(tr("t = %1 s: steering: the curvature asked for is beyond what the joints can follow: clamped to %2 deg/m")
             .arg(s.t_s, 0, 'f', 2).arg(st.curvature_limit_per_m * 180.0 / 3.14159265358979, 0, 'f', 1));
    m_told_steer_clamps = st.clamps;
  }
  if (st.refusals != m_told_steer_refusals) {
    tell(tr("t = %1 s: steering refused: %2").arg(s.t_s, 0, 'f', 2).arg(causeText(st.refusal.data())));
    m_told_steer_refusals = st.refusals;
  }
  if (st.input_timed_out && !m_told_steer_timeout)
    tell(tr("t = %1 s: steering: no input for %2 s: released, the feed stops").arg(s.t_s, 0, 'f', 2).arg(runtime::SteerSource::kInputTimeout_s));
  m_told_steer_timeout = st.input_timed_out;
  if (st.ended != m_told_steer_ends) {
    tell(tr("t = %1 s: steering ended: %2").arg(s.t_s, 0, 'f', 2).arg(causeText(st.end_cause.data())));
    m_told_steer_ends = st.ended;
  }
  if (s.refused_pretensions != m_told_pretensions) {
    tell(tr("t = %1 s: pretension refused: this arm reports no cable tension (its arm file has no "
            "motors.current); pretension it beforehand, and enabling latches it as found").arg(s.t_s, 0, 'f', 2));
    m_told_pretensions = s.refused_pretensions;
  }
}

}  // namespace cdhm::session
