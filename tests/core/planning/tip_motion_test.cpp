// Tests of core/planning/tip_motion: Cartesian jog moves the tip along the commanded axis of the base
// frame by the commanded distance (within 5 %), the feed taking the motion along x and the distal
// joints the rest, the base-side joints within 0.5°; pointing turns the tip's direction by the
// commanded angle with the distal joints alone; both stop short of the limits with the reason.

#include "core/planning/tip_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/model/kinematics.h"
#include "tests/support/test_arm.h"

namespace cdhm::planning {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.01;

const model::ArmModel& arm() { return test::defaultArm(); }

Eigen::VectorXd straightLengths() {
  Eigen::VectorXd l(arm().cables());
  model::cablePathLengths(arm(), Eigen::VectorXd::Zero(arm().angles()), l);
  return l;
}

struct Rig {
  explicit Rig(TipMotion::Mode mode, double feed = 0.3) : m(arm(), straightLengths()), desired(arm().angles()) {
    SteerStop why;
    EXPECT_TRUE(m.begin(mode, Eigen::VectorXd::Zero(arm().angles()), feed, why)) << why.reason.data();
    feed_sp = feed;
  }
  // `command` for `seconds`, then released and run until at rest.
  void run(const Eigen::Vector3d& command, double seconds) {
    m.setCommand(command);
    for (int k = 0; k < std::lround(seconds / kDt); ++k) m.step(kDt, desired, feed_sp);
    m.release();
    for (int k = 0; k < 200; ++k) m.step(kDt, desired, feed_sp);
  }
  double baseSideMaxDeg() const { return desired.head(12).cwiseAbs().maxCoeff() / kDeg; }  // joints 1–6
  TipMotion m;
  Eigen::VectorXd desired;
  double feed_sp = 0;
};

TEST(TipMotion, JogMovesTheTipAlongEachAxisByTheCommandedDistanceAndKeepsTheBaseSide) {
  for (int axis = 0; axis < 3; ++axis) {
    Rig r(TipMotion::Mode::kJog);
    const Eigen::Vector3d start = r.m.tip();
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    v[axis] = 0.01;  // 10 mm/s for 5 s: 50 mm
    r.run(v, 5.0);
    const Eigen::Vector3d moved = r.m.tip() - start;
    EXPECT_NEAR(moved[axis], 0.05, 0.05 * 0.05) << "axis " << axis;
    EXPECT_LT((moved - moved[axis] * Eigen::Vector3d::Unit(axis)).norm(), 0.05 * 0.05) << "axis " << axis;
    EXPECT_LT(r.baseSideMaxDeg(), 0.5) << "axis " << axis;
    EXPECT_EQ(r.m.stopCount(), 0) << r.m.lastStop().reason.data();
    // Along x it is the feed's motion; across it the distal joints'.
    if (axis == 0) {
      EXPECT_NEAR(r.feed_sp - 0.3, 0.05, 1e-6);
      EXPECT_LT(r.desired.cwiseAbs().maxCoeff(), 1e-6);
    } else {
      EXPECT_GT(r.desired.tail(6).cwiseAbs().maxCoeff(), 5 * kDeg);
    }
    // The setpoints' own forward kinematics is the tip reported.
    model::ArmPose pose;
    model::forwardKinematics(arm(), r.desired, r.feed_sp, pose);
    EXPECT_LT((pose.tip_m - r.m.tip()).norm(), 1e-12);
  }
}

TEST(TipMotion, TheFeedNeverStepsTheJogRampsAtItsAcceleration) {
  Rig r(TipMotion::Mode::kJog);
  r.m.setCommand(Eigen::Vector3d(0.02, 0, 0));
  double last = r.feed_sp, last_v = 0;
  for (int k = 0; k < 100; ++k) {
    r.m.step(kDt, r.desired, r.feed_sp);
    const double v = (r.feed_sp - last) / kDt;
    EXPECT_LE(std::abs(v - last_v), arm().feed.max_accel_m_s2 * kDt + 1e-6) << k;
    last = r.feed_sp;
    last_v = v;
  }
  EXPECT_NEAR(last_v, 0.02, 1e-6);
}

TEST(TipMotion, PointingTurnsTheTipByTheCommandedAngleWithTheDistalJointsAlone) {
  for (const auto& [yaw, pitch] : {std::pair{0.2, 0.0}, std::pair{0.0, -0.2}, std::pair{0.12, 0.16}}) {
    Rig r(TipMotion::Mode::kPoint);
    const Eigen::Vector3d d0 = r.m.direction();
    const Eigen::Vector3d feed0(r.feed_sp, 0, 0);
    r.run(Eigen::Vector3d(0, yaw, pitch), 1.0);  // 0.2 rad/s for 1 s: 0.2 rad
    const Eigen::Vector3d d = r.m.direction();
    EXPECT_NEAR(std::acos(std::clamp(d.dot(d0), -1.0, 1.0)), 0.2, 0.2 * 0.05) << yaw << " " << pitch;
    // Toward +y for yaw, +z for pitch (the straight arm's tip frame is the base frame).
    EXPECT_NEAR(std::atan2(d.y(), d.x()), yaw, 0.2 * 0.05);
    EXPECT_NEAR(std::atan2(d.z(), std::hypot(d.x(), d.y())), pitch, 0.2 * 0.05);
    EXPECT_EQ(r.feed_sp, feed0.x());
    EXPECT_EQ(r.desired.head(arm().angles() - 2 * TipMotion::kPointingJoints).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(TipMotion, AJogIntoALimitStopsShortWithTheReasonAndHolds) {
  Rig r(TipMotion::Mode::kJog);
  r.m.setCommand(Eigen::Vector3d(0, 0.02, 0));
  int k = 0;
  for (; k < 5000 && r.m.stopCount() == 0; ++k) {
    r.m.step(kDt, r.desired, r.feed_sp);
    ASSERT_LE(r.desired.cwiseAbs().maxCoeff(), TipMotion::kLimitFraction * arm().controller.soft_limit_rad);
  }
  ASSERT_EQ(r.m.stopCount(), 1) << "no stop in " << k << " cycles";
  const std::string why = r.m.lastStop().reason.data();
  EXPECT_TRUE(why.find("would need") != std::string::npos) << why;
  const Eigen::VectorXd held = r.desired;
  for (int j = 0; j < 100; ++j) r.m.step(kDt, r.desired, r.feed_sp);
  EXPECT_EQ(r.desired, held);
  EXPECT_TRUE(r.m.blocked());
  // Back the other way: it moves again.
  r.m.setCommand(Eigen::Vector3d(0, -0.02, 0));
  for (int j = 0; j < 100; ++j) r.m.step(kDt, r.desired, r.feed_sp);
  EXPECT_NE(r.desired, held);
  EXPECT_FALSE(r.m.blocked());
}

}  // namespace
}  // namespace cdhm::planning
