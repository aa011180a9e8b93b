#include "demo.h"

#include <QCoreApplication>

#include "core/planning/target_sequence.h"
#include "main_window.h"

namespace cdhm::console {
namespace {
struct Stage {
  const char* preset;  // planning::presetSequence name, or nullptr
  int seconds;
  const char* caption;
};
// Captions are translated where they are shown (QCoreApplication::translate with this context).
const Stage kStages[] = {
    {nullptr, 3, QT_TRANSLATE_NOOP("Demo", "Pretension: each joint's three cables are pulled together to the target tension while the angle loop holds the arm straight.")},
    {"alpha-step", 6, QT_TRANSLATE_NOOP("Demo", "Single joint, α1 0→10° (paper Fig. 10b): cables #1 and #3 pull, #2 follows and keeps its elongation, so its tension is held without a force sensor.")},
    {"beta-step", 6, QT_TRANSLATE_NOOP("Demo", "Single joint, β1 0→10°: now #1 pulls and #2, #3 follow.")},
    {"sine", 26, QT_TRANSLATE_NOOP("Demo", "Single-joint trajectory (Fig. 10c): as the motion reverses, pullers and followers switch roles (watch the P/F letters under the gauges).")},
    {"six-joint", 14, QT_TRANSLATE_NOOP("Demo", "Six joints, each 0→10° in sequence (Fig. 11): a proximal joint's motion changes the paths of every distal cable; the law compensates it.")},
};
}  // namespace

Demo::Demo(session::Session& session, MainWindow& window, QObject* parent) : QObject(parent), m_session(session), m_window(window) {
  connect(&m_session, &session::Session::snapshotUpdated, this, &Demo::onSnapshot);
}

int Demo::stageCount() { return int(std::size(kStages)); }

void Demo::start() {
  m_running = true;
  m_stage = -1;
  m_stop_reason.clear();
  m_stops = m_session.snapshot().stops;
  next();
}

void Demo::stop() {
  if (!m_running) return;
  m_running = false;
  m_window.setCaption(QString());
}

void Demo::onSnapshot(const runtime::ArmSnapshot& s) {
  using S = runtime::State;
  if (!m_running) return;
  // A stop of the arm ends the demo: nothing it would do next starts after the acknowledge.
  if (s.stops != m_stops || s.state == S::kFault || s.state == S::kEStopped || s.state == S::kHolding) {
    m_stop_reason = tr("the arm was stopped (%1)").arg(session::Session::stateDisplayName(s.state));
  } else if (m_stage_has_sequence && s.targets_sequence.ended != m_sequence_ends &&
             s.targets_sequence.last_end != runtime::ArmSnapshot::SequenceState::End::kDone) {
    m_stop_reason = tr("its experiment was stopped (%1)").arg(session::Session::causeText(s.targets_sequence.last_cause.data()));
  }
  if (!m_stop_reason.isEmpty()) {
    stop();
    emit message(tr("Demo stopped: %1").arg(m_stop_reason));
    return;
  }
  // The stage's clock starts with its first snapshot, and starts over if the loop's does.
  if (m_stage_start_s < 0 || s.t_s < m_stage_start_s) m_stage_start_s = s.t_s;
  if (s.t_s - m_stage_start_s >= kStages[m_stage].seconds) next();
}

void Demo::next() {
  using K = runtime::Command::Kind;
  m_stage = (m_stage + 1) % int(std::size(kStages));
  const Stage& s = kStages[m_stage];
  m_window.setCaption(tr("Demo %1/%2 — %3").arg(m_stage + 1).arg(int(std::size(kStages))).arg(QCoreApplication::translate("Demo", s.caption)));
  const runtime::ArmSnapshot& snap = m_session.snapshot();
  m_sequence_ends = snap.targets_sequence.ended;
  m_stage_has_sequence = s.preset != nullptr;
  auto send = [&](runtime::Command c) {
    c.expect_stops = m_stops;  // refused if the arm was stopped since the demo started
    m_session.post(c);
  };
  if (m_stage == 0) {
    // Back to straight, then pretension and run (from the startup state; on a running arm the
    // pretension and the start are refused, and the straight targets are what is left).
    send(runtime::Command::of(K::kSetTargets));  // targets_rad are zero
    send(runtime::Command::of(K::kPretension));
    send(runtime::Command::of(K::kStart));
  } else {
    runtime::Command c = runtime::Command::of(K::kSequenceStart);
    planning::presetSequence(s.preset, c.targets_sequence);
    send(c);  // from the straight pose (targets_rad are zero)
  }
  m_stage_start_s = -1;
}

}  // namespace cdhm::console
