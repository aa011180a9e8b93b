// Tests of core/planning/path_check: followable paths pass; a turn too tight for the joint limit, a
// kink, waypoints too close together and a start off the feed axis are refused at the arc length
// where they fail; the curvature bound 2·sin(θ/2)/p is exact for a planar arc.

#include "core/planning/path_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/planning/path_presets.h"
#include "tests/support/test_arm.h"

namespace cdhm::planning {
namespace {

using test::defaultArm;

double tipX() { return straightTipX(defaultArm()); }

const PathIssue* findIssue(const PathReport& r, PathIssue::Kind kind) {
  for (const PathIssue& i : r.issues)
    if (i.kind == kind) return &i;
  return nullptr;
}

// A straight run of `lead_m` then a sharp left turn through `turn_rad` of radius `radius_m`.
Path leadInThenTurn(double lead_m, double radius_m, double turn_rad) {
  PathSpec spec;
  const double x0 = tipX();
  for (double x = 0.0; x < lead_m - 1e-9; x += 0.01) spec.waypoints_m.emplace_back(x0 + x, 0, 0);
  const int n = static_cast<int>(std::ceil(turn_rad / (std::numbers::pi / 180)));
  for (int i = 0; i <= n; ++i) {
    const double phi = turn_rad * i / n;
    spec.waypoints_m.emplace_back(x0 + lead_m + radius_m * std::sin(phi),
                                  radius_m * (1 - std::cos(phi)), 0.0);
  }
  spec.end_tangent = Eigen::Vector3d(std::cos(turn_rad), std::sin(turn_rad), 0);
  return Path(spec);
}

TEST(PathCheck, PresetsWithinTheLimitsPass) {
  const double x0 = tipX();
  for (const Path& path : {straightPath(1.5, x0), arcPath(0.6, 2.0, x0), sCurvePath(1.2, 0.2, x0),
                           helixPath(0.3, 1.2, 1.0, x0), paperLikePath(x0)}) {
    const PathReport report = validatePath(defaultArm(), path);
    EXPECT_TRUE(report.ok()) << report.firstError()->message;
    EXPECT_EQ(report.firstError(), nullptr);
  }
}

TEST(PathCheck, PlanarCurvatureLimitIsExactForAnArc) {
  const auto& arm = defaultArm();
  const double p = arm.geometry.linkPitch(), theta = arm.controller.soft_limit_rad;
  const double k_limit = planarCurvatureLimit(p, theta);
  EXPECT_NEAR(k_limit, 2 * std::sin(theta / 2) / p, 1e-15);
  // Just wider than the critical radius: followed; just tighter: refused, in the arc.
  const double r_critical = 1.0 / k_limit;
  const PathReport wide = validatePath(arm, arcPath(1.01 * r_critical, 2.5, tipX()));
  EXPECT_TRUE(wide.ok()) << wide.firstError()->message;
  EXPECT_EQ(findIssue(wide, PathIssue::Kind::kCurvature), nullptr);
  const PathReport tight = validatePath(arm, arcPath(0.99 * r_critical, 2.5, tipX()));
  ASSERT_FALSE(tight.ok());
  const PathIssue* limit = findIssue(tight, PathIssue::Kind::kJointLimit);
  ASSERT_NE(limit, nullptr);
  EXPECT_GT(std::abs(limit->value), theta);
  EXPECT_LT(std::abs(limit->value), theta + 0.02);
  EXPECT_GT(limit->s_m, 0.0);
  EXPECT_NE(findIssue(tight, PathIssue::Kind::kCurvature), nullptr);
}

TEST(PathCheck, TightTurnIsRefusedWhereItFails) {
  // 0.4 m straight, then a turn of radius 0.2 m: a joint there would need 2·asin(p/2R) ≈ 44°.
  const Path path = leadInThenTurn(0.4, 0.2, 1.5);
  const PathReport report = validatePath(defaultArm(), path);
  ASSERT_FALSE(report.ok());
  const PathIssue* error = report.firstError();
  ASSERT_NE(error, nullptr);
  EXPECT_EQ(error->kind, PathIssue::Kind::kJointLimit);
  EXPECT_NEAR(error->s_m, 0.4, 0.15) << error->message;
  EXPECT_GE(error->index, 1);
  EXPECT_LE(error->index, 12);
  EXPECT_NE(error->message.find("the limit is 28.00 deg"), std::string::npos) << error->message;
  // The geometric check points at the same place.
  const PathIssue* curvature = findIssue(report, PathIssue::Kind::kCurvature);
  ASSERT_NE(curvature, nullptr);
  EXPECT_FALSE(curvature->error);
  EXPECT_NEAR(curvature->s_m, 0.4, 0.03) << curvature->message;
  EXPECT_NEAR(curvature->value, 5.0, 1.0);
}

TEST(PathCheck, KinkIsRefusedWhereItFails) {
  // A right-angle corner at s = 0.5 m: the spline rounds it with a curvature no joint can follow.
  PathSpec spec;
  const double x0 = tipX();
  spec.waypoints_m = {Eigen::Vector3d(x0, 0, 0), Eigen::Vector3d(x0 + 0.25, 0, 0),
                      Eigen::Vector3d(x0 + 0.5, 0, 0), Eigen::Vector3d(x0 + 0.5, 0.25, 0),
                      Eigen::Vector3d(x0 + 0.5, 0.5, 0)};
  const Path path(spec);
  const PathReport report = validatePath(defaultArm(), path);
  ASSERT_FALSE(report.ok());
  const PathIssue* error = report.firstError();
  EXPECT_EQ(error->kind, PathIssue::Kind::kJointLimit);
  EXPECT_NEAR(error->s_m, path.waypointArcLength(2), 0.15) << error->message;
  const PathIssue* curvature = findIssue(report, PathIssue::Kind::kCurvature);
  ASSERT_NE(curvature, nullptr);
  EXPECT_LT(curvature->s_m, path.waypointArcLength(2));
  EXPECT_GT(curvature->s_end_m, path.waypointArcLength(2));
}

TEST(PathCheck, TooCloseWaypointsAreRefusedAtTheirArcLength) {
  PathSpec spec;
  const double x0 = tipX();
  spec.waypoints_m = {Eigen::Vector3d(x0, 0, 0), Eigen::Vector3d(x0 + 0.3, 0.01, 0),
                      Eigen::Vector3d(x0 + 0.3005, 0.01, 0), Eigen::Vector3d(x0 + 0.6, 0.03, 0)};
  const Path path(spec);
  const PathReport report = validatePath(defaultArm(), path);
  ASSERT_FALSE(report.ok());
  const PathIssue* spacing = findIssue(report, PathIssue::Kind::kWaypointSpacing);
  ASSERT_NE(spacing, nullptr);
  EXPECT_TRUE(spacing->error);
  EXPECT_EQ(spacing->index, 2);
  EXPECT_DOUBLE_EQ(spacing->s_m, path.waypointArcLength(2));
  EXPECT_NEAR(spacing->value, 0.0005, 1e-12);
  EXPECT_NE(spacing->message.find("waypoints 1 and 2 are 0.5 mm apart"), std::string::npos)
      << spacing->message;
}

TEST(PathCheck, StartOffTheFeedAxisIsRefused) {
  PathSpec spec;
  spec.waypoints_m = {Eigen::Vector3d(2.0, 0.01, 0), Eigen::Vector3d(2.5, 0.01, 0)};
  const PathReport report = validatePath(defaultArm(), Path(spec));
  ASSERT_FALSE(report.ok());
  const PathIssue* off = findIssue(report, PathIssue::Kind::kStartOffFeedAxis);
  ASSERT_NE(off, nullptr);
  EXPECT_EQ(off->s_m, 0.0);
  EXPECT_NEAR(off->value, 0.01, 1e-15);
}

TEST(PathCheck, FeedThatPullsJointOneOntoACurveIsADeviation) {
  // A path that starts behind joint 1's place at f_b = 0: joint 1 would have to leave the axis.
  const auto& arm = defaultArm();
  const TipFollowingPlanner planner(arm, arcPath(0.8, 1.0, 0.1));
  const PathReport report = validatePath(planner, 0.0, 0.2);
  ASSERT_FALSE(report.ok());
  const PathIssue* dev = findIssue(report, PathIssue::Kind::kDeviation);
  ASSERT_NE(dev, nullptr);
  EXPECT_EQ(dev->index, 1);
  EXPECT_NEAR(dev->feed_m, 0.0, 1e-12);
  EXPECT_GT(dev->value, 1e-3);
}

}  // namespace
}  // namespace cdhm::planning
