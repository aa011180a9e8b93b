// The control law of docs/control.md on hand-computable cases.

#include "core/control/cable_controller.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "core/model/kinematics.h"
#include "tests/support/test_arm.h"

namespace cdhm::control {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.01;

struct LawSetup {
  const model::ArmModel& arm = test::defaultArm();
  model::ControllerParams params = arm.controller;
  Eigen::VectorXd zero_angles = Eigen::VectorXd::Zero(arm.angles());
  Eigen::VectorXd motors = Eigen::VectorXd::Constant(arm.cables(), 0.001);  // absolute encoder positions
  LawSetup() { params.type = model::ControllerType::kPullerFollower; }
};

TEST(CableController, AlphaStepOnJoint1MakesLocal1And3PullersAnd2Follower) {
  LawSetup s;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  Eigen::VectorXd desired = s.zero_angles;
  desired[0] = 10 * kDeg;
  c.update(kDt, s.zero_angles, desired, s.motors);
  EXPECT_EQ(c.roles()[s.arm.jointCable(0, 0)], CableRole::kPuller);
  EXPECT_EQ(c.roles()[s.arm.jointCable(0, 1)], CableRole::kFollower);
  EXPECT_EQ(c.roles()[s.arm.jointCable(0, 2)], CableRole::kPuller);
  // The pullers shorten (setpoint up), the follower pays out.
  EXPECT_GT(c.increments()[0], 0.0);
  EXPECT_LT(c.increments()[12], 0.0);
  EXPECT_GT(c.increments()[24], 0.0);
  // Δl_jθ = k_θ·dt·(L_j(θ) − L_j(θ*)) by hand for cable 13 (only joint 1 differs).
  const double expected = s.params.k_theta_per_s * kDt *
                          (2 * s.arm.geometry.disk_height_m - model::cableSegmentLength(s.arm, 1, 12, 10 * kDeg, 0));
  EXPECT_NEAR(c.drivingLengths()[12], expected, 1e-15);
  // Distal cables passing joint 1 are driven by the coupling term too.
  EXPECT_NE(c.drivingLengths()[1 + 12], 0.0);
}

TEST(CableController, BetaStepOnJoint1MakesLocal1APullerAnd2And3Followers) {
  LawSetup s;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  Eigen::VectorXd desired = s.zero_angles;
  desired[1] = 10 * kDeg;
  c.update(kDt, s.zero_angles, desired, s.motors);
  EXPECT_EQ(c.roles()[0], CableRole::kPuller);
  EXPECT_EQ(c.roles()[12], CableRole::kFollower);
  EXPECT_EQ(c.roles()[24], CableRole::kFollower);
}

TEST(CableController, FollowerNeverPaysOutLessThanHalfTheKinematics) {
  LawSetup s;
  s.params.max_speed_m_s = 10.0;  // no speed clamping: the raw law
  s.params.k_eps_per_s = 50.0;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(-0.3, 0.3), mot(-0.003, 0.003);
  int followers = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Eigen::VectorXd q(s.arm.angles()), d(s.arm.angles()), m = s.motors;
    for (int k = 0; k < s.arm.angles(); ++k) {
      q[k] = ang(rng);
      d[k] = ang(rng);
    }
    for (int j = 0; j < s.arm.cables(); ++j) m[j] += mot(rng);  // slack and tight cables alike
    c.resync(m);
    c.update(kDt, q, d, m);
    for (int j = 0; j < s.arm.cables(); ++j) {
      if (c.roles()[j] != CableRole::kFollower) continue;
      ++followers;
      EXPECT_LE(c.increments()[j], 0.5 * c.drivingLengths()[j] + 1e-15);
      EXPECT_LT(c.increments()[j], 0.0) << "a follower never pulls";
    }
  }
  EXPECT_GT(followers, 1000);
}

TEST(CableController, TightFollowerPaysOutMoreAndSlackOneLess) {
  LawSetup s;
  s.params.max_speed_m_s = 10.0;  // the raw law, no speed clamping
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  Eigen::VectorXd desired = s.zero_angles;
  desired[0] = 10 * kDeg;
  c.update(kDt, s.zero_angles, desired, s.motors);
  const double neutral = c.increments()[12];
  Eigen::VectorXd tight = s.motors;
  tight[12] += 0.001;  // ε_13 = +1 mm: stretched more than ε_d
  c.resync(tight);
  c.update(kDt, s.zero_angles, desired, tight);
  EXPECT_LT(c.increments()[12], neutral);
  EXPECT_NEAR(c.elongations()[12], 0.001, 1e-15);
  Eigen::VectorXd slack = s.motors;
  slack[12] -= 0.001;
  c.resync(slack);
  c.update(kDt, s.zero_angles, desired, slack);
  EXPECT_GT(c.increments()[12], neutral);
  EXPECT_NEAR(c.increments()[12], c.drivingLengths()[12] + s.params.k_eps_per_s * kDt * 0.001, 1e-15);
  // With a strong elongation gain the correction is capped at half the kinematics.
  model::ControllerParams strong = s.params;
  strong.k_eps_per_s = 100.0;
  c.setParams(strong);
  c.resync(slack);
  c.update(kDt, s.zero_angles, desired, slack);
  EXPECT_NEAR(c.increments()[12], 0.5 * c.drivingLengths()[12], 1e-15) << "capped at half the kinematics";
}

