#pragma once
// A smooth 3D curve through waypoints, parameterised by arc length s in metres.
//
// The curve is a C² cubic spline in the chord-length parameter u (u grows by |q_k − q_{k−1}| from
// waypoint to waypoint), with the end conditions of the PathSpec (by default it leaves the first
// waypoint along +x, the feed direction, and ends naturally). A table of (s, u, du/ds) nodes, at
// most 4 mm apart and aligned with the waypoints, maps arc length to u by cubic Hermite
// interpolation; every point returned lies exactly on the spline, and s is its arc length to about
// 1e-10 m.
//
// Outside [0, length()] the path continues straight, so that it is defined for every s:
// - s < 0: the line through the first waypoint parallel to the feed axis, behind it:
//   point(s) = q_0 + s·x̂ (the arm's base and the links not yet on the path lie on it);
// - s > length(): the line along the end tangent: point(s) = q_n + (s −
// length())·tangent(length()). On both lines the curvature is 0.
//
// Immutable once built; every const member is safe to call from any thread and does not allocate.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/planning/curve.h"
#include "core/planning/path_spec.h"

namespace cdhm::planning {

/// A marker resolved on the path.
struct Marker {
  std::string name;
  int waypoint = 0;  ///< 0-based waypoint it sits on
  double s_m = 0;    ///< its arc length
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
};

class Path : public Curve {
 public:
  /// Builds the spline. Throws PathError naming the waypoint, marker or tangent that is unusable
  /// (see findPathSpecProblem).
  explicit Path(PathSpec spec);

  /// Arc length of the spline from the first waypoint to the last, in m.
  double length() const { return m_length_m; }

  /// Position at arc length `s_m` (any s; straight continuations outside [0, length()]), in m.
  Eigen::Vector3d point(double s_m) const override;
  /// Unit tangent at `s_m` (toward growing s).
  Eigen::Vector3d tangent(double s_m) const;
  /// Curvature at `s_m`, in 1/m (0 on the straight continuations).
  double curvature(double s_m) const;
  /// Position and unit tangent together (the planner's inner loop).
  void pointAndTangent(double s_m, Eigen::Vector3d& point_m, Eigen::Vector3d& tangent) const override;

  /// Arc length of the point of the path nearest to `point_m`, searched in [s_begin_m, s_end_m]
  /// (the range may reach into the straight continuations).
  double closestArcLength(const Eigen::Vector3d& point_m, double s_begin_m, double s_end_m) const;
  /// Distance in m from `point_m` to the path within [s_begin_m, s_end_m].
  double distanceTo(const Eigen::Vector3d& point_m, double s_begin_m, double s_end_m) const;

  /// The spec it was built from (for saving).
  const PathSpec& spec() const { return m_spec; }
  /// The waypoints, in m.
  const std::vector<Eigen::Vector3d>& waypoints() const { return m_spec.waypoints_m; }
  /// Arc length of waypoint `k` (0-based), in m.
  double waypointArcLength(int k) const { return m_waypoint_s_m.at(k); }
  /// The markers, in the order of the spec.
  const std::vector<Marker>& markers() const { return m_markers; }
  /// The marker named `name`, or nullptr.
  const Marker* marker(const std::string& name) const;

  /// Points every `step_m` of arc length from s = 0 to length() (both included), for drawing.
  std::vector<Eigen::Vector3d> polyline(double step_m) const;

 private:
  // One spline segment between knots u_k and u_{k+1}: S(u) = c0 + c1·τ + c2·τ² + c3·τ³, τ = u −
  // u_k.
  struct Segment {
    Eigen::Vector3d c0, c1, c2, c3;
    double u0 = 0, u1 = 0;
  };
  // One node of the arc-length table.
  struct Node {
    double s = 0;      // arc length
    double u = 0;      // spline parameter
    double du_ds = 0;  // 1 / |dS/du|
    int segment = 0;   // the segment of the interval that starts here
  };

  void buildSpline();
  void buildArcTable();
  // Spline parameter and segment for arc length s in [0, length()].
  double parameterAt(double s, int& segment) const;
  // Derivatives of S with respect to u on a segment.
  static Eigen::Vector3d position(const Segment& g, double u);
  static Eigen::Vector3d firstDerivative(const Segment& g, double u);
  static Eigen::Vector3d secondDerivative(const Segment& g, double u);

  PathSpec m_spec;
  std::vector<Segment> m_segments;
  std::vector<Node> m_nodes;
  std::vector<int> m_bucket_node;  // for arc length b·m_bucket_width_m: the node at or before it
  double m_bucket_width_m = 0;
  std::vector<double> m_waypoint_s_m;
  std::vector<Marker> m_markers;
  double m_length_m = 0;
  Eigen::Vector3d m_end_point_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_end_tangent = Eigen::Vector3d::UnitX();
};

}  // namespace cdhm::planning
