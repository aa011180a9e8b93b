// The simulated arm agrees with the arm file's feasibility figures (core/model/feasibility.h,
// docs/arms.md): an arm of the family the loader accepts pretensions and holds a step with every
// cable tensioned; the same arm at the pretension it refuses buckles on the simulated arm.

#include <gtest/gtest.h>

#include <QJsonObject>
#include <QJsonArray>
#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

#include "core/experiment/experiment.h"
#include "core/experiment/experiment_runner.h"
#include "core/io/arm_file.h"
#include "core/model/feasibility.h"
#include "core/sim/simulated_arm_factory.h"
#include "tests/support/edited_arm.h"
#include "tests/support/sanitizers.h"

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

// The least and the largest tension any cable carried in the run's rows (N).
std::pair<double, double> tensionRange(const experiment::ExperimentResult& r) {
  double least = 1e9, most = 0;
  for (const auto& row : r.rows) {
    least = std::min(least, row.tension_N.minCoeff());
    most = std::max(most, row.tension_N.maxCoeff());
  }
  return {least, most};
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
  const auto [least, most] = tensionRange(r);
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

// Cables a thousand times as stiff: no physics step down to 1/64 of sim.timestep_s simulates
// them (core/sim/arm_physics.h); the run is refused naming both steps, before any pretension.
TEST(ArmFamily, AnArmNoPhysicsStepCanSimulateIsRefusedNamingTheStepsNotThePretension) {
  const model::ArmModel arm = test::editedArm([](QJsonObject& root) { test::setArmField(root, "cables", "ea_N", 45e6); });
  try {
    stepOn(arm);
    ADD_FAILURE() << "the run ended normally";
  } catch (const std::exception& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("sim.timestep_s: even 1.5625e-05 s (0.001 s in 64 steps) grows the stiffest cable-link mode"),
              std::string::npos) << why;
    EXPECT_EQ(why.find("pretension"), std::string::npos) << why;
  }
}

// The light 24-joint arm's 1 ms run went wrong without MuJoCo noticing (joint 1 at −41°/+41° on
// its saturated sensors after a 10° step); cut into 4 physics steps it settles like the others.
TEST(ArmFamily, TheLightTwentyFourJointArmsStepIsRightWithItsPhysicsStepCut) {
  const model::ArmModel arm = io::loadArmFile(test::resourcePath("arms/light-cdhm24.json"));
  const experiment::ExperimentResult r = experiment::runExperiment(
      experiment::loadExperiment(test::resourcePath("experiments/single-joint-alpha-step.json"), arm), arm,
      sim::simulatedArmFactory, "");
  const QJsonObject j1 = r.summary["joints"].toArray()[0].toObject();
  EXPECT_NEAR(j1["final_alpha_deg"].toDouble(), 10.0, 0.1);
  EXPECT_NEAR(j1["final_beta_deg"].toDouble(), 0.0, 0.1);
  EXPECT_LT(j1["settling_time_s"].toDouble(), 1.0);
}

// The shipped arms of the family (resources/arms; docs/arms.md has their figures): each
// pretensions and runs a single-joint step, the six-joint sequence and a curved path that fits it
// with no fault, no contact decided and every cable tensioned. (The paper's arm runs the same
// experiments in experiment_bars_test.cpp and path_execution_test.cpp.)
void runShipped(const std::string& arm_file, const std::string& experiment_file) {
  const bool path = experiment_file.find("curved") != std::string::npos;
  const model::ArmModel arm = io::loadArmFile(test::resourcePath("arms/" + arm_file));
  const experiment::ExperimentResult r = experiment::runExperiment(
      experiment::loadExperiment(test::resourcePath("experiments/" + experiment_file), arm), arm, sim::simulatedArmFactory, "");
  ASSERT_FALSE(r.rows.empty());
  const QJsonObject o = r.summary["observer"].toObject();
  EXPECT_TRUE(o["cable_faults"].toArray().isEmpty());
  EXPECT_TRUE(o["contacts"].toArray().isEmpty());
  EXPECT_TRUE(o["held_at_s"].isNull());
  const auto [least, most] = tensionRange(r);
  EXPECT_GT(least, 1.0);
  EXPECT_LT(most, arm.cable.max_tension_N);
  if (path) {
    EXPECT_TRUE(r.summary["path"].toObject()["completed"].toBool());
  } else {
    // Every joint the experiment moves ends within 0.2° of its last target (10° α).
    for (const QJsonValue& v : r.summary["joints"].toArray()) {
      const QJsonObject j = v.toObject();
      EXPECT_NEAR(j["final_alpha_deg"].toDouble(), 10.0, 0.2) << "joint " << j["joint"].toInt();
      EXPECT_NEAR(j["final_beta_deg"].toDouble(), 0.0, 0.2) << "joint " << j["joint"].toInt();
    }
  }
  std::printf("[figures] %s, %s: cables %.1f-%.1f N\n", arm_file.c_str(), experiment_file.c_str(), least, most);
}

// Under the sanitizers the 24-joint arm's longer runs are left to the default preset (its curved
// path takes 23 s there, its six-joint sequence 6 s, some 6× that sanitized): the same code runs
// sanitized on the 6-joint arm and in the 24-joint arm's single step.

TEST(ShippedArm, ShortSixJointsRunsTheStepWithNoFaultAndEveryCableTensioned) {
  runShipped("short-cdhm6.json", "single-joint-alpha-step.json");
}
TEST(ShippedArm, ShortSixJointsRunsTheSixJointSequenceWithNoFaultAndEveryCableTensioned) {
  runShipped("short-cdhm6.json", "six-joint-sequence.json");
}
TEST(ShippedArm, ShortSixJointsRunsItsCurvedPathWithNoFaultAndEveryCableTensioned) {
  runShipped("short-cdhm6.json", "short-cdhm6/curved-path.json");
}
TEST(ShippedArm, LightTwentyFourJointsRunsTheStepWithNoFaultAndEveryCableTensioned) {
  runShipped("light-cdhm24.json", "single-joint-alpha-step.json");
}
TEST(ShippedArm, LightTwentyFourJointsRunsTheSixJointSequenceWithNoFaultAndEveryCableTensioned) {
  CDHM_DEFAULT_PRESET_ONLY();
  runShipped("light-cdhm24.json", "six-joint-sequence.json");
}
TEST(ShippedArm, LightTwentyFourJointsRunsItsCurvedPathWithNoFaultAndEveryCableTensioned) {
  CDHM_DEFAULT_PRESET_ONLY();
  runShipped("light-cdhm24.json", "light-cdhm24/curved-path.json");
}

}  // namespace
}  // namespace cdhm
