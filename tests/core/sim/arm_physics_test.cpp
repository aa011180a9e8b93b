// Physics of the simulated arm: cables pull the right way, go slack, obey Hooke's law; gravity.

#include "core/sim/arm_physics.h"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>
#include <string>

#include "core/io/arm_file.h"
#include "core/model/kinematics.h"
#include "core/sim/arm_simulator.h"
#include "tests/support/test_arm.h"

namespace cdhm::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

model::ArmModel weightlessArm() {
  model::ArmModel arm = test::defaultArm();
  arm.sim.gravity_m_s2 = 0.0;
  return arm;
}

// Motor positions as the simulator holds them after reset: the assembled pretension pull-in.
Eigen::VectorXd assembledPull(const model::ArmModel& arm) {
  Eigen::VectorXd pull(arm.cables());
  for (int j = 0; j < arm.cables(); ++j) pull[j] = arm.cable.pretension_N / arm.cable_stiffness_N_m[j];
  return pull;
}

void hold(ArmPhysics& p, const Eigen::VectorXd& pull, double seconds) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(pull.size());
  const int steps = static_cast<int>(seconds / p.timestep());
  for (int s = 0; s < steps; ++s) p.step(pull, zero, 0.0, 0.0);
}

TEST(ArmPhysics, PulledCableTurnsTheJointTheWayTheKinematicsPredicts) {
  const model::ArmModel arm = weightlessArm();
  for (int local = 0; local < 3; ++local) {
    ArmPhysics p(arm);
    Eigen::VectorXd pull = assembledPull(arm);
    hold(p, pull, 0.2);
    const Eigen::VectorXd q0 = p.angles();
    const int cable = arm.jointCable(0, local);
    pull[cable] += 0.0005;  // pull joint 1's cable in by 0.5 mm
    hold(p, pull, 1.0);
    const Eigen::Vector2d dq = (p.angles() - q0).head<2>();
    // Pulling shortens the cable's path: the joint moves against the gradient of L_j.
    Eigen::VectorXd L(arm.cables());
    Eigen::MatrixXd J(arm.cables(), arm.angles());
    model::cablePathJacobian(arm, q0, L, J);
    const Eigen::Vector2d grad(J(cable, 0), J(cable, 1));
    EXPECT_GT(dq.norm(), 0.1 * kDeg) << "local " << local + 1;
    EXPECT_GT(-dq.dot(grad) / (dq.norm() * grad.norm()), 0.95) << "local " << local + 1;
    EXPECT_LT(p.pathLengths()[cable], L[cable]);
  }
}

TEST(ArmPhysics, PaidOutCableIsExactlySlack) {
  const model::ArmModel arm = weightlessArm();
  ArmPhysics p(arm);
  Eigen::VectorXd pull = assembledPull(arm);
  // A single cable paid out is kept taut by its joint turning toward it; pay out all three of
  // joint 12 by more than their stretch (50 N / 18 kN/m < 3 mm) and they go slack.
  for (int local = 0; local < 3; ++local) pull[arm.jointCable(11, local)] -= 0.005;
  hold(p, pull, 0.5);
  for (int local = 0; local < 3; ++local) {
    EXPECT_LT(p.stretches()[arm.jointCable(11, local)], 0.0);
    EXPECT_EQ(p.tensions()[arm.jointCable(11, local)], 0.0);
  }
  EXPECT_GT(p.tensions()[arm.jointCable(10, 0)], 0.0);
  for (int j = 0; j < arm.cables(); ++j) EXPECT_GE(p.tensions()[j], 0.0);
}

