#include "core/env/path_clearance.h"

#include <cmath>
#include <cstdio>

namespace cdhm::env {

std::optional<PathClearanceIssue> checkPathClearance(const planning::TipFollowingPlanner& planner, double feed_begin_m,
                                                     double feed_end_m, Clearance& clearance, double margin_m,
                                                     double tracking_m, double step_m) {
  planning::TipFollowingPlan plan;
  plan.resize(planner.joints());
  model::ArmPose pose;
  ArmBody body;
  ClearanceResult out;
  const double dir = feed_end_m >= feed_begin_m ? 1.0 : -1.0;
  const long steps = std::lround(std::ceil(std::abs(feed_end_m - feed_begin_m) / step_m));
  for (long k = 0; k <= steps; ++k) {
    const double feed = k == steps ? feed_end_m : feed_begin_m + dir * static_cast<double>(k) * step_m;
    planner.plan(feed, plan);
    clearance.compute(plan.angles_rad, feed, pose, body, out);
    if (out.distance_m >= margin_m + tracking_m) continue;
    PathClearanceIssue issue;
    issue.feed_m = feed;
    issue.s_m = plan.tip_s_m;
    issue.clearance = out;
    char text[320];
    std::snprintf(text, sizeof text,
                  "its body enters the margin of %s at s = %.3f m (feed %.3f m): %s comes within %.1f mm of %s "
                  "(margin %.0f mm + %.0f mm for tracking)",
                  clearance.environment().name.c_str(), plan.tip_s_m, feed, partName(clearance.arm(), out.part).c_str(), out.distance_m * 1e3,
                  clearance.environment().solids[static_cast<std::size_t>(out.solid)].name.c_str(), margin_m * 1e3,
                  tracking_m * 1e3);
    issue.message = text;
    return issue;
  }
  return std::nullopt;
}

}  // namespace cdhm::env
