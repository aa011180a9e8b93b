#include "core/planning/path_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace cdhm::planning {

namespace {

constexpr double kCurvatureStep_m = 0.001;
constexpr double kFeedStep_m = 0.001;
constexpr double kOnAxis_m = 1e-6;

double mm(double m) { return m * 1e3; }
double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

// printf-style formatting into a std::string (messages only).
template <typename... Args>
std::string format(const char* fmt, Args... args) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, fmt, args...);
  return buffer;
}

}  // namespace

PathLimits PathLimits::forArm(const model::ArmModel& arm) {
  PathLimits limits;
  limits.pitch_m = arm.geometry.linkPitch();
  limits.joint_limit_rad = arm.controller.soft_limit_rad;
  return limits;
}

double planarCurvatureLimit(double pitch_m, double joint_limit_rad) {
  return 2.0 * std::sin(0.5 * joint_limit_rad) / pitch_m;
}

bool PathReport::ok() const {
  return std::none_of(issues.begin(), issues.end(), [](const PathIssue& i) { return i.error; });
}

const PathIssue* PathReport::firstError() const {
  const PathIssue* first = nullptr;
  for (const PathIssue& i : issues)
    if (i.error && (first == nullptr || i.s_m < first->s_m)) first = &i;
  return first;
}

PathReport checkPathGeometry(const Path& path, const PathLimits& limits) {
  PathReport report;
  report.curvature_limit_per_m = planarCurvatureLimit(limits.pitch_m, limits.joint_limit_rad);
  const std::vector<Eigen::Vector3d>& q = path.waypoints();

  // Waypoints closer than the minimum spacing.
  for (int k = 1; k < static_cast<int>(q.size()); ++k) {
    const double d = (q[k] - q[k - 1]).norm();
    if (d >= limits.min_spacing_m) continue;
    PathIssue issue{PathIssue::Kind::kWaypointSpacing,
                    true,
                    path.waypointArcLength(k),
                    path.waypointArcLength(k),
                    k,
                    0.0,
                    d,
                    {}};
    issue.message =
        format("waypoints %d and %d are %.3g mm apart at s = %.1f mm (at least %.3g mm needed)",
               k - 1, k, mm(d), mm(issue.s_m), mm(limits.min_spacing_m));
    report.issues.push_back(issue);
  }

  // The start on the feed axis, where the arm's straight part comes from.
  const double off_axis = std::hypot(q.front().y(), q.front().z());
  if (off_axis > kOnAxis_m) {
    PathIssue issue{PathIssue::Kind::kStartOffFeedAxis, true, 0.0, 0.0, 0, 0.0, off_axis, {}};
    issue.message = format(
        "the path starts %.3g mm off the feed axis (y = %.3g mm, z = %.3g mm); it must start at "
        "y = z = 0",
        mm(off_axis), mm(q.front().y()), mm(q.front().z()));
    report.issues.push_back(issue);
  }

  // Stretches of too much curvature for a planar bend.
  const int steps = std::max(1, static_cast<int>(std::ceil(path.length() / kCurvatureStep_m)));
  bool inside = false;
  PathIssue stretch;
  for (int i = 0; i <= steps; ++i) {
    const double s = path.length() * i / steps;
    const double k = path.curvature(s);
    report.max_curvature_per_m = std::max(report.max_curvature_per_m, k);
    const bool over = k > report.curvature_limit_per_m;
    if (over && !inside) {
      stretch = PathIssue{PathIssue::Kind::kCurvature, false, s, s, -1, 0.0, k, {}};
      inside = true;
    }
    if (over) {
      stretch.s_end_m = s;
      stretch.value = std::max(stretch.value, k);
    }
    if (inside && (!over || i == steps)) {
      stretch.message = format(
          "curvature up to %.3g 1/m from s = %.1f mm to %.1f mm; a planar bend there needs more "
          "than the joint limit %.1f deg (above %.3g 1/m)",
          stretch.value, mm(stretch.s_m), mm(stretch.s_end_m), deg(limits.joint_limit_rad),
          report.curvature_limit_per_m);
      report.issues.push_back(stretch);
      inside = false;
    }
  }
  return report;
}

void checkTipFollowing(const TipFollowingPlanner& planner, double feed_begin_m, double feed_end_m,
                       double feed_step_m, double max_deviation_m, PathReport& report) {
  if (feed_end_m < feed_begin_m) std::swap(feed_begin_m, feed_end_m);
  const int steps = std::max(
      1, static_cast<int>(std::ceil((feed_end_m - feed_begin_m) / std::max(feed_step_m, 1e-6))));
  TipFollowingPlan plan;
  plan.resize(planner.joints());
  bool limit_found = false, deviation_found = false;
  for (int i = 0; i <= steps && !(limit_found && deviation_found); ++i) {
    const double feed = feed_begin_m + (feed_end_m - feed_begin_m) * i / steps;
    planner.plan(feed, plan);
    // The first joint beyond the limit.
    if (!plan.withinLimits() && !limit_found) {
      limit_found = true;
      PathIssue issue{PathIssue::Kind::kJointLimit, true, plan.limited_s_m,       plan.limited_s_m,
                      plan.limited_joint,           feed, plan.limited_angle_rad, {}};
      issue.message = format(
          "joint %d would need %.2f deg at s = %.1f mm (feed %.1f mm); the limit is %.2f deg",
          plan.limited_joint, deg(plan.limited_angle_rad), mm(plan.limited_s_m), mm(feed),
          deg(planner.jointLimit()));
      report.issues.push_back(issue);
    }
    // The first centre off the path that no limited joint explains.
    if (plan.withinLimits() && !deviation_found && plan.max_deviation_m > max_deviation_m) {
      int joint = 0;
      plan.deviation_m.maxCoeff(&joint);
      double s = plan.center_s_m[joint], dev = plan.deviation_m[joint];
      ++joint;
      if (plan.tip_deviation_m > dev) {
        joint = planner.joints() + 1;
        s = plan.tip_s_m;
        dev = plan.tip_deviation_m;
      }
      deviation_found = true;
      PathIssue issue{PathIssue::Kind::kDeviation, true, s, s, joint, feed, dev, {}};
      const std::string what =
          joint > planner.joints() ? std::string("the tip") : "joint " + std::to_string(joint);
      issue.message =
          format("%s is %.3g mm off the path at s = %.1f mm (feed %.1f mm)%s", what.c_str(),
                 mm(dev), mm(s), mm(feed),
                 plan.center_s_m[0] > 0.0
                     ? "; joint 1 is past the start of the path and cannot leave the feed axis"
                     : "");
      report.issues.push_back(issue);
    }
  }
}

PathReport validatePath(const model::ArmModel& arm, const Path& path) {
  const TipFollowingPlanner planner(arm, path);
  const PathLimits limits = PathLimits::forArm(arm);
  return validatePath(planner, arm.feed.travel_min_m, arm.feed.travel_max_m, limits.min_spacing_m,
                      limits.max_deviation_m);
}

PathReport validatePath(const TipFollowingPlanner& planner, double feed_begin_m, double feed_end_m,
                        double min_spacing_m, double max_deviation_m) {
  PathLimits limits;
  limits.pitch_m = planner.pitch();
  limits.joint_limit_rad = planner.jointLimit();
  limits.min_spacing_m = min_spacing_m;
  limits.max_deviation_m = max_deviation_m;
  PathReport report = checkPathGeometry(planner.path(), limits);
  checkTipFollowing(planner, feed_begin_m, feed_end_m, kFeedStep_m, max_deviation_m, report);
  return report;
}

}  // namespace cdhm::planning