TEST(ArmPhysics, TensionFollowsHookesLaw) {
  const model::ArmModel arm = weightlessArm();
  ArmPhysics p(arm);
  Eigen::VectorXd pull = assembledPull(arm);
  hold(p, pull, 0.3);
  for (int joint : {0, 5, 11}) {
    const int cable = arm.jointCable(joint, 0);
    // Independent of the model's own bookkeeping: stretch from the motor and the path lengths.
    auto stretch = [&] {
      Eigen::VectorXd L(arm.cables()), L0(arm.cables());
      model::cablePathLengths(arm, p.angles(), L);
      model::cablePathLengths(arm, Eigen::VectorXd::Zero(arm.angles()), L0);
      return L[cable] - L0[cable] + pull[cable];
    };
    const double s0 = stretch(), t0 = p.tensions()[cable];
    // Common-mode pull of the joint's three cables raises tension without turning the joint much.
    for (int local = 0; local < 3; ++local) pull[arm.jointCable(joint, local)] += 0.0004;
    hold(p, pull, 1.0);
    const double ratio = (p.tensions()[cable] - t0) / (stretch() - s0);
    const double k = arm.cable.ea_N / arm.cable_free_length_m[cable];
    EXPECT_NEAR(ratio / k, 1.0, 0.02) << "cable " << cable + 1;
  }
}

TEST(ArmPhysics, GravityDroopOfTheLockedArmIsPlausible) {
  const model::ArmModel& arm = test::defaultArm();
  ArmPhysics p(arm);
  Eigen::VectorXd pull = assembledPull(arm);
  hold(p, pull, 3.0);
  // docs/simulation.md: with every motor locked at the pretension the 1.8 m cantilever of 1.2 kg
  // sags by the cables' stretch. Joint 1 carries the whole moment and pitches down by 0.5–2°; the
  // through-cables it stretches lift the distal joints a little; the tip drops by 5–60 mm; nothing
  // yaws and no cable goes slack.
  model::ArmPose pose;
  model::forwardKinematics(arm, p.angles(), 0.0, pose);
  EXPECT_LT(pose.tip_m.z(), -0.005);
  EXPECT_GT(pose.tip_m.z(), -0.060);
  EXPECT_LT(p.angles()[1], -0.5 * kDeg);
  EXPECT_GT(p.angles()[1], -2.0 * kDeg);
  for (int i = 0; i < arm.joints(); ++i) {
    EXPECT_LT(std::abs(p.angles()[2 * i + 1]), 2.0 * kDeg) << "joint " << i + 1;
    EXPECT_LE(std::abs(p.angles()[2 * i + 1]), std::abs(p.angles()[1])) << "joint 1 droops most";
    EXPECT_NEAR(p.angles()[2 * i], 0.0, 0.01 * kDeg) << "no yaw from gravity";
  }
  EXPECT_GT(p.tensions().minCoeff(), 0.0);
  RecordProperty("tip_droop_mm", std::to_string(-pose.tip_m.z() * 1000));
}

// The environment's pieces far from every link are set aside every 10 steps (MuJoCo 2.2 has no
// midphase); the ones near a link stay, and a link pressed into a solid touches it.
TEST(ArmPhysics, OnlyTheEnvironmentsPiecesNearALinkAreTested) {
  const model::ArmModel& arm = test::defaultArm();
  env::Environment pipe;
  env::Solid tube;
  tube.name = "inlet";
  tube.shape = env::Solid::Shape::kTube;
  tube.from_m = Eigen::Vector3d(1.3, 0, 0);  // the last links of the straight arm at feed 0 are in it
  tube.to_m = Eigen::Vector3d(2.25, 0, 0);
  tube.inner_radius_m = 0.09;
  tube.wall_m = 0.005;
  pipe.solids.push_back(tube);
  ArmPhysics in_pipe(arm, &pipe);
  EXPECT_EQ(in_pipe.activeEnvironmentGeoms(), 0) << "the straight arm keeps 50 mm from the bore, more than the 20 mm kept";
  // A box whose top is 1 mm into the tip link: it and nothing else is tested, and it is touched.
  env::Environment block = pipe;
  env::Solid box;
  box.name = "block";
  box.shape = env::Solid::Shape::kBox;
  const double tip_x = arm.feed.travel_min_m + arm.geometry.base_tube_length_m + arm.joints() * arm.geometry.linkPitch();
  box.center_m = Eigen::Vector3d(tip_x - 0.05, 0, -arm.links.tube_outer_radius_m - 0.05 + 0.001);
  box.size_m = Eigen::Vector3d(0.05, 0.2, 0.1);
  block.solids.push_back(box);
  ArmPhysics touching(arm, &block);
  EXPECT_EQ(touching.activeEnvironmentGeoms(), 1);
  hold(touching, assembledPull(arm), 0.02);
  EXPECT_GT(touching.contacts(), 0);
}

