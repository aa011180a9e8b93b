// The simulated arm agrees with the arm file's feasibility figures (core/model/feasibility.h,
// docs/arms.md): an arm of the family the loader accepts pretensions and holds a step with every
// cable tensioned; the same arm at the pretension it refuses buckles on the simulated arm.

#include <gtest/gtest.h>

#include <QJsonObject>
#include <algorithm>
#include <string>

#include "core/experiment/experiment.h"
#include "core/experiment/experiment_runner.h"
#include "core/io/arm_file.h"
#include "core/model/feasibility.h"
#include "core/sim/simulated_arm_factory.h"
#include "tests/support/edited_arm.h"

namespace cdhm {
namespace {

// 24 joints / 72 cables with 45 mm tubes and 40 g links (1.8 m), at `pretension_N`: the issue's
// example of a lighter, longer chain.
model::ArmModel lightArm24(double pretension_N) {
  return test::editedArm([&](QJsonObject& root) {
    test::makeFamilyArm(root, 24, 0.045, 0.04);
    test::setArmField(root, "cables", "pretension_N", pretension_N);
  });
}

experiment::ExperimentResult stepOn(const model::ArmModel& arm) {
  const std::string text = R"({"name": "step", "duration_s": 4, "targets": [{"t_s": 1.0, "joint": 3, "alpha_deg": 5}]})";
  return experiment::runExperiment(experiment::loadExperimentFromBytes("step.json", text, arm), arm, sim::simulatedArmFactory, "");
}

TEST(ArmFamily, AnAcceptedLightTwentyFourJointArmPretensionsAndHoldsAStepWithEveryCableTensioned) {
  const model::ArmModel arm = lightArm24(30.0);
  const model::Feasibility f = model::analyzeFeasibility(arm);
  ASSERT_GT(f.critical_pretension_N, model::kBucklingMargin * 30.0);
  const experiment::ExperimentResult r = stepOn(arm);
  ASSERT_FALSE(r.rows.empty());
  double least = 1e9, most = 0;
  for (const auto& row : r.rows) {
    least = std::min(least, row.tension_N.minCoeff());
    most = std::max(most, row.tension_N.maxCoeff());
  }
  EXPECT_GT(least, 5.0);
  EXPECT_LT(most, arm.cable.max_tension_N);
  // The step reached: joint 3's α within 0.5° of 5° at the end.
  EXPECT_NEAR(r.rows.back().angle_deg[4], 5.0, 0.5);
  std::printf("[figures] light 24-joint arm at 30 N (buckles at %.1f N): tensions %.1f-%.1f N, joint 3 alpha %.2f deg\n",
              f.critical_pretension_N, least, most, r.rows.back().angle_deg[4]);
}

TEST(ArmFamily, TheSameArmAtThePretensionTheLoaderRefusesBucklesOnTheSimulatedArm) {
  // Loaded at 30 N, then given the 50 N the loader refuses (it buckles at 42 N by the figures).
  model::ArmModel arm = lightArm24(30.0);
  arm.cable.pretension_N = 50.0;
  EXPECT_FALSE(model::checkFeasible(arm, model::analyzeFeasibility(arm)).empty());
  try {
    stepOn(arm);
    ADD_FAILURE() << "the simulated arm held 50 N of pretension";
  } catch (const std::runtime_error& e) {
    // The pretension never settles: the chain buckles, its cables swing between slack and
    // hundreds of newtons (MuJoCo's state stays finite: no instability).
    EXPECT_NE(std::string(e.what()).find("pretension failed: pretension did not reach 50 N"), std::string::npos) << e.what();
    std::printf("[figures] light 24-joint arm at 50 N: %s\n", e.what());
  }
}

// Cables ten times as stiff on a 5 ms physics step: MuJoCo finds the state blowing up 30 ms in
// and resets it by itself; the run says so, and neither goes on nor blames the pretension.
TEST(ArmFamily, AnUnstableSimulationIsReportedAsSuchNotAsAPretensionFailure) {
  const model::ArmModel arm = test::editedArm([](QJsonObject& root) {
    test::setArmField(root, "cables", "ea_N", 450000);
    test::setArmField(root, "sim", "timestep_s", 0.005);
  });
  try {
    stepOn(arm);
    ADD_FAILURE() << "the run ended normally";
  } catch (const std::runtime_error& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("simulation unstable at 0.030 s"), std::string::npos) << why;
    EXPECT_NE(why.find("sim.timestep_s 0.005 s too large"), std::string::npos) << why;
    EXPECT_EQ(why.find("did not reach"), std::string::npos) << why;
    EXPECT_EQ(why.find("pretension failed"), std::string::npos) << why;
  }
}

}  // namespace
}  // namespace cdhm
