#pragma once
// Tip following (Palmer et al. 2014): joint angles that put every joint centre of the arm on a path
// while the linear actuator feeds the arm along x.
//
// Feed ↔ path convention. The path is a fixed curve in the base frame B (docs/kinematics.md), whose
// first waypoint must lie on the feed axis (y = z = 0) at x = x₀. The arm's backbone is the feed
// axis up to x₀, then the path, then the path's straight continuation beyond its end (path.h).
// Joint 1's centre never leaves the feed axis (R_0 = I): at feed f_b it is at x = f_b + base_tube +
// h, i.e. at backbone arc length
//     s_1(f_b) = f_b + base_tube_length_m + h − x₀          (negative while it is behind the path).
// Every further centre lies one link pitch p = 2h + L_tube further along the backbone, measured as
// a chord: s_{i+1} > s_i with |point(s_{i+1}) − centre_i| = p (centre_{i+1} − centre_i = p·R_i x̂,
// so link i's direction is that chord). The distal end P_{N+1} is put on the path likewise at chord
// h + L_tube from centre N; the end-effector offset is then added in link N's frame. As f_b grows
// the centres slide forward along the backbone; as it shrinks they slide back (reverse-out is the
// same call with decreasing feed: plan() depends on f_b alone, not on earlier calls).
// The straight arm's distal end is at x = f_b + base_tube + N·p, so it reaches the start of a
// path at f_b = x₀ − base_tube − N·p (`feedAtTipEntry`); `straightTipX(arm)` gives the x₀ at which
// tip following begins from the straight arm at f_b = 0 (2.0 m for the paper's arm).
// Once s_1 > 0, joint 1 would have to leave the feed axis to stay on a curved path: it cannot, and
// the deviations say by how much.
//
// Angles come from link directions in the proximal frame, u = R_{i−1}ᵀ·chord/|chord|, with the
// odd/even arrangement of docs/kinematics.md:
//     odd i:  u = (cos α cos β, sin α cos β, sin β)
//     even i: u = (cos α cos β, sin α, cos α sin β)
// R_i = R_{i−1}·J_i(α, β) is propagated with the solved angles (a universal joint has no roll). An
// angle beyond the planner's limit is clamped to it; the chain then continues from where the
// clamped joint puts the next centre, and the result says which joint was limited first.

#include <Eigen/Core>

#include "core/model/arm_model.h"
#include "core/planning/path.h"

namespace cdhm::planning {

/// The outcome of one plan. Size it with resize(joints) once; plan() then does not allocate.
struct TipFollowingPlan {
  Eigen::VectorXd angles_rad;  ///< [α1, β1, …, αN, βN] in rad, within ±the planner's limit
  Eigen::Matrix3Xd center_m;   ///< joint centres of the chain built from angles_rad (Eq. 7), in B
  Eigen::VectorXd center_s_m;  ///< arc length of every centre's target on the path (< 0: feed axis)
  Eigen::VectorXd deviation_m;  ///< |centre − point(center_s)| per joint, in m (≈ 1e-12 if on it)
  Eigen::Vector3d tip_m = Eigen::Vector3d::Zero();  ///< P_{N+1} plus the end-effector offset, in B
  double tip_s_m = 0;                               ///< arc length of P_{N+1}'s target on the path
  double tip_deviation_m = 0;                       ///< |P_{N+1} − point(tip_s)|, in m
  double max_deviation_m = 0;  ///< the largest of deviation_m and tip_deviation_m
  int limited_joint = 0;  ///< first joint (1-based) whose solved angle exceeded the limit, or 0
  double limited_angle_rad = 0;  ///< that joint's larger solved angle before clamping (signed)
  double limited_s_m = 0;        ///< arc length of that joint's centre

  /// True when no angle had to be clamped.
  bool withinLimits() const { return limited_joint == 0; }
  /// Sizes every member for `joints` joints.
  void resize(int joints);
};

/// The arm's chain as tip following places it on a curve (a planned path or the live leader) whose
/// s = 0 lies on the feed axis at x = x₀ (the curve's own s < 0 is the feed axis behind it). Holds
/// the arm's geometry only: const, any number of threads may plan at once.
class TipFollowingChain {
 public:
  /// Limits every angle to ±`joint_limit_rad` (0 < limit ≤ π/2); throws std::invalid_argument
  /// otherwise or when the arm has no joints.
  TipFollowingChain(const model::ArmModel& arm, double joint_limit_rad);

