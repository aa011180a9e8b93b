// Whether an arm of the family can work, from its file alone (core/model/feasibility.h,
// docs/arms.md): the figures of the shipped arm, and arm files that cannot work refused at load
// naming the field and the numbers. The simulated arm's agreement with the figures is in
// tests/core/experiment/arm_family_test.cpp.

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonObject>
#include <cmath>
#include <string>

#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/model/feasibility.h"
#include "core/model/kinematics.h"
#include "tests/support/edited_arm.h"
#include "tests/support/test_arm.h"

namespace cdhm {
namespace {

// The loader's message for `bytes`, or "" where it loads.
std::string refusal(const std::string& bytes) {
  try {
    io::loadArmFileFromBytes("arm.json", bytes);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Feasibility, TheShippedArmIsStableAtItsPretensionHeldAndWithinItsTravel) {
  const model::ArmModel& arm = test::defaultArm();
  const model::Feasibility f = model::analyzeFeasibility(arm);
  // Its notes: the through-cables buckle the chain "near 100 N" (measured on the simulated arm,
  // docs/simulation.md); at 50 N the cables carry the 1.8 m cantilever without one going slack.
  EXPECT_GT(f.critical_pretension_N, 80.0);
  EXPECT_LT(f.critical_pretension_N, 100.0);
  EXPECT_GT(f.critical_pretension_N, model::kBucklingMargin * arm.cable.pretension_N);
  EXPECT_LT(f.leastPretension(arm.controller.ff_min_tension_N), arm.cable.pretension_N);
  EXPECT_LT(arm.cable.pretension_N + f.gravity_largest_N, arm.cable.max_tension_N);
  EXPECT_GT(f.travel_needed_m, 0.015);  // a joint at 28° moves its cables by about r·θ
  EXPECT_LT(f.travel_needed_m, arm.motors.travel_max_m);
  EXPECT_EQ(f.unheld_joint, 0);
  EXPECT_TRUE(model::checkFeasible(arm, f).empty());
  EXPECT_EQ(refusal(test::editedArmBytes([](QJsonObject&) {})), "");
}

// The gravity tensions balance the gravity torque on every joint, each triple about its mean.
TEST(Feasibility, TheGravityTensionsHoldEveryJointAndLeaveEachTriplesMeanAlone) {
  const model::ArmModel& arm = test::defaultArm();
  const model::Feasibility f = model::analyzeFeasibility(arm);
  ASSERT_EQ(f.gravity_tension_N.size(), arm.cables());
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(arm.angles()), length(arm.cables());
  Eigen::MatrixXd J(arm.cables(), arm.angles());
  model::cablePathJacobian(arm, zero, length, J);
  const Eigen::VectorXd cable_torque = -J.transpose() * f.gravity_tension_N;
  // The straight horizontal arm: link l's mass at its joint centre plus half a pitch, so joint i
  // carries m·g·Σ_{l ≥ i} ((l − i) + 1/2)·pitch about its pitch axis (β) and nothing about α.
  const double pitch = arm.geometry.linkPitch(), mg = arm.links.mass_kg * 9.80665;
  for (int i = 1; i <= arm.joints(); ++i) {
    double moment = 0.0;
    for (int l = i; l <= arm.joints(); ++l) moment += mg * ((l - i) + 0.5) * pitch;
    EXPECT_NEAR(cable_torque[2 * (i - 1)], 0.0, 1e-6) << "joint " << i << " alpha";
    EXPECT_NEAR(std::abs(cable_torque[2 * (i - 1) + 1]), moment, 1e-4 * moment) << "joint " << i << " beta";
    double mean = 0.0;
    for (int local = 0; local < 3; ++local) mean += f.gravity_tension_N[arm.jointCable(i - 1, local)] / 3.0;
    EXPECT_NEAR(mean, 0.0, 1e-9) << "joint " << i;
  }
  EXPECT_NEAR(f.gravity_torque_joint1_N_m, 10.59, 0.01);
  // The bottom cables of the proximal joints lose 20.6 N, the top ones gain 32.2 N about the
  // pretension (their moment arms differ: the holes are 120° apart).
  EXPECT_NEAR(f.gravity_least_N, -20.6, 0.1);
  EXPECT_NEAR(f.gravity_largest_N, 32.2, 0.1);
}

TEST(Feasibility, AnArmThatBucklesUnderItsPretensionIsRefusedNamingTheFigures) {
  // The 24 joints, 45 mm tubes, 40 g links at the shipped 50 N.
  const std::string why = refusal(test::editedArmBytes([](QJsonObject& r) { test::makeFamilyArm(r, 24, 0.045, 0.04); }));
  EXPECT_NE(why.find("arm.json"), std::string::npos) << why;
  EXPECT_NE(why.find("cables.pretension_N"), std::string::npos) << why;
  EXPECT_NE(why.find("50.0 N is too much"), std::string::npos) << why;
  EXPECT_NE(why.find("buckles at 42."), std::string::npos) << why;
  EXPECT_NE(why.find("at most 35."), std::string::npos) << why;
  // At 30 N it loads.
  EXPECT_EQ(refusal(test::editedArmBytes([](QJsonObject& r) {
              test::makeFamilyArm(r, 24, 0.045, 0.04);
              test::setArmField(r, "cables", "pretension_N", 30);
            })),
            "");
}

TEST(Feasibility, AnArmNoPretensionCanHoldIsRefusedSayingSo) {
  // The 24 joints with the shipped 120 mm tubes and 100 g links (3.6 m): keeping every
  // cable taut against 42 N m takes more pretension than the chain stands.
  const std::string why = refusal(test::editedArmBytes([](QJsonObject& r) { test::makeFamilyArm(r, 24, 0.12, 0.1); }));
  EXPECT_NE(why.find("no pretension works"), std::string::npos) << why;
  EXPECT_NE(why.find("42.4 N m of gravity on joint 1"), std::string::npos) << why;
  EXPECT_NE(why.find("also cables.pretension_N: 50.0 N is too little"), std::string::npos) << why;
}

TEST(Feasibility, TooLittlePretensionTooWeakCablesAndTooShortATravelAreRefused) {
  std::string why = refusal(test::editedArmBytes([](QJsonObject& r) { test::setArmField(r, "cables", "pretension_N", 30); }));
  EXPECT_NE(why.find("cables.pretension_N: 30.0 N is too little"), std::string::npos) << why;
  EXPECT_NE(why.find("it takes at least 35.6 N"), std::string::npos) << why;
  why = refusal(test::editedArmBytes([](QJsonObject& r) { test::setArmField(r, "cables", "max_tension_N", 75); }));
  EXPECT_NE(why.find("cables.max_tension_N"), std::string::npos) << why;
  EXPECT_NE(why.find("takes 82 N on cable"), std::string::npos) << why;
  EXPECT_NE(why.find("above 75 N"), std::string::npos) << why;
  why = refusal(test::editedArmBytes([](QJsonObject& r) { test::setArmField(r, "motors", "travel_m", QJsonArray{-0.02, 0.02}); }));
  EXPECT_NE(why.find("motors.travel_m"), std::string::npos) << why;
  EXPECT_NE(why.find("at its 28 deg soft limits"), std::string::npos) << why;
  EXPECT_NE(why.find("beyond the motors' +-20.0 mm"), std::string::npos) << why;
}

// A bus map whose traffic does not fit its buses at the file's control rate is refused at load, as
// CanArm refuses it at connect: the shipped map carries 24-26 % per bus at 100 Hz, so 300 Hz is
// beyond the 70 % (core/model/bus_load.h).
TEST(Feasibility, ABusMapBeyondTheBusLoadBudgetIsRefusedNamingTheBusAndTheLoad) {
  const std::string why = refusal(test::editedArmBytes([](QJsonObject& r) { test::setArmField(r, "controller", "rate_hz", 300); }));
  EXPECT_NE(why.find("can.buses[0]: carries 72.9 % of its 1000000 bit/s at controller.rate_hz 300 Hz, above the 70 % limit"),
            std::string::npos) << why;
  EXPECT_NE(why.find("(and 2 more problems)"), std::string::npos) << why;  // can1 and can3 as well
  EXPECT_EQ(refusal(test::editedArmBytes([](QJsonObject& r) { test::setArmField(r, "controller", "rate_hz", 270); })), "");
}

}  // namespace
}  // namespace cdhm
