#include "core/planning/path_spec.h"

#include <cmath>
#include <set>

namespace cdhm::planning {

namespace {

// Closer than this, two waypoints are the same point (the spline's chord parameter would not grow).
constexpr double kSamePoint_m = 1e-9;

PathSpecProblem problem(PathSpecProblem::Subject subject, int index, std::string reason) {
  return PathSpecProblem{subject, index, std::move(reason)};
}

}  // namespace

PathError::PathError(std::string where, std::string reason)
    : std::invalid_argument(where.empty() ? reason : where + ": " + reason),
      m_where(std::move(where)),
      m_reason(std::move(reason)) {}

std::optional<PathSpecProblem> findPathSpecProblem(const PathSpec& spec) {
  using Subject = PathSpecProblem::Subject;
  const int n = static_cast<int>(spec.waypoints_m.size());
  // Every coordinate finite and within reach, no two consecutive waypoints at the same point, the
  // whole polyline within kMaxPathExtent_m (found by fuzzing: a waypoint 1e40 m away overflowed
  // the arc-length table's node count, one 1e6 m away made it allocate 250 million nodes).
  double polyline_m = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d& w = spec.waypoints_m[k];
    if (!w.allFinite()) return problem(Subject::kWaypoint, k, "coordinate is not a finite number");
    if (w.cwiseAbs().maxCoeff() > kMaxPathExtent_m)
      return problem(Subject::kWaypoint, k,
                     "is more than " + std::to_string(static_cast<int>(kMaxPathExtent_m)) +
                         " m from the base (coordinates in metres?)");
    if (k == 0) continue;
    const double chord = (w - spec.waypoints_m[k - 1]).norm();
    if (chord < kSamePoint_m)
      return problem(Subject::kWaypoint, k,
                     "same point as waypoint " + std::to_string(k - 1) + " (duplicate)");
    polyline_m += chord;
    if (polyline_m > kMaxPathExtent_m)
      return problem(Subject::kWaypoint, k,
                     "the path up to this waypoint is longer than " +
                         std::to_string(static_cast<int>(kMaxPathExtent_m)) + " m");
  }
  if (n < 2)
    return problem(Subject::kPath, -1,
                   "a path needs at least 2 waypoints, got " + std::to_string(n));
  // Markers on existing waypoints, with unique non-empty names.
  std::set<std::string> names;
  for (int m = 0; m < static_cast<int>(spec.markers.size()); ++m) {
    const MarkerSpec& marker = spec.markers[m];
    if (marker.name.empty()) return problem(Subject::kMarker, m, "marker name is empty");
    if (marker.waypoint < 0 || marker.waypoint >= n)
      return problem(Subject::kMarker, m,
                     "marker \"" + marker.name + "\" is on waypoint " +
                         std::to_string(marker.waypoint) + ", but the path has waypoints 0.." +
                         std::to_string(n - 1));
    if (!names.insert(marker.name).second)
      return problem(Subject::kMarker, m, "marker name \"" + marker.name + "\" is used twice");
  }
  // End tangents: directions, so finite and not zero.
  const auto badTangent = [](const std::optional<Eigen::Vector3d>& t) {
    return t && (!t->allFinite() || t->norm() < 1e-12);
  };
  if (badTangent(spec.start_tangent))
    return problem(Subject::kStartTangent, -1, "must be a finite, non-zero direction");
  if (badTangent(spec.end_tangent))
    return problem(Subject::kEndTangent, -1, "must be a finite, non-zero direction");
  return std::nullopt;
}

void throwPathSpecProblem(const PathSpecProblem& p) {
  using Subject = PathSpecProblem::Subject;
  std::string where;
  switch (p.subject) {
    case Subject::kPath:
      where = "waypoints_m";
      break;
    case Subject::kWaypoint:
      where = "waypoints_m[" + std::to_string(p.index) + "]";
      break;
    case Subject::kMarker:
      where = "markers[" + std::to_string(p.index) + "]";
      break;
    case Subject::kStartTangent:
      where = "start_tangent";
      break;
    case Subject::kEndTangent:
      where = "end_tangent";
      break;
  }
  throw PathError(where, p.reason);
}

}  // namespace cdhm::planning
