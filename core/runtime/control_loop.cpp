#include "core/runtime/control_loop.h"

#include "core/env/fixture.h"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/runtime/pacer.h"
#include "core/runtime/cycle_record.h"
#include "core/runtime/cycle_sink.h"

namespace cdhm::runtime {
namespace {
constexpr std::size_t kWindow = 1024;  // cycles in the timing window
}

ControlLoop::ControlLoop(const model::ArmModel& model, ControlCycle& cycle, double rate_hz)
    : m_arm(model),
      m_cycle(cycle),
      m_period(1.0 / rate_hz),
      m_targets(Eigen::VectorXd::Zero(model.angles())),
      m_box(ArmSnapshot(model)),
      m_steer(model, 1.0 / rate_hz),
      m_lateness(kWindow, 0.0),
      m_sorted(kWindow, 0.0) {
  m_stats.period_s = m_period;
  m_pose.resize(model.joints());
  m_seq_base.setZero(model.angles());
  m_seq_out.setZero(model.angles());
  if (!fitsCycleRecord(model))  // geometry.joints is at most 64 (validateGeometry): they all fit
    throw std::invalid_argument("ControlLoop: the arm has more joints than a cycle record holds");
  m_record = std::make_unique<CycleRecord>();
  m_controller_state.resize(m_cycle.controller().stateSize());
}

ControlLoop::~ControlLoop() { stop(); }

void ControlLoop::detachSink() {
  m_sink.store(nullptr);
  // Any cycle that took the old pointer finishes with it; later ones see nullptr.
  while (m_sink_users.load() != 0) std::this_thread::yield();
}

void ControlLoop::start() {
  if (m_thread.joinable()) return;
  m_stop.store(false);
  m_thread = std::thread([this] { threadMain(); });
}

void ControlLoop::stop() {
  m_stop.store(true);
  if (m_thread.joinable()) m_thread.join();
}

void ControlLoop::runLockstep(long cycles) {
  for (long k = 0; k < cycles; ++k) {
    cycleOnce(m_sim_cycle * m_period);
    recordTiming(m_sim_cycle * m_period, 0.0, 0.0);
    publish(m_sim_cycle * m_period);
    ++m_sim_cycle;
  }
}

void ControlLoop::threadMain() {
  pthread_setname_np(pthread_self(), "cdhm-control");  // for top -H and the benchmarks' breakdown
  // The slots, the overrun rule and real-time priority where the process may have it (a robot
  // console usually may; otherwise the default scheduler, said in the statistics): pacer.h.
  Pacer pacer(m_period, true);
  m_stats.realtime_priority = pacer.realtimePriority();
  m_window_start_s = 0;
  for (long k = 0; !m_stop.load(std::memory_order_acquire);) {
    pacer.waitFor(k);
    const auto begin = Pacer::Clock::now();
    const double t = std::chrono::duration<double>(begin - pacer.start()).count();
    cycleOnce(t);
    const auto end = Pacer::Clock::now();
    recordTiming(t, std::chrono::duration<double>(begin - pacer.slotStart(k)).count(),
                 std::chrono::duration<double>(end - begin).count());
    publish(t);
    k = pacer.next(k);
    m_stats.overruns = static_cast<std::uint64_t>(pacer.overruns());
  }
}

bool ControlLoop::refuseStale(const Command& c) {
  // Asked before a stop that has happened since: it does not act after the stop. (E-STOP and Hold
  // are never stale.)
  if (c.expect_stops == Command::kAnyStops || c.expect_stops == m_cycle.stopCount()) return false;
  if (c.kind == Command::Kind::kEStop || c.kind == Command::Kind::kHold) return false;
  ++m_stale_commands;
  return true;
}

void ControlLoop::applyCommands() {
  using K = Command::Kind;
  if (m_estop.exchange(false, std::memory_order_acq_rel)) m_cycle.emergencyStop();
  while (m_commands.pop(m_scratch)) {
    if (refuseStale(m_scratch)) continue;
    switch (m_scratch.kind) {
      case K::kPretension:
        if (!m_cycle.capabilities().measures_tension) ++m_refused_pretensions;  // said by the session
        else m_cycle.beginPretension();
        break;
      case K::kLatch: m_cycle.latchWithoutPretension(); break;
      case K::kStart: m_cycle.start(); break;
      case K::kHold: m_cycle.hold(); break;
      case K::kEStop: m_cycle.emergencyStop(); break;
      case K::kAcknowledge: m_cycle.acknowledge(); break;
      case K::kSetTargets:
        if (!m_cycle.acceptsTargets()) {
          ++m_refused_targets;
          break;
        }
        if (m_steer.moving()) {
          m_steer.refuse("steering is moving the arm: release it before setting joint targets");
          break;
        }
        m_steer.end("operator: new joint targets");
        // The operator's own targets take over from a running sequence.
        if (m_seq_active) endSequence(ArmSnapshot::SequenceState::End::kCancelled, "operator: new targets");
        for (int k = 0; k < m_arm.angles(); ++k) m_targets[k] = m_scratch.targets_rad[k];
        m_cycle.setDesired(m_targets);
        break;
      case K::kSetParams: m_cycle.setParams(m_scratch.params); break;
      case K::kSetFeed:
        if (!m_cycle.acceptsTargets()) ++m_refused_targets;
        else if (m_steer.active()) m_steer.refuse("steering moves the feed: end it before setting the feed");
        else m_cycle.setFeedSetpoint(m_scratch.feed_m);
        break;
      case K::kSteerBegin:
        m_steer.begin(m_cycle,
                      m_seq_active ? "a target sequence is running: stop it first"
                      : pathMoving() ? "a path is being traced: stop it first" : nullptr,
                      static_cast<SteerSource::Mode>(std::min<int>(m_scratch.steer_mode, 2)));
        break;
      case K::kSteerInput:
        m_steer.input(m_scratch.steer, Eigen::Vector3d(m_scratch.tip_command[0], m_scratch.tip_command[1], m_scratch.tip_command[2]));
        break;
      case K::kSteerEnd: m_steer.end("operator: end"); break;
      case K::kSequenceStart: startSequence(m_scratch); break;
      case K::kSequenceStop:
        if (m_seq_active) endSequence(ArmSnapshot::SequenceState::End::kCancelled, "operator: stop");
        break;
      case K::kPathStart:
        if (m_path) {
          std::string why;  // allocates only to say why a start is refused (not a cycle's work)
          if (m_cycle.state() != State::kRunning) {
            why = "the arm is not running: pretension and start it first";
          } else if (m_seq_active) {
            why = std::string("the sequence ") + m_seq.name.data() + " is running: stop it first";
          } else if (m_steer.active()) {
            why = "steering is active: end it first";
          } else if (!m_path->start(m_cycle.reading().angles_rad, why)) {
          } else {
            break;
          }
          ++m_path_state.refusals;
          std::snprintf(m_path_state.refusal.data(), m_path_state.refusal.size(), "%s", why.c_str());
        }
        break;
      case K::kPathPause: if (m_path) m_path->pause(); break;
      case K::kPathResume: if (m_path) m_path->resume(); break;
      case K::kPathReverse: if (m_path) m_path->reverse(); break;
      case K::kPathStop: if (m_path) m_path->stop(); break;
    }
  }
}

void ControlLoop::startSequence(const Command& c) {
  using End = ArmSnapshot::SequenceState::End;
  const planning::TargetSequence& seq = c.targets_sequence;
  if (c.base_is_desired) m_seq_base = m_cycle.desired();
  else
    for (int k = 0; k < m_arm.angles(); ++k) m_seq_base[k] = c.targets_rad[k];
  // Refusals allocate their message (not a cycle's work: a command's).
  std::string why;
  if (m_cycle.state() != State::kRunning) why = "the arm is not running: start it first";
  else if (pathMoving()) why = "a path is being traced: stop it first";
  else if (m_steer.active()) why = "steering is active: end it first";
  else why = seq.check(m_arm.angles(), m_cycle.controller().params().soft_limit_rad, m_seq_base);
  if (m_seq_active) endSequence(End::kCancelled, "another sequence was asked for");
  m_seq_state.name = seq.name;
  if (!why.empty()) {
    m_seq_state.elapsed_s = 0;
    m_seq_state.duration_s = seq.duration_s;
    m_seq_state.last_end = End::kRefused;
    std::snprintf(m_seq_state.last_cause.data(), m_seq_state.last_cause.size(), "%s", why.c_str());
    ++m_seq_state.ended;
    return;
  }
  m_seq = seq;
  m_seq_active = true;
  m_seq_cycles = 0;
  m_seq_state.active = true;
  m_seq_state.elapsed_s = 0;
  m_seq_state.duration_s = seq.duration_s;
}

bool ControlLoop::pathMoving() const {
  const planning::PathPhase ph = m_path ? m_path->phase() : planning::PathPhase::kIdle;
  return ph == planning::PathPhase::kFeedingIn || ph == planning::PathPhase::kReversing || ph == planning::PathPhase::kPaused ||
         (ph == planning::PathPhase::kStopped && m_path->feedSpeed() != 0.0);
}

void ControlLoop::endSequence(ArmSnapshot::SequenceState::End how, const char* cause) {
  if (!m_seq_active) return;
  m_seq_active = false;
  m_seq_state.active = false;
  m_seq_state.name = m_seq.name;
  m_seq_state.last_end = how;
  std::snprintf(m_seq_state.last_cause.data(), m_seq_state.last_cause.size(), "%s", cause);
  ++m_seq_state.ended;
}

std::unique_ptr<planning::PathExecution> ControlLoop::setPath(std::unique_ptr<planning::PathExecution> path) {
  if (!running()) {
    // No loop thread: swap here (lockstep use, or before start()).
    std::unique_ptr<planning::PathExecution> old = std::move(m_path_owner);
    m_path_owner = std::move(path);
    m_path = m_path_owner.get();
    return old;
  }
  // Hand the new one over and wait for the loop to take it (one cycle); it hands the old one back.
  m_path_next.store(path.release(), std::memory_order_release);
  m_path_swap.store(true, std::memory_order_release);
  while (m_path_swap.load(std::memory_order_acquire) && running()) std::this_thread::yield();
  if (m_path_swap.exchange(false)) {  // the loop stopped meanwhile: swap here
    planning::PathExecution* next = m_path_next.exchange(nullptr);
    std::unique_ptr<planning::PathExecution> old = std::move(m_path_owner);
    m_path_owner.reset(next);
    m_path = next;
    return old;
  }
  return std::move(m_retired_path);
}

void ControlLoop::stepSources() {
  if (m_path_swap.load(std::memory_order_acquire)) {
    m_retired_path = std::move(m_path_owner);
    m_path_owner.reset(m_path_next.exchange(nullptr, std::memory_order_acq_rel));
    m_path = m_path_owner.get();
    const std::uint32_t refusals = m_path_state.refusals;  // counts on across paths: readers compare it
    m_path_state = {};
    m_path_state.refusals = refusals;
    m_path_swap.store(false, std::memory_order_release);
  }
  // Neither source acts unless the arm runs; a stop has ended both (endSources).
  if (m_cycle.state() != State::kRunning) return;
  if (m_steer.active()) {
    m_steer.step(m_cycle, m_targets);
    return;
  }
  if (m_seq_active) {
    const double t = static_cast<double>(m_seq_cycles) * m_period;
    m_seq.evaluate(t, m_seq_base, m_seq_out);
    m_cycle.setDesired(m_seq_out);
    m_seq_state.elapsed_s = t;
    if (m_seq.finished(t)) endSequence(ArmSnapshot::SequenceState::End::kDone, "");
    ++m_seq_cycles;
  }
  if (!m_path) return;
  const planning::PathPhase ph = m_path->phase();
  // Idle, done, or stopped and braked to rest: the operator's targets rule again.
  if (ph == planning::PathPhase::kIdle || ph == planning::PathPhase::kDone || (ph == planning::PathPhase::kStopped && m_path->feedSpeed() == 0.0))
    return;
  double feed = 0;
  m_path->step(m_period, m_targets, feed);
  m_cycle.setDesired(m_targets);
  m_cycle.setFeedSetpoint(feed);
}

void ControlLoop::endSources() {
  // The cycle that stopped the arm (Hold, a fault, E-STOP) ends every motion source: nothing
  // resumes by itself after the acknowledge or the next Start.
  const State st = m_cycle.state();
  if (st != State::kHolding && st != State::kFault && st != State::kEStopped) return;
  if (m_path) m_path->halt();
  if (!m_seq_active && !m_steer.active()) return;
  char cause[160];
  if (st == State::kEStopped) std::snprintf(cause, sizeof cause, "E-STOP");
  else if (st == State::kHolding) std::snprintf(cause, sizeof cause, "Hold");
  else std::snprintf(cause, sizeof cause, "fault: %.140s", m_cycle.lastFault().text.data());
  m_steer.halt(cause);
  endSequence(ArmSnapshot::SequenceState::End::kCancelled, cause);
}

void ControlLoop::cycleOnce(double t_s) {
  applyCommands();
  stepSources();
  m_cycle.step(t_s, m_period);
  endSources();
  pauseSourcesAtTheFixture();
}

void ControlLoop::pauseSourcesAtTheFixture() {
  // The fixture has just begun holding the arm at the margin: no source runs on ahead of it. A
  // path pauses (braking its feed reference; Resume or Reverse out is the operator's), steering
  // and a target sequence end with the reason. The arm stays Running, held under control.
  if (!m_fixture || !m_fixture->holding() || m_fixture->stops() == m_fixture_stops_seen) return;
  m_fixture_stops_seen = m_fixture->stops();
  char cause[160];
  std::snprintf(cause, sizeof cause, "virtual fixture: %.130s", m_fixture->stopText());
  if (m_path && (m_path->phase() == planning::PathPhase::kFeedingIn || m_path->phase() == planning::PathPhase::kReversing))
    m_path->pause();
  if (m_steer.active()) m_steer.halt(cause);
  endSequence(ArmSnapshot::SequenceState::End::kCancelled, cause);
}

void ControlLoop::publishClearance(ArmSnapshot& s) {
  ArmSnapshot::ClearanceState& c = s.clearance;
  c.valid = m_clearance != nullptr;
  if (!m_clearance) return;
  env::armBody(m_arm, m_pose, m_body);  // m_pose: the measured angles and feed, this cycle
  m_clearance->compute(m_body, c.now);
  c.margin_m = m_clearance->environment().margin_m;
  if (!m_fixture) return;
  c.fixture_stops = m_fixture->stops();
  c.fixture_holding = m_fixture->holding() && m_cycle.state() == State::kRunning;
  std::snprintf(c.fixture_text.data(), c.fixture_text.size(), "%s", m_fixture->stopText());
}

void ControlLoop::publish(double t_s) {
  // State transitions of this cycle, in order, for the event log (dropped only if nobody reads).
  Transition tr;
  while (m_cycle.takeTransition(m_next_transition, tr)) m_transitions.push(tr);
  control::SensorWarning sw;
  while (m_cycle.sensorConsistency().takeWarning(m_next_sensor_warning, sw)) m_sensor_warnings.push(sw);
  observer::ObserverEvent oe;
  while (m_cycle.observer().takeEvent(m_next_observer_event, oe)) m_observer_events.push(oe);
  ArmSnapshot& s = m_box.writeSlot();
  // The cycle's one record (cycle_record.h): the snapshot takes it, and the sink below.
  const hw::ArmReading& r = m_cycle.reading();
  model::forwardKinematics(m_arm, r.angles_rad, r.feed_m, m_pose);
  CycleRecord& record = *m_record;
  captureCycle(record, t_s, m_cycle, m_pose, m_stats.cycles);
  s.takeTelemetry(record);
  s.fault = m_cycle.lastFault();
  s.stale_since_s = s.state == State::kFault && s.fault.staleData() ? m_cycle.lastFaultTime() : -1;
  s.loop = m_stats;
  if (m_path) {
    ArmSnapshot::PathState& p = m_path_state;
    p.loaded = true;
    p.phase = m_path->phase();
    p.progress = m_path->progress();
    p.tip_s_m = m_path->tipArcLength();
    p.feed_ref_m = m_path->feedReference();
    const planning::PathDeviation d = m_path->deviation(r.angles_rad, r.feed_m);
    p.tip_error_m = d.tip_m;
    p.max_center_error_m = d.max_center_m;
    p.worst_joint = d.worst_joint;
    s.path = p;
  } else {
    s.path = {};
    s.path.refusals = m_path_state.refusals;
  }
  {
    const control::SensorConsistency& sc = m_cycle.sensorConsistency();
    s.consistency.valid = sc.valid();
    s.consistency.implied_rad = sc.implied();
    s.consistency.residual_rad = sc.filteredResidual();
    std::copy(sc.status().begin(), sc.status().end(), s.consistency.status.begin());
  }
  s.targets_sequence = m_seq_state;
  publishClearance(s);
  m_steer.publish(s.steer, m_stats.cycles % 10 == 1);  // the leader's points at a tenth of the rate
  s.stops = m_cycle.stopCount();
  s.stale_commands = m_stale_commands;
  s.refused_targets = m_refused_targets;
  s.refused_pretensions = m_refused_pretensions;
  s.sequence = ++m_sequence;
  m_sink_users.fetch_add(1);
  if (CycleSink* rec = m_sink.load()) {
    if (m_capture_state.exchange(false)) {
      m_cycle.controller().saveState(m_controller_state);
      rec->setControllerState(m_stats.cycles, m_controller_state);
    }
    record.loop = {m_stats.cycles, m_stats.overruns, m_stats.achieved_rate_hz, m_stats.jitter_p99_s, m_stats.jitter_max_s,
                   m_stats.cycle_time_max_s};
    rec->push(record);
  }
  m_sink_users.fetch_sub(1);
  m_box.publish();
}

void ControlLoop::recordTiming(double t_s, double lateness_s, double cycle_time_s) {
  ++m_stats.cycles;
  m_lateness[m_window_pos] = std::abs(lateness_s);
  m_window_pos = (m_window_pos + 1) % kWindow;
  m_window_fill = std::min(m_window_fill + 1, kWindow);
  m_stats.cycle_time_max_s = std::max(m_stats.cycle_time_max_s, cycle_time_s);
  // Achieved rate over the cycles since the last evaluation.
  if (m_window_cycles++ == 0) m_window_start_s = t_s;
  // Percentiles every 64 cycles (nth_element on a preallocated copy: no allocation).
  if (m_stats.cycles % 64 != 0) return;
  if (t_s > m_window_start_s) m_stats.achieved_rate_hz = (m_window_cycles - 1) / (t_s - m_window_start_s);
  m_window_cycles = 0;
  const std::size_t n = m_window_fill;
  std::copy(m_lateness.begin(), m_lateness.begin() + static_cast<long>(n), m_sorted.begin());
  auto at = [&](double q) {
    const std::size_t k = std::min(n - 1, static_cast<std::size_t>(q * static_cast<double>(n - 1)));
    std::nth_element(m_sorted.begin(), m_sorted.begin() + static_cast<long>(k), m_sorted.begin() + static_cast<long>(n));
    return m_sorted[k];
  };
  m_stats.jitter_p50_s = at(0.50);
  m_stats.jitter_p99_s = at(0.99);
  m_stats.jitter_max_s = *std::max_element(m_lateness.begin(), m_lateness.begin() + static_cast<long>(n));
}

}  // namespace cdhm::runtime
