// Tests of core/planning/path_presets: each preset is the curve it says (against the analytic
// curve), leaves the feed axis along +x, and the paper-like curve carries its six markers.

#include "core/planning/path_presets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/planning/path_check.h"
#include "core/planning/tip_following_planner.h"
#include "tests/support/test_arm.h"

namespace cdhm::planning {
namespace {

constexpr double kPi = std::numbers::pi;

void expectLeavesFeedAxis(const Path& path, double start_x) {
  EXPECT_NEAR((path.point(0.0) - Eigen::Vector3d(start_x, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((path.tangent(0.0) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
}

TEST(PathPresets, Straight) {
  const Path path = straightPath(1.5, 2.0);
  expectLeavesFeedAxis(path, 2.0);
  EXPECT_NEAR(path.length(), 1.5, 1e-14);
  for (double s = 0; s <= 1.5; s += 0.1) {
    EXPECT_NEAR((path.point(s) - Eigen::Vector3d(2.0 + s, 0, 0)).norm(), 0.0, 1e-14);
    EXPECT_EQ(path.curvature(s), 0.0);
  }
}

TEST(PathPresets, ArcIsACircleOfItsRadius) {
  const double R = 0.6, angle = 150 * kPi / 180;
  for (const double side : {1.0, -1.0}) {
    const Path path = arcPath(R, side * angle, 2.0);
    expectLeavesFeedAxis(path, 2.0);
    EXPECT_NEAR(path.length(), R * angle, 1e-9);
    const Eigen::Vector3d centre(2.0, side * R, 0.0);
    for (double s = 0; s <= path.length(); s += 0.01) {
      const Eigen::Vector3d p = path.point(s);
      EXPECT_NEAR((p - centre).norm(), R, 1e-9) << "s = " << s;
      EXPECT_EQ(p.z(), 0.0);
      EXPECT_NEAR(path.curvature(s), 1.0 / R, 2e-4) << "s = " << s;
      // At arc length s the angle turned is s/R.
      EXPECT_NEAR(
          (p - Eigen::Vector3d(2.0 + R * std::sin(s / R), side * R * (1 - std::cos(s / R)), 0.0))
              .norm(),
          0.0, 1e-9)
          << "s = " << s;
    }
  }
  EXPECT_THROW(arcPath(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(arcPath(0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(arcPath(0.5, 7.0), std::invalid_argument);
}

TEST(PathPresets, SCurveEndsParallelAndOffset) {
  const double L = 1.2, offset = 0.25;
  const Path path = sCurvePath(L, offset, 2.0);
  expectLeavesFeedAxis(path, 2.0);
  EXPECT_NEAR((path.waypoints().back() - Eigen::Vector3d(2.0 + L, offset, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((path.tangent(path.length()) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
  // Largest curvature of y = a(x/L − sin(2πx/L)/2π): κ = |y''|/(1 + y'²)^{3/2}, maximised over x.
  double k_analytic = 0;
  for (double x = 0; x <= L; x += 1e-5) {
    const double y1 = offset / L * (1 - std::cos(2 * kPi * x / L));
    const double y2 = offset * 2 * kPi / (L * L) * std::sin(2 * kPi * x / L);
    k_analytic = std::max(k_analytic, std::abs(y2) / std::pow(1 + y1 * y1, 1.5));
  }
  double k_max = 0;
  for (double s = 0; s <= path.length(); s += 1e-4) k_max = std::max(k_max, path.curvature(s));
  EXPECT_NEAR(k_max, k_analytic, 1e-3 * k_analytic);
  EXPECT_LT(k_max, 2 * kPi * offset / (L * L));
  EXPECT_NEAR(path.curvature(0.0), 0.0, 0.01);
}

TEST(PathPresets, HelixHasConstantCurvatureAndRadius) {
  const double R = 0.3, rise = 1.2, turns = 1.0;
  const double c = rise / (2 * kPi);
  const Path path = helixPath(R, rise, turns, 2.0);
  expectLeavesFeedAxis(path, 2.0);
  EXPECT_NEAR(path.length(), 2 * kPi * turns * std::hypot(R, c), 1e-8);
  // Its axis: through start + R·ŷ, along the rotated z axis (sin γ, 0, cos γ).
  const double gamma = std::atan2(c, R);
  const Eigen::Vector3d axis(std::sin(gamma), 0, std::cos(gamma));
  const Eigen::Vector3d on_axis(2.0, R, 0.0);
  for (double s = 0; s <= path.length(); s += 0.02) {
    const Eigen::Vector3d v = path.point(s) - on_axis;
    EXPECT_NEAR((v - v.dot(axis) * axis).norm(), R, 1e-9) << "s = " << s;
    EXPECT_NEAR(path.curvature(s), R / (R * R + c * c), 2e-4) << "s = " << s;
  }
  // Out of every plane: it turns left (+y) and climbs (+z).
  EXPECT_GT(path.point(0.3).y(), 0.05);
  EXPECT_GT(path.point(path.length()).z(), 0.5);
}

TEST(PathPresets, PaperLikeCurveVisitsSixMarkersWithinTheFeedTravel) {
  const auto& arm = test::defaultArm();
  const double x0 = straightTipX(arm);
  EXPECT_NEAR(x0, 2.0, 1e-12);
  const Path path = paperLikePath(x0);
  expectLeavesFeedAxis(path, x0);
  EXPECT_GT(path.length(), 1.0);
  EXPECT_LT(path.length(), 1.5);
  ASSERT_EQ(path.markers().size(), 6u);
  double previous = 0.0;
  for (int m = 0; m < 6; ++m) {
    EXPECT_EQ(path.markers()[m].name, "M" + std::to_string(m + 1));
    EXPECT_GT(path.markers()[m].s_m, previous + 0.1);
    previous = path.markers()[m].s_m;
  }
  // A 3D curve: it leaves the x–y and the x–z planes.
  EXPECT_GT(path.marker("M4")->point_m.y(), 0.1);
  EXPECT_GT(path.marker("M6")->point_m.z(), 0.15);
  // The arm follows it within its soft limit over its whole feed travel, and the tip reaches M6.
  const PathReport report = validatePath(arm, path);
  EXPECT_TRUE(report.ok()) << (report.firstError() ? report.firstError()->message : "");
  EXPECT_LT(report.max_curvature_per_m, report.curvature_limit_per_m);
  const TipFollowingPlanner planner(arm, path);
  EXPECT_LT(planner.feedForTipAt(path.marker("M6")->s_m), arm.feed.travel_max_m);
}

TEST(PathPresets, RefuseNonsense) {
  EXPECT_THROW(straightPath(0.0), std::invalid_argument);
  EXPECT_THROW(sCurvePath(-1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(helixPath(0.3, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(helixPath(0.3, 1.0, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace cdhm::planning
