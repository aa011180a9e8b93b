#pragma once
// Whether an arm can follow a path, and where (arc length) it cannot.
//
// Two kinds of check:
// - geometric (the path alone): waypoints closer than a minimum spacing, a start off the feed axis,
//   and stretches where the curvature exceeds 2·sin(θ/2)/p, the curvature at which a planar bend of
//   chords of length p needs exactly θ at a joint. That bound is exact for a bend in a plane that
//   holds one of the joint's axes (e.g. a path in the x–y plane) and conservative otherwise (a
//   joint can split a bend over α and β), so it is a warning;
// - exact (the planner itself): the planner is run over a range of feeds and every solved angle is
//   compared with the limit, and every joint centre's deviation from the path with a tolerance;
//   the first failure is an error with the arc length of the joint where it fails.
// A path is refused when the report has an error.

#include <string>
#include <vector>

#include "core/model/arm_model.h"
#include "core/planning/path.h"
#include "core/planning/tip_following_planner.h"

namespace cdhm::planning {

/// What a path is checked against.
struct PathLimits {
  double pitch_m = 0;             ///< joint centre spacing 2h + L_tube
  double joint_limit_rad = 0;     ///< limit of |α| and |β|
  double min_spacing_m = 0.001;   ///< consecutive waypoints must be at least this far apart
  double max_deviation_m = 1e-6;  ///< tolerance of a joint centre's distance to its target

  /// The arm's pitch and soft limit (arm.controller.soft_limit_rad), default spacing and tolerance.
  static PathLimits forArm(const model::ArmModel& arm);
};

/// The curvature in 1/m at which a planar bend between chords of length `pitch_m` on a circle needs
/// exactly `joint_limit_rad` at a joint: 2·sin(θ/2)/p.
double planarCurvatureLimit(double pitch_m, double joint_limit_rad);

/// One finding.
struct PathIssue {
  enum class Kind {
    kWaypointSpacing,   ///< error: two consecutive waypoints closer than min_spacing_m
    kStartOffFeedAxis,  ///< error: the first waypoint is not on the feed axis (y = z = 0)
    kCurvature,         ///< warning: curvature above planarCurvatureLimit over [s_m, s_end_m]
    kJointLimit,        ///< error: a solved angle beyond the limit (exact)
    kDeviation,         ///< error: a joint centre off the path by more than max_deviation_m (exact)
  };
  Kind kind = Kind::kCurvature;
  bool error = false;
  double s_m = 0;      ///< where it fails: arc length along the path, in m
  double s_end_m = 0;  ///< end of the stretch (kCurvature), else = s_m
  int index = -1;      ///< waypoint (kWaypointSpacing, 0-based) or joint (1-based) it concerns
  double feed_m = 0;   ///< feed at which it first fails (exact checks)
  double value =
      0;  ///< the offending value: spacing m, offset m, curvature 1/m, angle rad, deviation m
  std::string message;  ///< one sentence with the numbers and units, for the operator
};

/// Every finding about one path.
struct PathReport {
  std::vector<PathIssue> issues;
  double max_curvature_per_m = 0;    ///< largest curvature on [0, length()]
  double curvature_limit_per_m = 0;  ///< planarCurvatureLimit of the limits used

  /// True when there is no error (warnings allowed).
  bool ok() const;
  /// The error with the smallest arc length, or nullptr.
  const PathIssue* firstError() const;
};

/// The geometric checks of the header comment; curvature sampled every 1 mm.
PathReport checkPathGeometry(const Path& path, const PathLimits& limits);

/// The exact check: runs `planner` at feeds from `feed_begin_m` to `feed_end_m` every `feed_step_m`
/// (both ends included) and appends the first joint-limit failure and the first deviation beyond
/// `max_deviation_m` (not caused by a limited joint) to `report`.
void checkTipFollowing(const TipFollowingPlanner& planner, double feed_begin_m, double feed_end_m,
                       double feed_step_m, double max_deviation_m, PathReport& report);

/// Both checks for `arm` on `path` over the arm's feed travel (arm.feed.travel_min_m..max_m), every
/// 1 mm, with PathLimits::forArm.
PathReport validatePath(const model::ArmModel& arm, const Path& path);

/// Both checks over feeds [feed_begin_m, feed_end_m] every 1 mm, with the planner's pitch and
/// limit.
PathReport validatePath(const TipFollowingPlanner& planner, double feed_begin_m, double feed_end_m,
                        double min_spacing_m = 0.001, double max_deviation_m = 1e-6);

}  // namespace cdhm::planning
