#pragma once
// The path checker's clearance (docs/environments.md): a planned path whose swept body comes
// within the environment's margin is refused before motion, naming the arc length, the part and
// the solid.

#include <optional>
#include <string>

#include "core/env/clearance.h"
#include "core/planning/tip_following_planner.h"

namespace cdhm::env {

/// Where a path's body first comes within the margin.
struct PathClearanceIssue {
  double feed_m = 0;  ///< the feed at which it does
  double s_m = 0;     ///< the tip's arc length on the path there
  ClearanceResult clearance;
  std::string message;  ///< "its body enters the margin of cell at s = 0.412 m (feed 0.210 m): link 7 comes within 12.3 mm
                        ///< of left post (margin 20 mm + 3 mm for tracking)"
};

/// Plans the body at every feed from `feed_begin_m` to `feed_end_m` in steps of `step_m` (both
/// ends included; the fixture lets the body move at most its max_step_m a cycle, and 1 mm of feed
/// moves no point of a tip-following body by more than about 1 mm) and returns the first within
/// `margin_m` + `tracking_m` of a solid (where the fixture would stop it: fixture.h), or nothing.
std::optional<PathClearanceIssue> checkPathClearance(const planning::TipFollowingPlanner& planner, double feed_begin_m,
                                                     double feed_end_m, Clearance& clearance, double margin_m,
                                                     double tracking_m, double step_m = 0.001);

}  // namespace cdhm::env
