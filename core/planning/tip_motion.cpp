#include "core/planning/tip_motion.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/model/tip_jacobian.h"
#include "core/model/units.h"

namespace cdhm::planning {
namespace {

// Damping of the least-squares steps: the jog's in metres (weighted), the pointing's in radians.
constexpr double kJogDamping = 1e-3;
constexpr double kPointDamping = 1e-2;
// A joint angle's cost against a metre of feed: an angle is about 0.2 m of tip motion per radian.
constexpr double kAngleLever_m = 0.2;
// The same stop met again within this much tip motion is not a new one.
constexpr double kSameStop_m = 0.001;

template <typename... Args>
void say(SteerStop& stop, SteerStopKind kind, const char* format, Args... args) {
  stop.kind = kind;
  std::snprintf(stop.reason.data(), stop.reason.size(), format, args...);
}

// `v` moved toward `target` by at most `step` (its length).
void ramp(Eigen::Vector3d& v, const Eigen::Vector3d& target, double step) {
  const Eigen::Vector3d d = target - v;
  const double n = d.norm();
  v = n <= step ? target : Eigen::Vector3d(v + d * (step / n));
}

}  // namespace

TipMotion::TipMotion(const model::ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& path_initial_m)
    : m_arm(arm),
      m_path_initial_m(path_initial_m),
      m_lengths(arm.cables()),
      m_pull(Eigen::VectorXd::Zero(arm.cables())),
      m_check_pull(arm.cables()),
      m_q(Eigen::VectorXd::Zero(arm.angles())),
      m_q_next(arm.angles()),
      m_dq(arm.angles() + 1),
      m_w(arm.angles() + 1),
      m_Jp(3, arm.angles() + 1),
      m_Jd(3, arm.angles()),
      m_JW(3, arm.angles() + 1) {
  static_assert(kPointingJoints >= 1);
  m_pose.resize(arm.joints());
  // Inverse weights: the feed costs 1 per metre; joint N an angle's lever arm, and each joint
  // toward the base kJogWeightRatio times more.
  const int n = arm.joints();
  for (int i = 1; i <= n; ++i) {
    const double w = std::pow(kJogWeightRatio, -(n - i)) / (kAngleLever_m * kAngleLever_m);
    m_w[2 * (i - 1)] = m_w[2 * (i - 1) + 1] = w;
  }
  m_w[2 * n] = 1.0;
  model::forwardKinematics(arm, m_q, arm.feed.travel_min_m, m_pose);
}

bool TipMotion::begin(Mode mode, const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m, SteerStop& why) {
  m_active = false;
  m_q_next = angles_rad;
  if (!check(m_q_next, feed_m, why)) return false;
  m_mode = mode;
  m_pull = m_check_pull;
  m_feed_speed_m_s = 0;
  m_q = m_q_next;
  m_feed_m = feed_m;
  model::forwardKinematics(m_arm, m_q, m_feed_m, m_pose);
  m_target_tip = m_pose.tip_m;
  m_target_dir = direction();
  m_command.setZero();
  m_rate.setZero();
  m_blocked = false;
  m_stops = 0;
  m_last_stop = SteerStop{};
  m_active = true;
  return true;
}

void TipMotion::setCommand(const Eigen::Vector3d& command) {
  Eigen::Vector3d c = command.array().isFinite().all() ? command : Eigen::Vector3d::Zero();
  if (m_mode == Mode::kJog) {
    if (c.norm() > kMaxJogSpeed_m_s) c *= kMaxJogSpeed_m_s / c.norm();
  } else {
    c.x() = 0.0;
    c = c.cwiseMax(-kMaxTurnRate_rad_s).cwiseMin(kMaxTurnRate_rad_s);
  }
  // A stopped tip goes on with a new command, from where it is.
  if (m_blocked && (c - m_command).norm() > 1e-12) {
    m_blocked = false;
    m_target_tip = m_pose.tip_m;
    m_target_dir = direction();
  }
  m_command = c;
}

void TipMotion::stopFor(const SteerStop& why) {
  const bool again = m_stops > 0 && why.kind == m_last_stop.kind && (m_pose.tip_m - m_last_stop_tip).norm() < kSameStop_m;
  m_last_stop = why;
  if (!again) {
    ++m_stops;
    m_last_stop_tip = m_pose.tip_m;
  }
  m_blocked = true;
  m_rate.setZero();
  m_target_tip = m_pose.tip_m;
  m_target_dir = direction();
}

void TipMotion::step(double dt_s, Eigen::Ref<Eigen::VectorXd> desired_rad, double& feed_setpoint_m) {
  if (!m_active) return;
  m_feed_speed_m_s = 0;
  if (!m_blocked) {
    if (m_mode == Mode::kJog) stepJog(dt_s);
    else stepPoint(dt_s);
  }
  desired_rad = m_q;
  feed_setpoint_m = m_feed_m;
}

void TipMotion::stepJog(double dt_s) {
  ramp(m_rate, m_command, m_arm.feed.max_accel_m_s2 * dt_s);
  if (m_rate.squaredNorm() == 0.0 && (m_target_tip - m_pose.tip_m).squaredNorm() < 1e-18) return;
  m_target_tip += m_rate * dt_s;
  // A weighted, damped least-squares step of every joint and the feed toward the target.
  model::tipJacobians(m_arm, m_pose, m_Jp, m_Jd);
  m_JW.noalias() = m_Jp * m_w.asDiagonal();
  Eigen::Matrix3d A;
  A.noalias() = m_JW * m_Jp.transpose();
  A.diagonal().array() += kJogDamping * kJogDamping;
  const Eigen::Vector3d y = A.ldlt().solve(m_target_tip - m_pose.tip_m);
  m_dq.noalias() = m_JW.transpose() * y;
  m_q_next = m_q + m_dq.head(m_arm.angles());
  m_feed_next_m = m_feed_m + m_dq[m_arm.angles()];
  if (!check(m_q_next, m_feed_next_m, m_scratch)) return stopFor(m_scratch);
  m_pull = m_check_pull;
  m_feed_speed_m_s = (m_feed_next_m - m_feed_m) / dt_s;
  m_q = m_q_next;
  m_feed_m = m_feed_next_m;
  model::forwardKinematics(m_arm, m_q, m_feed_m, m_pose);
}

void TipMotion::stepPoint(double dt_s) {
  ramp(m_rate, m_command, kTurnAccel_rad_s2 * dt_s);
  // The target direction turns in the tip frame: yaw about its z, pitch toward its +z (about −y).
  const Eigen::Matrix3d& R = m_pose.link_rotation.back();
  const Eigen::Vector3d w = m_rate.y() * R.col(2) - m_rate.z() * R.col(1);
  const double turn = w.norm() * dt_s;
  if (turn > 0.0) m_target_dir = (Eigen::AngleAxisd(turn, w.normalized()) * m_target_dir).normalized();
  const Eigen::Vector3d e = m_target_dir - direction();
  if (e.squaredNorm() < 1e-20) return;
  // A damped least-squares step of the distal joints alone; the others are held.
  constexpr int k = 2 * kPointingJoints;
  model::tipJacobians(m_arm, m_pose, m_Jp, m_Jd);
  const Eigen::Matrix<double, 3, k> J = m_Jd.rightCols<k>();
  Eigen::Matrix3d A = J * J.transpose();
  A.diagonal().array() += kPointDamping * kPointDamping;
  const Eigen::Matrix<double, k, 1> dq = J.transpose() * A.ldlt().solve(e);
  m_q_next = m_q;
  m_q_next.tail<k>() += dq;
  if (!check(m_q_next, m_feed_m, m_scratch)) return stopFor(m_scratch);
  m_pull = m_check_pull;
  m_q = m_q_next;
  model::forwardKinematics(m_arm, m_q, m_feed_m, m_pose);
}

bool TipMotion::check(const Eigen::VectorXd& q, double feed_m, SteerStop& why) {
  why.feed_m = feed_m;
  why.direction = 0;
  const model::FeedParams& fp = m_arm.feed;
  if (feed_m < fp.travel_min_m - 1e-12 || feed_m > fp.travel_max_m + 1e-12) {
    say(why, SteerStopKind::kFeedStroke, "the feed would go to %.1f mm, beyond its stroke %.0f to %.0f mm", feed_m * 1e3,
        fp.travel_min_m * 1e3, fp.travel_max_m * 1e3);
    return false;
  }
  const double limit = kLimitFraction * m_arm.controller.soft_limit_rad;
  int worst = 0;
  if (q.cwiseAbs().maxCoeff(&worst) > limit) {
    say(why, SteerStopKind::kJointLimit, "joint %d %s would need %.2f deg, beyond 98 %% of its soft limit (+-%.0f deg)",
        worst / 2 + 1, worst % 2 ? "beta" : "alpha", q[worst] * kRadToDeg, m_arm.controller.soft_limit_rad * kRadToDeg);
    return false;
  }
  return cableTravelWithinLimits(m_arm, q, m_path_initial_m, m_lengths, m_check_pull, why);
}

}  // namespace cdhm::planning
