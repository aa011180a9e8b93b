// Tension on a CAN arm (issue 30): the drives map their current (0x6078) into TPDO1, CanArm reads
// each cable's force from it (core/model/motor_current.h), so the pretension step runs over CAN.
// In process and in simulated time: CanArm on LoopbackTransport, the emulated drives on the
// simulated arm (SimulatorPlant: the currents from the true tensions through the truth's motors,
// spread by sim.motor_spread, with the reading's noise). tests/integration repeats it over
// virtualcan against cdhm-armsim in real time.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "app/armsim/simulator_plant.h"
#include "core/can/can_arm.h"
#include "core/model/motor_current.h"
#include "core/runtime/control_cycle.h"
#include "core/sim/simulated_arm.h"
#include "tests/core/can/can_arm_rig.h"

namespace cdhm::can {
namespace {

constexpr double kDt = 0.01;

const sim::ArmSimulator& simOf(Rig& r) { return static_cast<armsim::SimulatorPlant&>(*r.plant).simulator(); }

// Steps `cycle` for `seconds` from `t`; returns the time reached.
double run(runtime::ControlCycle& cycle, double t, double seconds) {
  const long n = std::lround(seconds / kDt);
  for (long k = 0; k < n; ++k, t += kDt) cycle.step(t, kDt);
  return t;
}

TEST(CanArmTension, TheCurrentModelRoundTripsAndItsLossesOpposeTheMotion) {
  const model::MotorParams& m = armFile().model.motors;
  ASSERT_TRUE(m.has_current);
  for (double v : {-0.01, -1e-4, 0.0, 5e-5, 0.01})
    for (double t : {0.0, 50.0, 300.0}) EXPECT_NEAR(model::tensionForCurrent(m, model::currentForTension(m, t, v), v), t, 1e-9);
  // At rest 50 N is F / c; pulling in it needs more (1/η and the friction), paying out less.
  const double c = m.current.torque_constant_Nm_A * 2.0 * std::numbers::pi * m.gear_ratio / m.lead_m;
  EXPECT_NEAR(model::currentForTension(m, 50.0, 0.0), 50.0 / c, 1e-12);
  EXPECT_NEAR(model::currentForTension(m, 50.0, 0.01), 50.0 / (m.current.efficiency * c) + 1e-3 * m.current.friction_mA, 1e-12);
  EXPECT_NEAR(model::currentForTension(m, 50.0, -0.01), 50.0 * m.current.efficiency / c - 1e-3 * m.current.friction_mA, 1e-12);
}

// Connected and holding: what CanArm reads from the currents against the simulated arm's truth.
TEST(CanArmTension, EachCablesTensionIsReadFromItsDrivesCurrent) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  const hw::ArmCapabilities caps = r.can_arm->capabilities();
  EXPECT_TRUE(caps.measures_tension);
  EXPECT_TRUE(caps.tension_from_current);
  EXPECT_GT(caps.tension_sigma_N, 0.05);
  EXPECT_LT(caps.tension_sigma_N, 0.5);
  const hw::ArmReading reading = holdFor(r, 100);  // 1 s: five of the filter's time constants
  const Eigen::VectorXd& truth = simOf(r).physics().tensions();
  for (int j = 0; j < r.arm.cables(); ++j) {
    EXPECT_NEAR(reading.tension_N[j], truth[j], 0.1 * truth[j]) << "cable " << j + 1;
    EXPECT_NE(reading.motor_current_A[j], 0.0) << "cable " << j + 1;
  }
  EXPECT_EQ(r.can_arm->counters().rejected, 0u);
}

// Without motors.current the currents say nothing of the cables: no tension, no pretension (the
// arm is latched as found).
TEST(CanArmTension, WithoutMotorsCurrentTheArmMeasuresNoTensionAndTheCycleRefusesToPretension) {
  Rig r(true);
  r.arm.motors.has_current = false;  // CanArm reads the model it was given
  EXPECT_FALSE(r.can_arm->capabilities().measures_tension);
  EXPECT_FALSE(r.can_arm->capabilities().ground_truth);
  runtime::ControlCycle cycle(r.arm, *r.can_arm);
  std::string error;
  ASSERT_TRUE(cycle.connect(error)) << error;
  cycle.step(0, kDt);
  EXPECT_FALSE(cycle.beginPretension());
  cycle.step(kDt, kDt);
  EXPECT_EQ(cycle.state(), runtime::State::kConnected);
  EXPECT_TRUE(cycle.latchWithoutPretension());
  cycle.step(2 * kDt, kDt);
  EXPECT_EQ(cycle.state(), runtime::State::kReady);
  EXPECT_EQ(cycle.reading().tension_N.norm(), 0.0);
}

// Connects, pretensions and waits for Ready (10 s at most); returns the cycle's time.
double connectAndPretension(runtime::ControlCycle& cycle) {
  std::string error;
  EXPECT_TRUE(cycle.connect(error)) << error;
  double t = run(cycle, 0.0, 0.1);
  EXPECT_TRUE(cycle.beginPretension());
  while (cycle.state() == runtime::State::kPretensioning && t < 10.0) t = run(cycle, t, kDt);
  EXPECT_EQ(cycle.state(), runtime::State::kReady) << cycle.lastFault().text.data();
  return t;
}

// Pretension over CAN to `target_N` from the simulated arm's assembled 50 N. Returns the cycle's
// time, and the true tensions once Ready in `truth`.
double pretensionTo(Rig& r, runtime::ControlCycle& cycle, double target_N, Eigen::VectorXd& truth) {
  r.arm.cable.pretension_N = target_N;  // the simulated arm was assembled at the file's 50 N
  const double t = connectAndPretension(cycle);
  truth = simOf(r).physics().tensions();
  return t;
}

// The same on the simulated arm, which reads its true tensions: the reference.
Eigen::VectorXd referencePretension(double target_N) {
  model::ArmModel arm = armFile().model;
  arm.cable.pretension_N = target_N;
  sim::SimulatedArm sim_arm(arm);
  runtime::ControlCycle cycle(arm, sim_arm);
  connectAndPretension(cycle);
  return sim_arm.truth()->tension_N;
}

// The pretension step servos each joint's three cables to the target on average; the pose's
// gravity load splits them (the shipped arm at 35 N: 14..68 N on the simulated arm reading its
// true tensions). Over CAN, every joint's true mean within 10 % of the target, and every cable's
// true tension within 10 % of the target from where the reference (the simulated arm's own
// pretension, true tensions read) leaves it.
TEST(CanArmTension, PretensionPaysOutOrPullsInEveryCableToWithinTenPercentOfItsTarget) {
  for (double target : {35.0, 65.0}) {
    SCOPED_TRACE(target);
    Rig r;
    runtime::ControlCycle cycle(r.arm, *r.can_arm);
    Eigen::VectorXd truth;
    const double t = pretensionTo(r, cycle, target, truth);
    const Eigen::VectorXd reference = referencePretension(target);
    double worst_mean = 0, worst_cable = 0, worst_read = 0;
    for (int i = 0; i < r.arm.joints(); ++i) {
      double mean = 0;
      for (int local = 0; local < 3; ++local) mean += truth[r.arm.jointCable(i, local)] / 3.0;
      EXPECT_NEAR(mean, target, 0.1 * target) << "joint " << i + 1;
      worst_mean = std::max(worst_mean, std::abs(mean - target));
    }
    for (int j = 0; j < r.arm.cables(); ++j) {
      EXPECT_NEAR(truth[j], reference[j], 0.1 * target) << "cable " << j + 1 << " (read " << cycle.reading().tension_N[j] << " N)";
      worst_cable = std::max(worst_cable, std::abs(truth[j] - reference[j]));
      worst_read = std::max(worst_read, std::abs(truth[j] - cycle.reading().tension_N[j]));
    }
    std::printf("pretension over CAN to %.0f N: %.2f s; true tensions %.1f..%.1f N; worst joint mean %.2f N off, "
                "worst cable %.2f N off the reference, read within %.2f N of the truth\n",
                target, t - 0.1, truth.minCoeff(), truth.maxCoeff(), worst_mean, worst_cable, worst_read);
  }
}

// Pretensioned over CAN, a 10° step of α1, and an E-STOP then holds every joint within 0.1° for
// 10 s (issue 30: latched without pretension, joint 1 sagged from 10.0° to 11.7°).
TEST(CanArmTension, PretensionedAnEStopAfterATenDegreeStepHoldsEveryJointForTenSeconds) {
  Rig r;
  auto& sim = static_cast<armsim::SimulatorPlant&>(*r.plant).simulator();
  runtime::ControlCycle cycle(r.arm, *r.can_arm);
  Eigen::VectorXd truth;
  double t = pretensionTo(r, cycle, r.arm.cable.pretension_N, truth);
  ASSERT_EQ(cycle.state(), runtime::State::kReady);
  ASSERT_TRUE(cycle.start());
  Eigen::VectorXd desired = Eigen::VectorXd::Zero(r.arm.angles());
  desired[0] = 10.0 * std::numbers::pi / 180.0;
  cycle.setDesired(desired);
  t = run(cycle, t, 3.0);
  EXPECT_NEAR(sim.physics().angles()[0] * 180.0 / std::numbers::pi, 10.0, 0.2);
  cycle.emergencyStop();
  t = run(cycle, t, kDt);
  ASSERT_EQ(cycle.state(), runtime::State::kEStopped);
  const Eigen::VectorXd at_stop = sim.physics().angles();
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    t = run(cycle, t, kDt);
    worst = std::max(worst, (sim.physics().angles() - at_stop).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst * 180.0 / std::numbers::pi, 0.1);
  std::printf("E-STOP at the 10 deg step: every joint within %.4f deg for 10 s\n", worst * 180.0 / std::numbers::pi);
  EXPECT_FALSE(r.can_arm->fault().active()) << r.can_arm->fault().text.data();
}

}  // namespace
}  // namespace cdhm::can
