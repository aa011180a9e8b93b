// Tests of core/planning/tip_following_planner. The real check: the solved angles, run through the
// model's own forwardKinematics, put every joint centre on the path to 1e-6 m (and on the analytic
// helix, independently of the spline). Also: zero angles on a straight path, the exact bend
// 2·asin(p/2R) in an arc, the feed ↔ arc-length convention, reverse feeding, clamping, no
// allocation.

#include "core/planning/tip_following_planner.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>

#include "core/model/kinematics.h"
#include "core/planning/path_presets.h"
#include "tests/support/test_arm.h"

// Every operator new of this binary is counted, to show that plan() allocates nothing. All the
// replaceable forms but the aligned ones go to malloc/free, so that they pair up (also under ASan).
namespace {
std::atomic<long> g_allocations{0};
void* countedAllocation(std::size_t size) noexcept {
  ++g_allocations;
  return std::malloc(size ? size : 1);
}
}  // namespace
void* operator new(std::size_t size) {
  if (void* p = countedAllocation(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return countedAllocation(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return countedAllocation(size);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace cdhm::planning {
namespace {

using test::defaultArm;
constexpr double kPi = std::numbers::pi;

double tipX() { return straightTipX(defaultArm()); }

// Runs the model's forward kinematics on the planned angles and checks every joint centre and the
// tip against the path; returns the largest distance found.
double checkWithForwardKinematics(const TipFollowingPlanner& planner, const TipFollowingPlan& plan,
                                  double feed) {
  const auto& arm = defaultArm();
  model::ArmPose pose;
  model::forwardKinematics(arm, plan.angles_rad, feed, pose);
  const Path& path = planner.path();
  double worst = 0.0;
  for (int i = 0; i < arm.joints(); ++i) {
    // The planner's own chain is the model's.
    EXPECT_NEAR((pose.joint_center[i] - plan.center_m.col(i)).norm(), 0.0, 1e-12)
        << "joint " << i + 1;
    // Distance to the path near where the centre should be (an independent closest-point search).
    const double s = plan.center_s_m[i];
    worst = std::max(worst, path.distanceTo(pose.joint_center[i], s - 0.05, s + 0.05));
  }
  EXPECT_NEAR((pose.tip_m - plan.tip_m).norm(), 0.0, 1e-12);
  worst = std::max(worst, path.distanceTo(pose.tip_m, plan.tip_s_m - 0.05, plan.tip_s_m + 0.05));
  return worst;
}

TEST(TipFollowingPlanner, StraightPathNeedsNoAngles) {
  const auto& arm = defaultArm();
  const TipFollowingPlanner planner(arm, straightPath(2.0, tipX()));
  TipFollowingPlan plan;
  for (double feed = 0.0; feed <= 1.0; feed += 0.05) {
    planner.plan(feed, plan);
    EXPECT_LE(plan.angles_rad.cwiseAbs().maxCoeff(), 1e-12) << "feed " << feed;
    EXPECT_TRUE(plan.withinLimits());
    EXPECT_LE(plan.max_deviation_m, 1e-12);
    // The tip is where the straight arm's tip is.
    EXPECT_NEAR((plan.tip_m - Eigen::Vector3d(straightTipX(arm, feed), 0, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(plan.tip_s_m, feed, 1e-12);
  }
}

TEST(TipFollowingPlanner, ArcBendsEveryJointInsideItByTheChordAngle) {
  const auto& arm = defaultArm();
  const double R = 0.6, p = arm.geometry.linkPitch();
  const double tip_chord = arm.geometry.disk_height_m + arm.geometry.tube_length_m;
  const double bend = 2 * std::asin(p / (2 * R));
  for (const double side : {1.0, -1.0}) {
    const Path path = arcPath(R, side * 2.5, tipX());
    const TipFollowingPlanner planner(arm, path);
    TipFollowingPlan plan;
    int checked = 0;
    for (double feed = 0.3; feed <= 1.0; feed += 0.01) {
      planner.plan(feed, plan);
      ASSERT_TRUE(plan.withinLimits());
      for (int i = 1; i <= arm.joints(); ++i) {
        const double alpha = plan.angles_rad[2 * (i - 1)], beta = plan.angles_rad[2 * (i - 1) + 1];
        EXPECT_NEAR(beta, 0.0, 1e-12) << "joint " << i;  // in the x–y plane: no pitch
        // Fully inside: the previous centre, this one and the next point all on the arc.
        const double s_prev = i >= 2 ? plan.center_s_m[i - 2] : -1.0;
        const double s_next = i < arm.joints() ? plan.center_s_m[i] : plan.tip_s_m;
        if (i == 1 || s_prev < 0.0 || s_next > path.length()) continue;
        // The last link is a chord of h + L_tube to the tip, not of a pitch.
        const double expected =
            i < arm.joints() ? bend : std::asin(p / (2 * R)) + std::asin(tip_chord / (2 * R));
        EXPECT_NEAR(alpha, side * expected, 1e-8) << "joint " << i << " at feed " << feed;
        ++checked;
      }
    }
    EXPECT_GT(checked, 200);
  }
}

// Distance from `point` to the analytic helix of helixPath(R, rise, turns, x0).
double distanceToHelix(const Eigen::Vector3d& point, double R, double rise, double turns,
                       double x0) {
  const double c = rise / (2 * kPi), gamma = std::atan2(c, R);
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(gamma, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d v = Q.transpose() * (point - Eigen::Vector3d(x0, 0, 0));
  const auto h = [&](double phi) {
    return Eigen::Vector3d(R * std::sin(phi), R * (1 - std::cos(phi)), c * phi);
  };
  // Scan, then golden-section refinement of the nearest sample.
  double best_phi = 0, best = 1e9;
  for (double phi = 0; phi <= 2 * kPi * turns; phi += 1e-3)
    if (const double d = (h(phi) - v).norm(); d < best) best = d, best_phi = phi;
  double lo = best_phi - 1e-3, hi = best_phi + 1e-3;
  for (int it = 0; it < 100; ++it) {
    const double a = hi - 0.618 * (hi - lo), b = lo + 0.618 * (hi - lo);
    if ((h(a) - v).norm() < (h(b) - v).norm())
      hi = b;
    else
      lo = a;
  }
  return (h(0.5 * (lo + hi)) - v).norm();
}

TEST(TipFollowingPlanner, HelixUsesBothAnglesAndForwardKinematicsStaysOnIt) {
  const auto& arm = defaultArm();
  const double R = 0.3, rise = 1.2, turns = 1.0, x0 = tipX();
  const TipFollowingPlanner planner(arm, helixPath(R, rise, turns, x0));
  TipFollowingPlan plan;
  model::ArmPose pose;
  int both = 0;
  for (double feed = 0.2; feed <= 1.0; feed += 0.1) {
    planner.plan(feed, plan);
    ASSERT_TRUE(plan.withinLimits()) << "feed " << feed;
    EXPECT_LE(checkWithForwardKinematics(planner, plan, feed), 1e-6) << "feed " << feed;
    model::forwardKinematics(arm, plan.angles_rad, feed, pose);
    for (int i = 1; i <= arm.joints(); ++i) {
      if (plan.center_s_m[i - 1] < 0.0) continue;  // still on the feed axis
      EXPECT_LE(distanceToHelix(pose.joint_center[i - 1], R, rise, turns, x0), 1e-6)
          << "joint " << i;
      if (i >= 2 && plan.center_s_m[i - 2] >= 0.0) {
        // Inside the helix both angles of every joint are used.
        EXPECT_GT(std::abs(plan.angles_rad[2 * (i - 1)]), 1.0 * kPi / 180) << "joint " << i;
        EXPECT_GT(std::abs(plan.angles_rad[2 * (i - 1) + 1]), 1.0 * kPi / 180) << "joint " << i;
        ++both;
      }
    }
  }
  EXPECT_GT(both, 20);

  // The odd/even arrangement matters: the same angles in the other arrangement miss the helix.
  planner.plan(1.0, plan);
  Eigen::Matrix3d R_prev = Eigen::Matrix3d::Identity();
  Eigen::Vector3d c(1.0 + arm.geometry.base_tube_length_m + arm.geometry.disk_height_m, 0, 0);
  double miss = 0;
  for (int i = 1; i < arm.joints(); ++i) {
    R_prev = R_prev * model::jointRotation(i + 1, plan.angles_rad[2 * (i - 1)],
                                           plan.angles_rad[2 * (i - 1) + 1]);
    c += arm.geometry.linkPitch() * R_prev.col(0);
    miss = std::max(miss, (c - plan.center_m.col(i)).norm());
  }
  EXPECT_GT(miss, 1e-3);
}

TEST(TipFollowingPlanner, EveryPresetIsFollowedToAMicrometreOverTheFeedTravel) {
  const auto& arm = defaultArm();
  const double x0 = tipX();
  const Path paths[] = {
      straightPath(1.5, x0),    arcPath(0.6, 2.5, x0),        arcPath(0.45, -2.0, x0),
      sCurvePath(1.2, 0.2, x0), helixPath(0.3, 1.2, 1.0, x0), helixPath(0.5, 0.4, 0.8, x0),
      paperLikePath(x0)};
  for (const Path& path : paths) {
    const TipFollowingPlanner planner(arm, path);
    TipFollowingPlan plan;
    for (double feed = arm.feed.travel_min_m; feed <= arm.feed.travel_max_m; feed += 0.025) {
      planner.plan(feed, plan);
      ASSERT_TRUE(plan.withinLimits()) << "feed " << feed;
      EXPECT_LE(plan.max_deviation_m, 1e-9) << "feed " << feed;
      EXPECT_LE(checkWithForwardKinematics(planner, plan, feed), 1e-6) << "feed " << feed;
      EXPECT_LE(plan.angles_rad.cwiseAbs().maxCoeff(), arm.controller.soft_limit_rad);
      // Centres a pitch apart, in order along the path.
      for (int i = 1; i < arm.joints(); ++i) {
        EXPECT_NEAR((plan.center_m.col(i) - plan.center_m.col(i - 1)).norm(),
                    arm.geometry.linkPitch(), 1e-12);
        EXPECT_GT(plan.center_s_m[i], plan.center_s_m[i - 1]);
      }
    }
  }
}

TEST(TipFollowingPlanner, FeedMapsToArcLengthAsDocumented) {
  const auto& arm = defaultArm();
  const model::Geometry& g = arm.geometry;
  const double x0 = tipX();
  const TipFollowingPlanner planner(arm, paperLikePath(x0));
  // Joint 1 at s = f_b + base + h − x₀; the inverse undoes it.
  EXPECT_NEAR(planner.jointOneArcLength(0.3), 0.3 + g.base_tube_length_m + g.disk_height_m - x0,
              1e-15);
  EXPECT_NEAR(planner.feedForJointOneAt(planner.jointOneArcLength(0.37)), 0.37, 1e-15);
  // With the path at the straight tip, the tip enters it at f_b = 0.
  EXPECT_NEAR(planner.feedAtTipEntry(), 0.0, 1e-12);
  TipFollowingPlan plan;
  planner.plan(0.0, plan);
  EXPECT_NEAR(plan.tip_s_m, 0.0, 1e-12);
  EXPECT_LE(plan.angles_rad.cwiseAbs().maxCoeff(), 1e-12);
  // The tip visits every marker at the feed found for it.
  double previous_feed = 0.0;
  for (const Marker& m : planner.path().markers()) {
    const double feed = planner.feedForTipAt(m.s_m);
    EXPECT_GT(feed, previous_feed);
    previous_feed = feed;
    planner.plan(feed, plan);
    EXPECT_NEAR((plan.tip_m - m.point_m).norm(), 0.0, 1e-6) << m.name;
  }
  // A path further ahead is entered later, by exactly the distance.
  const TipFollowingPlanner ahead(arm, paperLikePath(x0 + 0.25));
  EXPECT_NEAR(ahead.feedAtTipEntry(), 0.25, 1e-12);
}

TEST(TipFollowingPlanner, ReverseFeedRetracesTheSamePoses) {
  const auto& arm = defaultArm();
  const TipFollowingPlanner planner(arm, paperLikePath(tipX()));
  TipFollowingPlan forward, back;
  std::vector<Eigen::VectorXd> poses;
  for (int k = 0; k <= 100; ++k) {
    planner.plan(0.01 * k, forward);
    poses.push_back(forward.angles_rad);
  }
  for (int k = 100; k >= 0; --k) {
    planner.plan(0.01 * k, back);
    EXPECT_EQ(back.angles_rad, poses[k]) << "feed " << 0.01 * k;
  }
}

TEST(TipFollowingPlanner, ClampsAtTheLimitAndSaysWhere) {
  const auto& arm = defaultArm();
  const TipFollowingPlanner planner(arm, arcPath(0.2, 1.5, tipX()));
  TipFollowingPlan plan;
  planner.plan(0.6, plan);
  EXPECT_FALSE(plan.withinLimits());
  EXPECT_GE(plan.limited_joint, 1);
  EXPECT_GT(std::abs(plan.limited_angle_rad), planner.jointLimit());
  EXPECT_LE(plan.angles_rad.cwiseAbs().maxCoeff(), planner.jointLimit() + 1e-15);
  EXPECT_GT(plan.max_deviation_m, 1e-3);  // clamped joints cannot stay on the arc
  // An explicit limit: the mechanical one.
  const TipFollowingPlanner mechanical(arm, arcPath(0.2, 1.5, tipX()),
                                       arm.geometry.joint_limit_rad);
  EXPECT_EQ(mechanical.jointLimit(), arm.geometry.joint_limit_rad);
  EXPECT_THROW(TipFollowingPlanner(arm, straightPath(1.0), 0.0), std::invalid_argument);
}

TEST(TipFollowingPlanner, PlanDoesNotAllocate) {
  const auto& arm = defaultArm();
  const TipFollowingPlanner planner(arm, paperLikePath(tipX()));
  TipFollowingPlan plan;
  plan.resize(arm.joints());
  const double* data = plan.angles_rad.data();
  const long before = g_allocations.load();
  for (int k = 0; k <= 200; ++k) planner.plan(0.005 * k, plan);
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_EQ(plan.angles_rad.data(), data);  // the output was not reallocated (Eigen uses malloc)
}

}  // namespace
}  // namespace cdhm::planning
