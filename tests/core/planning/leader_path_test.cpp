// Tests of core/planning/leader_path: the backbone it starts as (the chain reproduces the arm's own
// angles on it), growth against the analytic circle and the senses of yaw and pitch, the exact
// distance against a brute-force search, cutting and growing again, the bound on its pieces, and
// the path file it saves (a spline within 0.05 mm of it).

#include "core/planning/leader_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/planning/path.h"
#include "core/planning/tip_following_planner.h"
#include "tests/support/test_arm.h"

namespace cdhm::planning {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const model::ArmModel& arm() { return test::defaultArm(); }

TEST(LeaderPath, StartsAsTheStraightArmOnTheFeedAxis) {
  LeaderPath l(arm(), LeaderPath::capacityFor(arm()));
  const double x1 = arm().geometry.base_tube_length_m + arm().geometry.disk_height_m;
  EXPECT_NEAR(l.startX(), x1, 1e-12);
  const double body = (arm().joints() - 1) * arm().geometry.linkPitch() + arm().geometry.disk_height_m +
                      arm().geometry.tube_length_m;
  EXPECT_NEAR(l.length(), body, 1e-12);
  for (double s : {-0.5, 0.0, 0.3, 1.0, body, body + 0.2}) {
    Eigen::Vector3d p, t;
    l.pointAndTangent(s, p, t);
    EXPECT_NEAR((p - Eigen::Vector3d(x1 + s, 0, 0)).norm(), 0.0, 1e-12) << s;
    EXPECT_NEAR((t - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12) << s;
  }
}

TEST(LeaderPath, TheChainOnTheBackboneOfABentArmReproducesItsAngles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-25 * kDeg, 25 * kDeg);
  LeaderPath l(arm(), LeaderPath::capacityFor(arm()));
  const TipFollowingChain chain(arm(), arm().controller.soft_limit_rad);
  TipFollowingPlan plan;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(arm().angles());
    for (int k = 0; k < q.size(); ++k) q[k] = angle(rng);
    const double feed = 0.3 * trial / 20.0;
    l.reset(q, feed);
    chain.plan(l, l.startX(), feed, plan);
    EXPECT_LT((plan.angles_rad - q).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    EXPECT_LT(plan.max_deviation_m, 1e-9);
    EXPECT_TRUE(plan.withinLimits());
  }
}

TEST(LeaderPath, GrowsOnTheCircleOfItsCurvatureYawTowardYPitchTowardZ) {
  LeaderPath l(arm(), LeaderPath::capacityFor(arm()));
  const double from = l.length();
  const Eigen::Vector3d p0 = l.endPoint();
  const double kappa = 2.0;  // rad/m: a 0.5 m radius
  // Yaw: a circle in the x-y plane through the end, centred 0.5 m toward +y.
  l.setHeading(kappa, 0.0);
  ASSERT_TRUE(l.extendTo(from + 0.4));
  const Eigen::Vector3d centre = p0 + Eigen::Vector3d(0, 1 / kappa, 0);
  for (double s = from; s <= from + 0.4; s += 0.0137) {
    const Eigen::Vector3d p = l.point(s);
    EXPECT_NEAR((p - centre).norm(), 1 / kappa, 1e-12) << s;
    EXPECT_NEAR(p.z(), 0.0, 1e-12);
    EXPECT_NEAR(std::atan2(p.x() - centre.x(), centre.y() - p.y()), kappa * (s - from), 1e-9) << s;
  }
  EXPECT_NEAR(std::atan2(l.endFrame()(1, 0), l.endFrame()(0, 0)), 0.8, 1e-9);  // turned 0.8 rad toward +y
  // Pitch from a fresh start: toward +z (the sense of β), staying in the x-z plane.
  l.reset(Eigen::VectorXd::Zero(arm().angles()), 0.0);
  l.setHeading(0.0, kappa);
  ASSERT_TRUE(l.extendTo(from + 0.3));
  EXPECT_GT(l.endPoint().z(), 0.0);
  EXPECT_NEAR(l.endPoint().y(), 0.0, 1e-12);
  EXPECT_NEAR(std::atan2(l.endFrame()(2, 0), l.endFrame()(0, 0)), 0.6, 1e-9);
  // The frame does not twist: its y axis stays the base's y (a pure pitch turns about it).
  EXPECT_NEAR((l.endFrame().col(1) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
}

TEST(LeaderPath, DistanceIsTheNearestPointOfABruteForceSearch) {
  LeaderPath l(arm(), LeaderPath::capacityFor(arm()));
  const double from = l.length();
  l.setHeading(2.5, -1.0);
  ASSERT_TRUE(l.extendTo(from + 0.2));
  l.setHeading(-1.0, 2.0);
  ASSERT_TRUE(l.extendTo(from + 0.4));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> off(-0.05, 0.05), along(from - 0.1, from + 0.45);
  for (int k = 0; k < 50; ++k) {
    const double s_near = along(rng);
    const Eigen::Vector3d q = l.point(s_near) + Eigen::Vector3d(off(rng), off(rng), off(rng));
    const double a = s_near - 0.08, b = s_near + 0.08;
    double brute = 1e9;
    for (double s = a; s <= b; s += 1e-6) brute = std::min(brute, (l.point(s) - q).norm());
    EXPECT_NEAR(l.distanceTo(q, a, b), brute, 2e-9) << k;
  }
}

TEST(LeaderPath, CuttingAndGrowingAgainFollowsTheNewHeadingFromTheCut) {
  LeaderPath l(arm(), LeaderPath::capacityFor(arm()));
  const double from = l.length();
  l.setHeading(1.5, 0.0);
  ASSERT_TRUE(l.extendTo(from + 0.3));
  const Eigen::Vector3d behind = l.point(from + 0.05), at_cut = l.point(from + 0.1);
  l.truncate(from + 0.1);
  EXPECT_DOUBLE_EQ(l.length(), from + 0.1);
  EXPECT_NEAR((l.endPoint() - at_cut).norm(), 0.0, 1e-12);
  l.setHeading(-1.5, 0.0);
  ASSERT_TRUE(l.extendTo(from + 0.3));
  // Behind the cut nothing changed; the cut piece, re-bent over less than 1 mm, moved its end by
  // at most ½·Δκ·(1 mm)² = 1.5 µm.
  EXPECT_NEAR((l.point(from + 0.05) - behind).norm(), 0.0, 1e-12);
  EXPECT_LT((l.point(from + 0.1) - at_cut).norm(), 1.5e-6);
  // From the cut (heading 0.15 rad) it turned the other way for 0.2 m: to −0.15 rad, within the
  // re-bend's Δκ·1 mm.
  EXPECT_NEAR(std::atan2(l.endFrame()(1, 0), l.endFrame()(0, 0)), 0.15 - 0.3, 3.1e-3);
}

TEST(LeaderPath, PiecesAreBoundedByTheLengthGrownNotByHowOftenTheHeadingChanges) {
  LeaderPath l(arm(), LeaderPath::capacityFor(arm()));
  const double from = l.length();
  // A new heading every 0.2 mm (a gamepad at 100 Hz and 20 mm/s) for 0.5 m.
  for (int k = 1; k <= 2500; ++k) {
    l.setHeading(0.5 * std::sin(0.01 * k), 0.5 * std::cos(0.013 * k));
    ASSERT_TRUE(l.extendTo(from + 0.0002 * k));
  }
  EXPECT_LE(l.pieces(), arm().joints() + static_cast<int>(std::ceil(0.5 / LeaderPath::kPieceLength_m)) + 1);
  // Growing past the capacity is refused and grows nothing.
  const double end = l.length();
  EXPECT_FALSE(l.extendTo(end + (l.capacity() + 10) * LeaderPath::kPieceLength_m));
  EXPECT_DOUBLE_EQ(l.length(), end);
  // The whole stroke fits.
  l.reset(Eigen::VectorXd::Zero(arm().angles()), 0.0);
  l.setHeading(3.0, 0.0);
  EXPECT_TRUE(l.extendTo(l.length() + (arm().feed.travel_max_m - arm().feed.travel_min_m) * 1.01));
}

TEST(LeaderPath, SavedAsAPathItIsTracedWithinAHundredthOfAMillimetre) {
  LeaderPath l(arm(), LeaderPath::capacityFor(arm()));
  const double from = l.length();
  l.setHeading(1.6, 0.0);
  ASSERT_TRUE(l.extendTo(from + 0.35));
  l.setHeading(-1.6, 0.7);
  ASSERT_TRUE(l.extendTo(from + 0.7));
  const Path path(l.toPathSpec(0.01));
  EXPECT_NEAR(path.waypoints().front().x(), l.startX(), 1e-12);
  EXPECT_NEAR(path.length(), l.length(), 1e-4);
  double worst = 0;
  for (double s = 0; s <= path.length(); s += 0.002) worst = std::max(worst, l.distanceTo(path.point(s), s - 0.01, s + 0.01));
  EXPECT_LT(worst, 1e-5);
}

}  // namespace
}  // namespace cdhm::planning
