#pragma once
// A curve in the base frame B parameterised by arc length s in metres, defined for every s: what
// the tip-following chain (tip_following_planner.h) places joint centres on. Two kinds: a planned
// path (path.h, a spline through waypoints) and the live leader (leader_path.h, grown at the tip
// while the operator steers).

#include <Eigen/Core>

namespace cdhm::planning {

class Curve {
 public:
  virtual ~Curve() = default;
  /// Position at arc length `s_m`, in m.
  /// @note real-time safe in both implementations: no allocation, no blocking.
  virtual Eigen::Vector3d point(double s_m) const = 0;
  /// Position and unit tangent (toward growing s) at `s_m`. @note real-time safe.
  virtual void pointAndTangent(double s_m, Eigen::Vector3d& point_m, Eigen::Vector3d& tangent) const = 0;

 protected:
  Curve() = default;
  Curve(const Curve&) = default;
  Curve& operator=(const Curve&) = default;
  Curve(Curve&&) = default;
  Curve& operator=(Curve&&) = default;
};

}  // namespace cdhm::planning