  /// Angles, centres, deviations and tip for feed f_b = `feed_m` on `curve` starting at x₀ =
  /// `start_x_m`. `out` is resized if its sizes are wrong (the only allocation).
  /// @note real-time safe once `out` is sized: no allocation, no blocking.
  void plan(const Curve& curve, double start_x_m, double feed_m, TipFollowingPlan& out) const;

  int joints() const { return m_joints; }
  double jointLimit() const { return m_limit_rad; }
  /// Link pitch 2h + L_tube, in m.
  double pitch() const { return m_pitch_m; }
  /// From joint N's centre to the distal end P_{N+1}: h + L_tube, in m.
  double distalChord() const { return m_disk_height_m + m_tube_length_m; }
  /// x of joint 1's centre at feed `feed_m`: f_b + base_tube + h.
  double jointOneX(double feed_m) const { return feed_m + m_base_tube_length_m + m_disk_height_m; }

 private:
  // The first s > s_from (searching forward) with |point(s) − from| = chord; `at` gets point(s).
  double solveChord(const Curve& curve, const Eigen::Vector3d& from, double s_from, double chord,
                    Eigen::Vector3d& at) const;

  int m_joints = 0;
  double m_limit_rad = 0;
  double m_pitch_m = 0;
  double m_disk_height_m = 0;
  double m_tube_length_m = 0;
  double m_base_tube_length_m = 0;
  Eigen::Vector3d m_end_effector_offset_m = Eigen::Vector3d::Zero();
};

class TipFollowingPlanner {
 public:
  /// A planner for `arm` on `path`, limiting every angle to ±arm.controller.soft_limit_rad.
  TipFollowingPlanner(const model::ArmModel& arm, Path path);
  /// Likewise with an explicit limit in rad (0 < limit ≤ π/2); throws std::invalid_argument
  /// otherwise.
  TipFollowingPlanner(const model::ArmModel& arm, Path path, double joint_limit_rad);

  /// Angles, centres, deviations and tip for feed f_b = `feed_m` (any value, either direction).
  /// `out` is resized if its sizes are wrong (the only allocation).
  /// @note real-time safe once `out` is sized: no allocation, no blocking; about 3 µs for 12 joints
  /// (BM_TipFollowingPlanner, docs/performance.md). Const: any number of threads may plan at once.
  void plan(double feed_m, TipFollowingPlan& out) const { m_chain.plan(m_path, m_start_x_m, feed_m, out); }

  const Path& path() const { return m_path; }
  const TipFollowingChain& chain() const { return m_chain; }
  int joints() const { return m_chain.joints(); }
  /// The limit angles are clamped to, in rad.
  double jointLimit() const { return m_chain.jointLimit(); }
  /// Link pitch 2h + L_tube, in m.
  double pitch() const { return m_chain.pitch(); }

  /// Backbone arc length of joint 1's centre at feed `feed_m`: f_b + base_tube + h − x₀.
  double jointOneArcLength(double feed_m) const { return m_chain.jointOneX(feed_m) - m_start_x_m; }
  /// The feed that puts joint 1's centre at backbone arc length `s_m` (the inverse of the above).
  double feedForJointOneAt(double s_m) const { return s_m - m_chain.jointOneX(0.0) + m_start_x_m; }
  /// The feed at which the straight arm's distal end P_{N+1} reaches the start of the path.
  double feedAtTipEntry() const;
  /// The feed at which the distal end's target reaches arc length `s_m` (e.g. a marker), found by
  /// bisection on plan() to 1e-9 m. Allocates a scratch plan: not for the control loop.
  double feedForTipAt(double s_m) const;

 private:
  Path m_path;
  TipFollowingChain m_chain;
  double m_start_x_m = 0;
};

/// x of the straight arm's distal end P_{N+1} at feed `feed_m`: f_b + base_tube + N·(2h + L_tube).
/// A path starting at (straightTipX(arm), 0, 0) is entered by the tip as soon as the feed grows
/// from 0.
double straightTipX(const model::ArmModel& arm, double feed_m = 0.0);

}  // namespace cdhm::planning
