#pragma once
// The plain data of a path, as a file or a GUI gives it: waypoints, markers and end conditions.
// A loader of any format (CSV here, JSON in core/io) fills a PathSpec; `Path` turns it into a
// curve. Positions are in metres in the base frame B of docs/kinematics.md (x along the feed, z up,
// y left).

#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cdhm::planning {

/// A refused path input. `where` says where ("waypoints_m[3]", "line 5, column 2 (y_m)", a file
/// name in front where known), `reason` what is wrong; what() is "where: reason".
class PathError : public std::invalid_argument {
 public:
  PathError(std::string where, std::string reason);
  const std::string& where() const { return m_where; }
  const std::string& reason() const { return m_reason; }

 private:
  std::string m_where;
  std::string m_reason;
};

/// A named point of the path, placed on a waypoint (the tip visits markers; Fig. 12 of the paper).
struct MarkerSpec {
  std::string name;  ///< non-empty, unique within a path
  int waypoint = 0;  ///< 0-based index into PathSpec::waypoints_m
};

/// Everything that defines a path. The spline runs through the waypoints in order.
struct PathSpec {
  std::vector<Eigen::Vector3d> waypoints_m;  ///< at least 2, finite, no two consecutive equal
  std::vector<MarkerSpec> markers;
  /// Direction the path leaves its first waypoint in (any length, normalised); nullopt: a natural
  /// spline end (zero second derivative). The default +x leaves the feed axis without a corner.
  std::optional<Eigen::Vector3d> start_tangent = Eigen::Vector3d::UnitX();
  /// Direction the path arrives at its last waypoint in; nullopt (default): a natural end.
  std::optional<Eigen::Vector3d> end_tangent;
};

/// A problem found in a PathSpec: the 0-based waypoint (or marker) index it concerns and why.
struct PathSpecProblem {
  enum class Subject { kPath, kWaypoint, kMarker, kStartTangent, kEndTangent };
  Subject subject = Subject::kPath;
  int index = -1;  ///< waypoint or marker index; -1 for the path as a whole or a tangent
  std::string reason;
};

/// How far from the base a waypoint may be and how long the polyline through the waypoints may be,
/// in m: far beyond any arm's reach, and what bounds the spline's arc-length table (a node every
/// 4 mm) so that a bad file cannot make it allocate without end.
inline constexpr double kMaxPathExtent_m = 100.0;

/// Checks a spec: fewer than 2 waypoints, a non-finite coordinate or one beyond ±kMaxPathExtent_m,
/// two consecutive waypoints at the same point (closer than 1e-9 m), a polyline through the
/// waypoints longer than kMaxPathExtent_m, a marker on a missing waypoint, an empty or repeated
/// marker name, a zero or non-finite tangent. Returns the first problem, or nullopt when the spec
/// is usable.
std::optional<PathSpecProblem> findPathSpecProblem(const PathSpec& spec);

/// The problem as a PathError with `where` = "waypoints_m[k]", "markers[k]", "start_tangent", …
[[noreturn]] void throwPathSpecProblem(const PathSpecProblem& problem);

}  // namespace cdhm::planning
