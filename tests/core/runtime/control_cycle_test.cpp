// The operating states: what each state allows, and that a hold or an e-stop keeps every motor.

#include "core/runtime/control_cycle.h"

#include <gtest/gtest.h>

#include "core/runtime/simulated_arm.h"
#include "tests/support/test_arm.h"

namespace cdhm::runtime {
namespace {

TEST(ControlCycle, StatesAllowOnlyTheirTransitions) {
  const auto& arm = test::defaultArm();
  SimulatedArm hw(arm);
  ControlCycle c(arm, hw);
  EXPECT_EQ(c.state(), State::kDisconnected);
  EXPECT_FALSE(c.start());
  EXPECT_FALSE(c.beginPretension());
  std::string err;
  ASSERT_TRUE(c.connect(err));
  EXPECT_EQ(c.state(), State::kConnected);
  EXPECT_FALSE(c.start()) << "no motion before the initial status is latched";
  const double dt = 0.01;
  long k = 0;
  c.step(k++ * dt, dt);
  ASSERT_TRUE(c.beginPretension());
  while (c.state() == State::kPretensioning && k < 1000) c.step(k++ * dt, dt);
  ASSERT_EQ(c.state(), State::kReady);
  // Every joint's mean tension reached the target.
  ASSERT_TRUE(c.start());
  EXPECT_EQ(c.state(), State::kRunning);
  ASSERT_TRUE(c.hold());
  EXPECT_EQ(c.state(), State::kHolding);
  EXPECT_TRUE(c.start());
  c.emergencyStop();
  EXPECT_EQ(c.state(), State::kEStopped);
  EXPECT_FALSE(c.start()) << "refuses motion until acknowledged";
  EXPECT_FALSE(c.hold());
  EXPECT_TRUE(c.acknowledge());
  EXPECT_EQ(c.state(), State::kReady);
}

TEST(ControlCycle, EStopHoldsEveryMotorWithinOneCycle) {
  const auto& arm = test::defaultArm();
  SimulatedArm hw(arm);
  ControlCycle c(arm, hw);
  std::string err;
  ASSERT_TRUE(c.connect(err));
  const double dt = 0.01;
  long k = 0;
  c.step(k++ * dt, dt);
  ASSERT_TRUE(c.latchWithoutPretension());
  c.step(k++ * dt, dt);
  ASSERT_EQ(c.state(), State::kReady);
  ASSERT_TRUE(c.start());
  Eigen::VectorXd desired = Eigen::VectorXd::Zero(arm.angles());
  desired[0] = 0.15;
  c.setDesired(desired);
  for (int n = 0; n < 30; ++n) c.step(k++ * dt, dt);  // moving
  c.emergencyStop();
  EXPECT_EQ(c.command().motor_setpoint_m, c.reading().motor_m) << "held at once at the last measurement";
  // The next cycle's command is every motor's position measured then, and it stays there.
  c.step(k++ * dt, dt);
  EXPECT_EQ(c.command().motor_setpoint_m, c.reading().motor_m);
  const Eigen::VectorXd held = c.command().motor_setpoint_m;
  for (int n = 0; n < 20; ++n) c.step(k++ * dt, dt);
  EXPECT_EQ(c.command().motor_setpoint_m, held);
}

TEST(ControlCycle, OperatorTargetsBeyondTheSoftLimitAreClamped) {
  const auto& arm = test::defaultArm();
  SimulatedArm hw(arm);
  ControlCycle c(arm, hw);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(arm.angles());
  d[0] = 1.0;    // 57°
  d[5] = -0.6;   // −34°
  EXPECT_EQ(c.setDesired(d), 2);
  EXPECT_DOUBLE_EQ(c.desired()[0], arm.controller.soft_limit_rad);
  EXPECT_DOUBLE_EQ(c.desired()[5], -arm.controller.soft_limit_rad);
}

}  // namespace
}  // namespace cdhm::runtime

namespace cdhm::runtime {
namespace {

TEST(ControlCycle, TargetsSetDuringPretensionWaitUntilItIsDone) {
  const auto& arm = test::defaultArm();
  SimulatedArm hw(arm);
  ControlCycle c(arm, hw);
  std::string err;
  ASSERT_TRUE(c.connect(err));
  const double dt = 0.01;
  long k = 0;
  c.step(k++ * dt, dt);
  ASSERT_TRUE(c.beginPretension());
  for (int n = 0; n < 20; ++n) c.step(k++ * dt, dt);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(arm.angles());
  d[0] = 0.17;  // an operator target arriving mid-pretension
  c.setDesired(d);
  while (c.state() == State::kPretensioning && k < 1500) c.step(k++ * dt, dt);
  ASSERT_EQ(c.state(), State::kReady) << c.lastFault().text.data();
  // The pose held was the one at the start: the arm is still straight, the target kept for later.
  EXPECT_LT(std::abs(c.reading().angles_rad[0]), 0.01);
  EXPECT_DOUBLE_EQ(c.desired()[0], 0.17);
}

}  // namespace
}  // namespace cdhm::runtime
