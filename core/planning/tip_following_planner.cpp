#include "core/planning/tip_following_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/model/kinematics.h"

namespace cdhm::planning {

namespace {

// The chord equation is solved to this (far below the 1e-6 m a followed path is held to).
constexpr double kChordTolerance_m = 1e-12;
constexpr int kMaxChordIterations = 60;

}  // namespace

void TipFollowingPlan::resize(int joints) {
  angles_rad.setZero(2 * joints);
  center_m.setZero(3, joints);
  center_s_m.setZero(joints);
  deviation_m.setZero(joints);
}

TipFollowingChain::TipFollowingChain(const model::ArmModel& arm, double joint_limit_rad)
    : m_joints(arm.joints()),
      m_limit_rad(joint_limit_rad),
      m_pitch_m(arm.geometry.linkPitch()),
      m_disk_height_m(arm.geometry.disk_height_m),
      m_tube_length_m(arm.geometry.tube_length_m),
      m_base_tube_length_m(arm.geometry.base_tube_length_m),
      m_end_effector_offset_m(arm.geometry.end_effector_offset_m) {
  if (!(joint_limit_rad > 0.0 && joint_limit_rad <= 0.5 * std::numbers::pi))
    throw std::invalid_argument("TipFollowingPlanner: joint limit must be in (0, π/2] rad, got " +
                                std::to_string(joint_limit_rad));
  if (m_joints < 1 || !(m_pitch_m > 0.0))
    throw std::invalid_argument("TipFollowingPlanner: the arm has no joints or no link pitch");
}

TipFollowingPlanner::TipFollowingPlanner(const model::ArmModel& arm, Path path)
    : TipFollowingPlanner(arm, std::move(path), arm.controller.soft_limit_rad) {}

TipFollowingPlanner::TipFollowingPlanner(const model::ArmModel& arm, Path path,
                                         double joint_limit_rad)
    : m_path(std::move(path)),
      m_chain(arm, joint_limit_rad),
      m_start_x_m(m_path.waypoints().front().x()) {}

double TipFollowingPlanner::feedAtTipEntry() const {
  // The straight arm's distal end is at joint 1's centre + (N − 1)·p + (h + L_tube).
  return m_start_x_m - m_chain.jointOneX(0.0) - (joints() - 1) * pitch() - m_chain.distalChord();
}

double TipFollowingChain::solveChord(const Curve& curve, const Eigen::Vector3d& from, double s_from,
                                     double chord, Eigen::Vector3d& at) const {
  // Safeguarded Newton on f(s) = |point(s) − from| − chord: f < 0 behind the root, f > 0 beyond.
  // The arc is at least as long as the chord, so s_from + chord is at or behind the root.
  Eigen::Vector3d tangent;
  double lo = s_from, hi = std::numeric_limits<double>::infinity();
  double s = s_from + chord;
  for (int it = 0; it < kMaxChordIterations; ++it) {
    curve.pointAndTangent(s, at, tangent);
    const Eigen::Vector3d r = at - from;
    const double d = r.norm();
    const double f = d - chord;
    if (std::abs(f) <= kChordTolerance_m) return s;
    (f < 0.0 ? lo : hi) = s;
    // Newton step while it stays inside the bracket; otherwise bisect, or step on if unbracketed.
    const double slope = d > 0.0 ? r.dot(tangent) / d : 0.0;
    double next = slope > 1e-3 ? s - f / slope : std::numeric_limits<double>::quiet_NaN();
    if (!(next > lo && next < hi)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : s + 0.5 * chord;
    s = next;
  }
  curve.pointAndTangent(s, at, tangent);
  return s;
}

void TipFollowingChain::plan(const Curve& curve, double start_x_m, double feed_m,
                             TipFollowingPlan& out) const {
  const int n = m_joints;
  if (out.angles_rad.size() != 2 * n || out.center_m.cols() != n || out.center_s_m.size() != n ||
      out.deviation_m.size() != n)
    out.resize(n);
  out.limited_joint = 0;
  out.limited_angle_rad = 0.0;
  out.limited_s_m = 0.0;

  // Joint 1's centre: on the feed axis, its target at s_1 on the backbone.
  const double x1 = jointOneX(feed_m);
  Eigen::Vector3d center(x1, 0.0, 0.0);
  double s = x1 - start_x_m;
  out.center_m.col(0) = center;
  out.center_s_m[0] = s;
  out.deviation_m[0] = (center - curve.point(s)).norm();
  double max_dev = out.deviation_m[0];

  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // R_{i−1}
  Eigen::Vector3d target;
  for (int i = 1; i <= n; ++i) {
    // Link i's direction: the chord from centre i to the next target on the path.
    const bool last = i == n;
    const double chord = last ? m_disk_height_m + m_tube_length_m : m_pitch_m;
    const double s_next = solveChord(curve, center, s, chord, target);
    const Eigen::Vector3d u = R.transpose() * (target - center).normalized();

    // Angles for this joint's arrangement.
    double alpha, beta;
    if (i % 2 == 1) {
      alpha = std::atan2(u.y(), u.x());
      beta = std::atan2(u.z(), std::hypot(u.x(), u.y()));
    } else {
      alpha = std::atan2(u.y(), std::hypot(u.x(), u.z()));
      beta = std::atan2(u.z(), u.x());
    }

    // Clamp to the limit; remember the first joint that needed it.
    if (std::abs(alpha) > m_limit_rad || std::abs(beta) > m_limit_rad) {
      if (out.limited_joint == 0) {
        out.limited_joint = i;
        out.limited_angle_rad = std::abs(alpha) >= std::abs(beta) ? alpha : beta;
        out.limited_s_m = out.center_s_m[i - 1];
      }
      alpha = std::clamp(alpha, -m_limit_rad, m_limit_rad);
      beta = std::clamp(beta, -m_limit_rad, m_limit_rad);
    }
    out.angles_rad[2 * (i - 1)] = alpha;
    out.angles_rad[2 * (i - 1) + 1] = beta;

    // Propagate the chain with the solved angles: R_i, then the next centre (or the distal end).
    R = R * model::jointRotation(i, alpha, beta);
    const Eigen::Vector3d direction = R.col(0);
    if (!last) {
      center += m_pitch_m * direction;
      out.center_m.col(i) = center;
      out.center_s_m[i] = s_next;
      out.deviation_m[i] = (center - target).norm();
      max_dev = std::max(max_dev, out.deviation_m[i]);
    } else {
      const Eigen::Vector3d distal_end = center + chord * direction;
      out.tip_m = distal_end + R * m_end_effector_offset_m;
      out.tip_s_m = s_next;
      out.tip_deviation_m = (distal_end - target).norm();
      max_dev = std::max(max_dev, out.tip_deviation_m);
    }
    s = s_next;
  }
  out.max_deviation_m = max_dev;
}

double TipFollowingPlanner::feedForTipAt(double s_m) const {
  TipFollowingPlan scratch;
  scratch.resize(joints());
  const auto tipS = [&](double feed) {
    plan(feed, scratch);
    return scratch.tip_s_m;
  };
  // On a straight backbone the tip is at s = f_b − feedAtTipEntry(); a curve puts it further (arcs
  // are longer than chords), so that feed brackets from above; step back for the lower bracket.
  double hi = feedAtTipEntry() + s_m;
  double lo = hi - 0.05;
  for (int k = 0; k < 1000 && tipS(lo) > s_m; ++k) lo -= 0.1 * joints() * pitch();
  for (int k = 0; k < 1000 && tipS(hi) < s_m; ++k) hi += 0.05;
  for (int it = 0; it < 200 && hi - lo > 1e-10; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tipS(mid) < s_m ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double straightTipX(const model::ArmModel& arm, double feed_m) {
  return feed_m + arm.geometry.base_tube_length_m + arm.joints() * arm.geometry.linkPitch();
}

}  // namespace cdhm::planning
