// The tip camera's view (core/model/tip_camera.h): where it is, where it looks, and the up that keeps
// its image upright while the tip rolls.

#include "core/model/tip_camera.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "tests/support/test_arm.h"

namespace cdhm::model {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

ArmPose poseFor(const ArmModel& arm, const Eigen::VectorXd& angles, double feed) {
  ArmPose pose;
  pose.resize(arm.joints());
  forwardKinematics(arm, angles, feed, pose);
  return pose;
}

// The unit vector ⟂ `forward` with the largest +z, found by sampling every 0.01° about `forward`
// (independent of tipCameraView's projection).
Eigen::Vector3d highestPerpendicular(const Eigen::Vector3d& forward) {
  const Eigen::Vector3d any = std::abs(forward.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d a = forward.cross(any).normalized(), b = forward.cross(a);
  Eigen::Vector3d best = a;
  for (int k = 0; k < 36000; ++k) {
    const double t = 2 * std::numbers::pi * k / 36000;
    const Eigen::Vector3d v = std::cos(t) * a + std::sin(t) * b;
    if (v.z() > best.z()) best = v;
  }
  return best;
}

TEST(TipCamera, OnAStraightArmItLooksAlongTheFeedWithZUp) {
  const ArmModel& arm = test::defaultArm();
  const ArmPose pose = poseFor(arm, Eigen::VectorXd::Zero(arm.angles()), 0.3);
  const CameraView v = tipCameraView(pose, arm.camera, true);
  EXPECT_TRUE(v.eye.isApprox(pose.tip_m));
  EXPECT_TRUE(v.forward.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(v.up.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(v.roll_rad, 0.0, 1e-12);
  const Heading h = headingOf(v.forward);
  EXPECT_NEAR(h.yaw_deg, 0.0, 1e-9);
  EXPECT_NEAR(h.pitch_deg, 0.0, 1e-9);
}

TEST(TipCamera, ItsPoseInTheEndEffectorFrameTurnsWithTheTip) {
  ArmModel arm = test::defaultArm();
  arm.camera.position_m = Eigen::Vector3d(0.02, 0.0, 0.01);       // 20 mm ahead, 10 mm above the axis
  arm.camera.rotation = rotationFromRpyDeg(0, 0, 90);              // looking to the tip's left (+y)
  Eigen::VectorXd q = Eigen::VectorXd::Zero(arm.angles());
  q[0] = 20 * kDeg;  // α1: the whole arm yawed toward +y
  const ArmPose pose = poseFor(arm, q, 0.0);
  const Eigen::Matrix3d& R = pose.link_rotation.back();
  const CameraView v = tipCameraView(pose, arm.camera, false);
  EXPECT_TRUE(v.eye.isApprox(pose.tip_m + R * arm.camera.position_m, 1e-12));
  EXPECT_TRUE(v.forward.isApprox(R.col(1), 1e-12));
  EXPECT_TRUE(v.up.isApprox(R.col(2), 1e-12));
  EXPECT_NEAR(headingOf(R.col(0)).yaw_deg, 20.0, 1e-9);  // the tip yawed with joint 1 alone
}

TEST(TipCamera, UprightUndoesTheTipsRoll) {
  const ArmModel& arm = test::defaultArm();
  // Bends in two planes, one after the other, roll a universal-joint chain's last link.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(arm.angles());
  q[0] = 25 * kDeg;   // α1
  q[3] = 25 * kDeg;   // β2
  q[4] = -25 * kDeg;  // α3
  q[7] = -25 * kDeg;  // β4
  const ArmPose pose = poseFor(arm, q, 0.2);
  const CameraView raw = tipCameraView(pose, arm.camera, false), up = tipCameraView(pose, arm.camera, true);
  ASSERT_GT(std::abs(raw.roll_rad), 5 * kDeg) << "the pose must roll the tip for this test to mean anything";
  EXPECT_FALSE(raw.rolled_back);
  EXPECT_TRUE(up.rolled_back);
  EXPECT_NEAR(up.roll_rad, raw.roll_rad, 1e-12);  // the same roll, undone or not
  EXPECT_TRUE(raw.up.isApprox(raw.own_up));
  // Upright: perpendicular to the line of sight and as high as such a vector can be.
  EXPECT_NEAR(up.up.dot(up.forward), 0.0, 1e-12);
  EXPECT_LT((up.up - highestPerpendicular(up.forward)).norm(), 0.02 * kDeg * 2);
  // Turning the upright up by the roll about the line of sight gives the camera's own up.
  EXPECT_TRUE((Eigen::AngleAxisd(up.roll_rad, up.forward) * up.up).isApprox(up.own_up, 1e-9));
}

TEST(TipCamera, EveryReachablePoseHasAnUprightUpOrSaysItHasNone) {
  const ArmModel& arm = test::defaultArm();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-arm.geometry.joint_limit_rad, arm.geometry.joint_limit_rad);
  int rolled = 0, vertical = 0;
  for (int k = 0; k < 2000; ++k) {
    Eigen::VectorXd q(arm.angles());
    for (int i = 0; i < q.size(); ++i) q[i] = 0.5 * u(rng);
    const CameraView v = tipCameraView(poseFor(arm, q, 0.1), arm.camera, true);
    ASSERT_NEAR(v.forward.norm(), 1.0, 1e-12);
    ASSERT_NEAR(v.up.norm(), 1.0, 1e-12);
    ASSERT_NEAR(v.up.dot(v.forward), 0.0, 1e-12);
    if (!v.rolled_back) {
      ++vertical;
      ASSERT_GT(std::abs(v.forward.z()), std::cos(kDeg));  // only when looking within 1° of vertical
      continue;
    }
    ASSERT_GE(v.up.z(), v.own_up.z() - 1e-12);  // never less upright than the camera's own
    ASSERT_TRUE((Eigen::AngleAxisd(v.roll_rad, v.forward) * v.up).isApprox(v.own_up, 1e-9));
    if (std::abs(v.roll_rad) > 5 * kDeg) ++rolled;
  }
  EXPECT_GT(rolled, 100) << "random poses roll the tip";
  EXPECT_EQ(vertical, 0) << "half the joint range does not point the tip vertically";
}

TEST(TipCamera, LookingStraightUpNoUpIsUpright) {
  ArmModel arm = test::defaultArm();
  arm.camera.rotation = rotationFromRpyDeg(0, -90, 0);  // pitched up: looks along +z
  const ArmPose pose = poseFor(arm, Eigen::VectorXd::Zero(arm.angles()), 0.0);
  const CameraView v = tipCameraView(pose, arm.camera, true);
  EXPECT_TRUE(v.forward.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_FALSE(v.rolled_back);
  EXPECT_TRUE(v.up.isApprox(v.own_up));
  EXPECT_DOUBLE_EQ(v.roll_rad, 0.0);
  EXPECT_NEAR(headingOf(v.forward).pitch_deg, 90.0, 1e-9);
}

}  // namespace
}  // namespace cdhm::model