TEST(CableController, DeadZonesHoldTheArm) {
  LawSetup s;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  Eigen::VectorXd q = s.zero_angles, d = s.zero_angles;
  for (int k = 0; k < s.arm.angles(); ++k) {
    q[k] = 0.1 * kDeg;
    d[k] = q[k] + (k % 2 ? 0.9 : -0.9) * s.params.dead_zone_alpha_rad;  // inside the dead zones
  }
  c.update(kDt, q, d, s.motors);
  EXPECT_EQ(c.increments().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((c.setpoints() - s.motors).cwiseAbs().maxCoeff(), 0.0);
}

TEST(CableController, AngleOnlyDrivesEveryCableByItsKinematics) {
  LawSetup s;
  s.params.type = model::ControllerType::kAngleOnly;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  Eigen::VectorXd desired = s.zero_angles;
  desired[0] = 1 * kDeg;
  Eigen::VectorXd tight = s.motors;
  tight[12] += 0.001;
  c.update(kDt, s.zero_angles, desired, tight);
  EXPECT_EQ(c.increments(), c.drivingLengths());
}

TEST(CableController, SpeedClampKeepsTheRatioOfAJointsThreeCables) {
  LawSetup s;
  model::ControllerParams fast = s.params;
  fast.max_speed_m_s = 10.0;
  CableController limited(s.arm, s.params), free(s.arm, fast);
  limited.latch(s.zero_angles, s.motors);
  free.latch(s.zero_angles, s.motors);
  Eigen::VectorXd desired = s.zero_angles;
  desired[0] = 25 * kDeg;
  desired[1] = -12 * kDeg;
  limited.update(kDt, s.zero_angles, desired, s.motors);
  free.update(kDt, s.zero_angles, desired, s.motors);
  const double step_max = s.params.max_speed_m_s * kDt;
  EXPECT_TRUE(limited.limitFlags()[0] & kLimitSpeed);
  double biggest = 0;
  for (int local = 0; local < 3; ++local) {
    const int j = s.arm.jointCable(0, local);
    biggest = std::max(biggest, std::abs(limited.increments()[j]));
    // Same direction and the same ratio as the unclamped law.
    EXPECT_NEAR(limited.increments()[j] / free.increments()[j],
                limited.increments()[0] / free.increments()[0], 1e-12);
  }
  EXPECT_NEAR(biggest, step_max, 1e-15);
  for (int j = 0; j < s.arm.cables(); ++j) EXPECT_LE(std::abs(limited.increments()[j]), step_max + 1e-15);
}

TEST(CableController, TravelClampStopsTheCommandAtTheEnd) {
  LawSetup s;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  Eigen::VectorXd desired = s.zero_angles;
  desired[0] = 28 * kDeg;
  for (int cycle = 0; cycle < 2000; ++cycle) c.update(kDt, s.zero_angles, desired, c.setpoints());
  for (int j = 0; j < s.arm.cables(); ++j) {
    const double rel = c.setpoints()[j] - s.motors[j];
    EXPECT_LE(rel, s.arm.motors.travel_max_m + 1e-15);
    EXPECT_GE(rel, s.arm.motors.travel_min_m - 1e-15);
  }
  EXPECT_TRUE(c.limitFlags()[0] & kLimitTravel);
}

TEST(CableController, SoftLimitBoundsTheTarget) {
  LawSetup s;
  s.params.max_speed_m_s = 10.0;
  CableController c(s.arm, s.params), at_limit(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  at_limit.latch(s.zero_angles, s.motors);
  Eigen::VectorXd beyond = s.zero_angles, limit = s.zero_angles;
  beyond[0] = 40 * kDeg;
  limit[0] = s.params.soft_limit_rad;
  c.update(kDt, s.zero_angles, beyond, s.motors);
  at_limit.update(kDt, s.zero_angles, limit, s.motors);
  EXPECT_EQ(c.increments(), at_limit.increments());
}

}  // namespace
}  // namespace cdhm::control
