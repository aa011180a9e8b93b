#include "core/planning/live_steering.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "core/model/units.h"
#include "core/planning/path_check.h"

namespace cdhm::planning {
namespace {

// The command's curvature is kept this fraction inside the planar limit.
constexpr double kCurvatureGuard = 0.999;
// A curvature change beyond this fraction of the limit is a new command for a blocked direction.
constexpr double kUnblockCurvature = 0.02;

int sign(double v) { return v > 0.0 ? 1 : v < 0.0 ? -1 : 0; }

template <typename... Args>
void say(SteerStop& stop, SteerStopKind kind, const char* format, Args... args) {
  stop.kind = kind;
  std::snprintf(stop.reason.data(), stop.reason.size(), format, args...);
}

}  // namespace

const char* steerStopKindName(SteerStopKind k) {
  switch (k) {
    case SteerStopKind::kNone: return "none";
    case SteerStopKind::kCableTravel: return "cable travel";
    case SteerStopKind::kJointLimit: return "joint limit";
    case SteerStopKind::kLeavesLeader: return "leaves the leader";
    case SteerStopKind::kFeedStroke: return "feed stroke";
    case SteerStopKind::kLeaderFull: return "leader full";
  }
  return "?";
}

LiveSteering::LiveSteering(const model::ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& path_initial_m)
    : m_arm(arm),
      m_chain(arm, arm.controller.soft_limit_rad),
      m_leader(arm, LeaderPath::capacityFor(arm)),
      m_path_initial_m(path_initial_m),
      m_lengths(arm.cables()),
      m_pull(Eigen::VectorXd::Zero(arm.cables())),
      m_check_pull(arm.cables()),
      m_curvature_limit(kCurvatureGuard * planarCurvatureLimit(arm.geometry.linkPitch(), arm.controller.soft_limit_rad)),
      m_accel(arm.feed.max_accel_m_s2) {
  m_plan.resize(arm.joints());
  m_candidate.resize(arm.joints());
  m_probe.resize(arm.joints());
  m_pose.resize(arm.joints());
}

bool LiveSteering::begin(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m, SteerStop& why) {
  m_leader.reset(angles_rad, feed_m);
  m_chain.plan(m_leader, m_leader.startX(), feed_m, m_candidate);
  m_active = false;
  if (!check(m_candidate, feed_m, why)) return false;
  std::swap(m_plan, m_candidate);
  m_pull = m_check_pull;
  m_feed_m = m_begin_feed_m = feed_m;
  m_speed_m_s = 0.0;
  m_applied = SteerCommand{};
  m_clamped_now = false;
  m_clamps = m_stops = m_blocked = m_stroke_noted = 0;
  m_last_stop = SteerStop{};
  m_let_go = false;
  m_active = true;
  return true;
}

void LiveSteering::setCommand(const SteerCommand& command) {
  const auto finite = [](double v) { return std::isfinite(v) ? v : 0.0; };
  SteerCommand c{finite(command.feed_m_s), finite(command.yaw_rad_per_m), finite(command.pitch_rad_per_m)};
  c.feed_m_s = std::clamp(c.feed_m_s, -m_arm.feed.max_speed_m_s, m_arm.feed.max_speed_m_s);
  // The curvature, scaled back onto the limit along its own direction.
  const double kappa = std::hypot(c.yaw_rad_per_m, c.pitch_rad_per_m);
  const bool clamped = kappa > m_curvature_limit;
  if (clamped) {
    c.yaw_rad_per_m *= m_curvature_limit / kappa;
    c.pitch_rad_per_m *= m_curvature_limit / kappa;
    if (!m_clamped_now) ++m_clamps;
  }
  m_clamped_now = clamped;
  m_applied = c;
  if (m_stops > 0 && sign(c.feed_m_s) != m_last_stop.direction) m_let_go = true;
  // A blocked direction opens when the command changes: the feed let go or reversed, or a new
  // curvature that may no longer meet the limit.
  if (m_blocked != 0) {
    const double turned = std::hypot(c.yaw_rad_per_m - m_blocked_yaw, c.pitch_rad_per_m - m_blocked_pitch);
    if (sign(c.feed_m_s) != m_blocked || turned > kUnblockCurvature * m_curvature_limit) m_blocked = 0;
  }
}

void LiveSteering::note(const SteerStop& why) {
  // The same stop again (the steering changed a little at the limit, with the operator still
  // pushing that way and the feed hardly moved) is not a new one: it only updates the reason.
  const bool again = m_stops > 0 && !m_let_go && why.direction == m_last_stop.direction &&
                     why.kind == m_last_stop.kind && std::abs(m_feed_m - m_last_stop_at_m) < kSameStop_m;
  m_last_stop = why;
  if (again) return;
  m_last_stop_at_m = m_feed_m;
  m_let_go = false;
  ++m_stops;
}

void LiveSteering::stopFor(const SteerStop& why) {
  if (m_blocked == why.direction) return;  // already stopping that way
  m_blocked = why.direction;
  m_blocked_yaw = m_applied.yaw_rad_per_m;
  m_blocked_pitch = m_applied.pitch_rad_per_m;
  note(why);
}

void LiveSteering::step(double dt_s, Eigen::Ref<Eigen::VectorXd> desired_rad, double& feed_setpoint_m) {
  if (!m_active) return;
  const double want = sign(m_applied.feed_m_s) == m_blocked && m_blocked != 0 ? 0.0 : m_applied.feed_m_s;
  const int dir = m_speed_m_s != 0.0 ? sign(m_speed_m_s) : sign(want);
  // Feeding in grows the leader at the tip: anything beyond it (left by backing out) goes, and the
  // growth takes the present heading.
  if (dir > 0) {
    if (m_leader.length() > m_plan.tip_s_m) m_leader.truncate(m_plan.tip_s_m);
    m_leader.setHeading(m_applied.yaw_rad_per_m, m_applied.pitch_rad_per_m);
  }
  const model::FeedParams& fp = m_arm.feed;
  const double v = std::abs(m_speed_m_s);
  const double braking = v * v / (2.0 * m_accel) + v * dt_s;
  const bool pushing = dir != 0 && sign(want) == dir;  // the operator asks to go on that way
  // The probe one braking distance ahead (within the stroke); a failure brakes now and stops short.
  if (pushing && m_blocked != dir) {
    const double f_probe = std::clamp(m_feed_m + dir * (braking + kProbeMargin_m), fp.travel_min_m, fp.travel_max_m);
    m_chain.plan(m_leader, m_leader.startX(), f_probe, m_probe);
    if (!check(m_probe, f_probe, m_scratch_stop)) {
      m_scratch_stop.direction = dir;
      stopFor(m_scratch_stop);
    }
  }
  double wanted = m_blocked != 0 && sign(want) == m_blocked ? 0.0 : want;
  // The ends of the stroke are known: the speed is capped by the one that still stops there at the
  // acceleration limit after this cycle's step (v1²/2a ≤ d − ½(v0 + v1)·dt, the discrete √(2a·d)).
  if (dir != 0 && sign(wanted) == dir) {
    const double end = dir > 0 ? fp.travel_max_m : fp.travel_min_m;
    const double d = std::max(0.0, (end - m_feed_m) * dir - 0.5 * v * dt_s);
    const double adt = m_accel * dt_s;
    const double cap = 0.5 * (-adt + std::sqrt(adt * adt + 8.0 * m_accel * d));
    if (cap < std::abs(wanted)) {
      wanted = dir * cap;
      if (pushing && m_stroke_noted != dir) {
        m_scratch_stop.direction = dir;
        m_scratch_stop.feed_m = m_feed_m;
        say(m_scratch_stop, SteerStopKind::kFeedStroke, "the feed stops at the end of its stroke, %.0f mm", end * 1e3);
        note(m_scratch_stop);
        m_stroke_noted = dir;
      }
    } else {
      m_stroke_noted = 0;
    }
  }
  // The feed reference under the acceleration limit.
  const double v0 = m_speed_m_s;
  m_speed_m_s += std::clamp(wanted - m_speed_m_s, -m_accel * dt_s, m_accel * dt_s);
  double next = m_feed_m + 0.5 * (v0 + m_speed_m_s) * dt_s;
  if (next < fp.travel_min_m || next > fp.travel_max_m) {
    next = std::clamp(next, fp.travel_min_m, fp.travel_max_m);
    m_speed_m_s = 0.0;
  }
  if (next != m_feed_m) {
    // The step is taken only if its own plan is within every limit (and the leader has room).
    m_chain.plan(m_leader, m_leader.startX(), next, m_candidate);
    bool ok = check(m_candidate, next, m_scratch_stop);
    if (ok && next > m_feed_m && !m_leader.extendTo(m_candidate.tip_s_m)) {
      ok = false;
      say(m_scratch_stop, SteerStopKind::kLeaderFull, "the leader's %d pieces are used up at feed %.1f mm",
          m_leader.capacity(), next * 1e3);
    }
    if (ok) {
      std::swap(m_plan, m_candidate);
      m_pull = m_check_pull;
      m_feed_m = next;
    } else {
      m_scratch_stop.direction = sign(next - m_feed_m);
      stopFor(m_scratch_stop);
      m_speed_m_s = 0.0;
    }
  }
  desired_rad = m_plan.angles_rad;
  feed_setpoint_m = m_feed_m;
}

bool LiveSteering::check(const TipFollowingPlan& p, double feed_m, SteerStop& why) {
  why.feed_m = feed_m;
  const model::FeedParams& fp = m_arm.feed;
  if (feed_m < fp.travel_min_m - 1e-12 || feed_m > fp.travel_max_m + 1e-12) {
    say(why, SteerStopKind::kFeedStroke, "the feed would go to %.1f mm, beyond its stroke %.0f to %.0f mm",
        feed_m * 1e3, fp.travel_min_m * 1e3, fp.travel_max_m * 1e3);
    return false;
  }
  if (!p.withinLimits()) {
    say(why, SteerStopKind::kJointLimit, "joint %d would need %.2f deg, beyond its soft limit of +-%.0f deg (feed %.1f mm)",
        p.limited_joint, p.limited_angle_rad * kRadToDeg, m_chain.jointLimit() * kRadToDeg, feed_m * 1e3);
    return false;
  }
  if (p.max_deviation_m > kLeaveLeader_m) {
    int worst = 0;
    double dev = p.deviation_m.maxCoeff(&worst);
    ++worst;
    if (p.tip_deviation_m > dev) {
      worst = m_chain.joints() + 1;
      dev = p.tip_deviation_m;
    }
    const bool axis = p.center_s_m[0] > 0.0 && p.deviation_m[0] > 0.5 * kLeaveLeader_m;
    say(why, SteerStopKind::kLeavesLeader, "%s %d would leave the leader by %.1f mm (feed %.1f mm)%s",
        worst > m_chain.joints() ? "the distal end of link" : "joint", std::min(worst, m_chain.joints()), dev * 1e3,
        feed_m * 1e3, axis ? ": joint 1 has reached a bend and cannot leave the feed axis" : "");
    return false;
  }
  return cableTravelWithinLimits(m_arm, p.angles_rad, m_path_initial_m, m_lengths, m_check_pull, why);
}

bool cableTravelWithinLimits(const model::ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                             const Eigen::Ref<const Eigen::VectorXd>& path_initial_m, Eigen::VectorXd& lengths_m,
                             Eigen::VectorXd& travel_m, SteerStop& why) {
  model::cablePathLengths(arm, angles_rad, lengths_m);
  travel_m = path_initial_m - lengths_m;
  const double lo = arm.motors.travel_min_m + LiveSteering::kCableMargin_m;
  const double hi = arm.motors.travel_max_m - LiveSteering::kCableMargin_m;
  int j_hi = 0, j_lo = 0;
  const double most = travel_m.maxCoeff(&j_hi), least = travel_m.minCoeff(&j_lo);
  if (most <= hi && least >= lo) return true;
  const bool over = most > hi;
  say(why, SteerStopKind::kCableTravel,
      "cable %d would need %+.1f mm of motor travel; steering keeps it within %+.0f to %+.0f mm (travel %+.0f to "
      "%+.0f mm, %.0f mm kept for the controller)",
      (over ? j_hi : j_lo) + 1, (over ? most : least) * 1e3, lo * 1e3, hi * 1e3, arm.motors.travel_min_m * 1e3,
      arm.motors.travel_max_m * 1e3, LiveSteering::kCableMargin_m * 1e3);
  return false;
}

PathDeviation LiveSteering::deviation(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m) const {
  model::forwardKinematics(m_arm, angles_rad, feed_m, m_pose);
  const double window = 0.05 + std::abs(feed_m - m_feed_m);
  PathDeviation d;
  const int n = m_arm.joints();
  for (int i = 0; i < n; ++i) {
    const double s = m_plan.center_s_m[i];
    const double dist = m_leader.distanceTo(m_pose.joint_center[static_cast<std::size_t>(i)], s - window, s + window);
    if (dist > d.max_center_m) {
      d.max_center_m = dist;
      d.worst_joint = i + 1;
    }
  }
  // The leader is the path of the distal end P_{N+1} (the end-effector offset is not on it).
  const Eigen::Vector3d distal = m_pose.joint_center[static_cast<std::size_t>(n - 1)] +
                                 m_chain.distalChord() * m_pose.link_rotation[static_cast<std::size_t>(n)].col(0);
  d.tip_m = m_leader.distanceTo(distal, m_plan.tip_s_m - window, m_plan.tip_s_m + window);
  return d;
}

}  // namespace cdhm::planning
