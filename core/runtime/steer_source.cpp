#include "core/runtime/steer_source.h"

#include <cmath>
#include <cstdio>

#include "core/model/kinematics.h"

namespace cdhm::runtime {

SteerSource::SteerSource(const model::ArmModel& arm, double period_s)
    : m_arm(arm),
      m_steering(arm, Eigen::VectorXd::Zero(arm.cables())),
      m_tip(arm, Eigen::VectorXd::Zero(arm.cables())),
      m_lengths(arm.cables()),
      m_period_s(period_s),
      m_timeout_cycles(static_cast<long>(std::ceil(kInputTimeout_s / period_s))) {}

void SteerSource::say(std::array<char, 200>& where, const char* text) {
  std::snprintf(where.data(), where.size(), "%s", text);
}

void SteerSource::refuse(const char* why) {
  say(m_state.refusal, why);
  ++m_state.refusals;
}

bool SteerSource::moving() const {
  if (!m_active) return false;
  return m_mode == Mode::kFollow ? m_steering.feedSpeed() != 0.0 : m_tip.moving();
}

void SteerSource::begin(ControlCycle& cycle, const char* busy, Mode mode) {
  if (m_active && mode == m_mode) return;
  if (m_active && moving()) return refuse("steering is moving the arm: release it before changing the mode");
  if (cycle.state() != State::kRunning) return refuse("the arm is not running: pretension and start it first");
  if (busy) return refuse(busy);
  // The motors' travel counts from the last latch: L(θ_0).
  model::cablePathLengths(m_arm, cycle.initialAngles(), m_lengths);
  planning::SteerStop why;
  bool ok = false;
  if (mode == Mode::kFollow) {
    m_steering.setCableReference(m_lengths);
    ok = m_steering.begin(cycle.desired(), cycle.reading().feed_m, why);
  } else {
    m_tip.setCableReference(m_lengths);
    ok = m_tip.begin(mode == Mode::kPoint ? planning::TipMotion::Mode::kPoint : planning::TipMotion::Mode::kJog,
                     cycle.desired(), cycle.command().feed_setpoint_m, why);
  }
  if (!ok) {
    if (m_active) finish("the new mode could not begin");
    return refuse(why.reason.data());
  }
  if (m_active) {  // the previous mode ends where the new one begins
    std::snprintf(m_state.end_cause.data(), m_state.end_cause.size(), "%s", "operator: another mode");
    ++m_state.ended;
  }
  m_active = true;
  m_mode = mode;
  m_ending = false;
  m_input = planning::SteerCommand{};
  m_tip_input.setZero();
  m_since_input = 0;
  m_state.input_timed_out = false;
  m_stops_seen = m_clamps_seen = 0;
}

void SteerSource::input(const planning::SteerCommand& command, const Eigen::Vector3d& tip) {
  m_input = command;
  m_tip_input = tip;
  m_since_input = 0;
  m_state.input_timed_out = false;
  if (!m_active || m_ending) return;
  if (m_mode == Mode::kFollow) m_steering.setCommand(command);
  else m_tip.setCommand(tip);
}

void SteerSource::end(const char* cause) {
  if (!m_active) return;
  m_steering.release();
  m_tip.release();
  m_ending = true;
  std::snprintf(m_state.end_cause.data(), m_state.end_cause.size(), "%s", cause);
  if (!moving()) finish(cause);
}

void SteerSource::halt(const char* cause) {
  if (m_active) finish(cause);
}

void SteerSource::finish(const char* cause) {
  m_active = m_ending = false;
  if (cause != m_state.end_cause.data()) std::snprintf(m_state.end_cause.data(), m_state.end_cause.size(), "%s", cause);
  ++m_state.ended;
}

void SteerSource::step(ControlCycle& cycle, Eigen::VectorXd& targets) {
  if (!m_active) return;
  // Input asking for motion that stopped arriving releases the dead-man: kInputTimeout_s of cycles
  // after the one that took it.
  const bool asks = m_mode == Mode::kFollow ? m_input.feed_m_s != 0.0 : m_tip_input.squaredNorm() > 0.0;
  if (asks && ++m_since_input > m_timeout_cycles && !m_state.input_timed_out) {
    m_state.input_timed_out = true;
    m_steering.release();
    m_tip.release();
  }
  double feed = 0;
  if (m_mode == Mode::kFollow) m_steering.step(m_period_s, targets, feed);
  else m_tip.step(m_period_s, targets, feed);
  cycle.setDesired(targets);
  cycle.setFeedSetpoint(feed);
  // Stops and clamps since begin, into the session's counts.
  const int stops = m_mode == Mode::kFollow ? m_steering.stopCount() : m_tip.stopCount();
  m_state.stops += static_cast<std::uint32_t>(stops - m_stops_seen);
  m_stops_seen = stops;
  if (stops > 0) say(m_state.last_stop, (m_mode == Mode::kFollow ? m_steering.lastStop() : m_tip.lastStop()).reason.data());
  if (m_mode == Mode::kFollow) {
    m_state.clamps += static_cast<std::uint32_t>(m_steering.clampCount() - m_clamps_seen);
    m_clamps_seen = m_steering.clampCount();
  }
  if (m_ending && !moving()) finish(m_state.end_cause.data());
}

void SteerSource::publish(ArmSnapshot::SteerState& out, bool with_leader) {
  ArmSnapshot::SteerState& s = m_state;
  const planning::LiveSteering& st = m_steering;
  s.active = m_active;
  s.mode = m_mode;
  s.input = m_input;
  s.tip_input = m_tip_input;
  s.tip_m = m_tip.tip();
  s.tip_direction = m_tip.direction();
  s.applied = st.command();
  s.clamped = m_active && st.curvatureClamped();
  s.curvature_limit_per_m = st.curvatureLimit();
  const bool follow = m_mode == Mode::kFollow;
  s.moving = moving();
  s.feed_ref_m = follow ? st.feed() : m_tip.feed();
  s.feed_speed_m_s = !m_active ? 0.0 : follow ? st.feedSpeed() : m_tip.feedSpeed();
  s.feed_begin_m = st.feedAtBegin();
  s.blocked = follow ? st.blockedDirection() : (m_tip.blocked() ? 1 : 0);
  // The cable nearest the steering's limit on its own side.
  const Eigen::VectorXd& travel = follow ? st.cableTravel() : m_tip.cableTravel();
  const double lo = st.cableLimitLow(), hi = st.cableLimitHigh();
  double least = 1e9;
  for (int j = 0; j < travel.size(); ++j) {
    const double limit = travel[j] >= 0.0 ? hi : lo;
    const double left = std::abs(limit - travel[j]);
    if (left < least) {
      least = left;
      s.tightest_cable = j + 1;
      s.cable_travel_m = travel[j];
      s.cable_limit_m = limit;
    }
  }
  const planning::LeaderPath& leader = st.leader();
  s.leader_length_m = leader.length();
  s.grown_m = leader.length() - leader.grownFrom();
  if (!follow) {
    // Pointing and jog: no leader; where the tip points, 80 mm on.
    s.leader_points = 0;
    for (int k = 0; k < ArmSnapshot::SteerState::kHeadingPoints; ++k)
      s.heading[static_cast<std::size_t>(k)] = s.tip_m + 0.01 * k * s.tip_direction;
  } else if (with_leader) {
    const int n = ArmSnapshot::SteerState::kLeaderPoints;
    s.leader_points = n;
    for (int k = 0; k < n; ++k) s.leader[static_cast<std::size_t>(k)] = leader.point(leader.length() * k / (n - 1));
    // Where the tip is heading: 80 mm on from the leader's end along the applied curvature.
    for (int k = 0; k < ArmSnapshot::SteerState::kHeadingPoints; ++k)
      s.heading[static_cast<std::size_t>(k)] = planning::LeaderPath::arcPoint(
          leader.endPoint(), leader.endFrame(), s.applied.yaw_rad_per_m, s.applied.pitch_rad_per_m, 0.01 * k);
  }
  out = s;
}

}  // namespace cdhm::runtime