// The physics step (ArmPhysics::substeps, docs/arms.md): the shipped arm keeps its 1 ms (a growth
// of 1.10 per step, which the pins' friction absorbs: the same results as 0.25 ms); the light
// 24-joint arm, whose 1 ms run went wrong without MuJoCo noticing (growth 4.1), runs in 4 steps of
// 0.25 ms; cables a thousand times as stiff are refused naming both steps.
TEST(ArmPhysics, ThePhysicsStepIsCutWhereTheStiffestModeWouldGrowAndKeptWhereItWouldNot) {
  const ArmPhysics shipped(test::defaultArm());
  EXPECT_EQ(shipped.substeps(), 1);
  EXPECT_DOUBLE_EQ(shipped.timestep(), test::defaultArm().sim.timestep_s);
  EXPECT_NEAR(shipped.growthPerStep(), 1.10, 0.01);
  const model::ArmModel light = io::loadArmFile(test::resourcePath("arms/light-cdhm24.json"));
  const ArmPhysics light_physics(light);
  EXPECT_NEAR(light_physics.growthPerStep(), 4.13, 0.01);
  EXPECT_EQ(light_physics.substeps(), 4);
  EXPECT_DOUBLE_EQ(light_physics.timestep(), 0.00025);
  model::ArmModel stiff = test::defaultArm();
  stiff.cable.ea_N *= 1000;
  stiff.finalize();
  try {
    ArmPhysics p(stiff);
    ADD_FAILURE() << "accepted with " << p.substeps() << " substeps";
  } catch (const std::invalid_argument& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("sim.timestep_s: even 1.5625e-05 s (0.001 s in 64 steps)"), std::string::npos) << why;
    EXPECT_NE(why.find("above 2"), std::string::npos) << why;
  }
}

// MuJoCo's "Nan, Inf or huge value in QACC" (here from a cable pulled in by 100 km, some 10⁹ N,
// which no controller would command and whose acceleration passes MuJoCo's 1e10): the physics stops at the
// last good state instead of restarting straight as MuJoCo's own reset would have it.
TEST(ArmPhysics, ABlowUpIsLatchedWithItsTimeAndTheStateKept) {
  ArmPhysics p(test::defaultArm());
  const model::ArmModel& arm = test::defaultArm();
  p.reset(Eigen::VectorXd::Zero(arm.angles()), 0.0);
  const Eigen::VectorXd pull = Eigen::VectorXd::Zero(arm.cables()), rate = Eigen::VectorXd::Zero(arm.cables());
  for (int k = 0; k < 20; ++k) p.step(pull, rate, 0.0, 0.0);
  EXPECT_LT(p.unstableAt(), 0.0);
  const Eigen::VectorXd before = p.angles();
  Eigen::VectorXd bad = pull;
  bad[3] = 1e5;
  p.step(bad, rate, 0.0, 0.0);
  EXPECT_NEAR(p.unstableAt(), 0.020, 1e-9);
  EXPECT_GE(p.unstableDof(), 0);
  EXPECT_EQ(p.angles(), before);
  for (int k = 0; k < 5; ++k) p.step(pull, rate, 0.0, 0.0);  // stopped: nothing moves
  EXPECT_EQ(p.angles(), before);
  EXPECT_NEAR(p.unstableAt(), 0.020, 1e-9);
}

}  // namespace
}  // namespace cdhm::sim
