// The generated MuJoCo model against the kinematics: tendon lengths, joint axes and signs.

#include "core/sim/mjcf_builder.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "core/model/kinematics.h"
#include "core/sim/mujoco_model.h"
#include "tests/support/test_arm.h"

namespace cdhm::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Fixture {
  const model::ArmModel& arm = test::defaultArm();
  MujocoModel mj{buildArmMjcf(arm, {.cable_tendons = true})};
  std::vector<int> qpos;
  Fixture() {
    for (int i = 1; i <= arm.joints(); ++i)
      for (const char* axis : {"alpha", "beta"}) qpos.push_back(mj.qposAddress((axis + std::to_string(i)).c_str()));
  }
  void place(const Eigen::VectorXd& q, double feed) {
    mj_resetData(mj.model(), mj.data());
    for (int k = 0; k < arm.angles(); ++k) mj.data()->qpos[qpos[k]] = q[k];
    mj.data()->qpos[mj.qposAddress("feed")] = feed;
    mj_forward(mj.model(), mj.data());
  }
  Eigen::Vector3d bodyPos(const std::string& name) const {
    const int id = mj_name2id(mj.model(), mjOBJ_BODY, name.c_str());
    return Eigen::Map<const Eigen::Vector3d>(mj.data()->xpos + 3 * id);
  }
};

TEST(MjcfBuilder, TendonLengthsEqualTheKinematicsOn200RandomConfigurations) {
  Fixture f;
  ASSERT_EQ(f.mj.model()->ntendon, 36);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-f.arm.geometry.joint_limit_rad, f.arm.geometry.joint_limit_rad);
  Eigen::VectorXd L(f.arm.cables());
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(f.arm.angles());
    for (int k = 0; k < f.arm.angles(); ++k) q[k] = u(rng);
    f.place(q, 0.25);
    model::cablePathLengths(f.arm, q, L);
    for (int j = 0; j < f.arm.cables(); ++j) {
      // The tendon adds the constant tube segments: (J(j) − 1) · L_tube.
      const double constant = (f.arm.cable_joint[j] - 1) * f.arm.geometry.tube_length_m;
      const double diff = f.mj.data()->ten_length[j] - constant - L[j];
      worst = std::max(worst, std::abs(diff));
      ASSERT_LT(std::abs(diff), 1e-9) << "cable " << j + 1 << " trial " << trial;
    }
  }
  RecordProperty("worst_difference_m", std::to_string(worst));
}

TEST(MjcfBuilder, BodiesSitAtTheJointCentresOfTheKinematics) {
  Fixture f;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  model::ArmPose pose;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(f.arm.angles());
    for (int k = 0; k < f.arm.angles(); ++k) q[k] = u(rng);
    f.place(q, 0.1);
    model::forwardKinematics(f.arm, q, 0.1, pose);
    for (int i = 1; i <= f.arm.joints(); ++i) {
      EXPECT_LT((f.bodyPos("link" + std::to_string(i)) - pose.joint_center[i - 1]).norm(), 1e-12) << i;
      const int id = mj_name2id(f.mj.model(), mjOBJ_BODY, ("link" + std::to_string(i)).c_str());
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(f.mj.data()->xmat + 9 * id);
      EXPECT_LT((Eigen::Matrix3d(R) - pose.link_rotation[i]).norm(), 1e-12) << i;
    }
  }
}

TEST(MjcfBuilder, EachJointTurnsTheTipTheWayTheConventionSays) {
  Fixture f;
  for (int i = 1; i <= f.arm.joints(); ++i) {
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::VectorXd q = Eigen::VectorXd::Zero(f.arm.angles());
      q[2 * (i - 1) + axis] = 10 * kDeg;
      f.place(q, 0.0);
      const int tip_body = mj_name2id(f.mj.model(), mjOBJ_BODY, ("link" + std::to_string(f.arm.joints())).c_str());
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(f.mj.data()->xmat + 9 * tip_body);
      const Eigen::Vector3d dir = Eigen::Matrix3d(R).col(0);
      // Positive α yaws toward +y, positive β pitches toward +z, by exactly the angle.
      const Eigen::Vector3d expected = axis == 0 ? Eigen::Vector3d(std::cos(10 * kDeg), std::sin(10 * kDeg), 0)
                                                 : Eigen::Vector3d(std::cos(10 * kDeg), 0, std::sin(10 * kDeg));
      EXPECT_LT((dir - expected).norm(), 1e-12) << "joint " << i << " axis " << axis;
    }
  }
}

TEST(MjcfBuilder, ModelHasTheArmFilesMassesAndLimits) {
  Fixture f;
  double total = 0;
  for (int b = 1; b < f.mj.model()->nbody; ++b) total += f.mj.model()->body_mass[b];
  EXPECT_NEAR(total, f.arm.links.base_mass_kg + 12 * f.arm.links.mass_kg, 1e-9);
  const int j = mj_name2id(f.mj.model(), mjOBJ_JOINT, "beta7");
  EXPECT_TRUE(f.mj.model()->jnt_limited[j]);
  EXPECT_NEAR(f.mj.model()->jnt_range[2 * j + 1], f.arm.geometry.joint_limit_rad, 1e-12);
}

}  // namespace
}  // namespace cdhm::sim
