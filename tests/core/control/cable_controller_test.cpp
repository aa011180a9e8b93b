// The control law of docs/control.md on hand-computable cases, and the distinctive behaviour of
// puller-follower-ff: its reference profile, the torque balance of its feedforward, the common-mode
// elongation loop, role holding, rate independence, restart on a type switch, no allocation.

#include "core/control/cable_controller.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <numbers>
#include <random>

#include "core/model/kinematics.h"
#include "tests/support/test_arm.h"

#include "tests/support/malloc_counter.h"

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

// ---- puller-follower-ff ---------------------------------------------------------------------

struct FfSetup : LawSetup {
  FfSetup() { params.type = model::ControllerType::kPullerFollowerFf; }
};

// An ideal arm: it shows the angles the controller expected, and the motors are at their setpoints.
struct IdealArm {
  explicit IdealArm(CableController& c, const Eigen::VectorXd& motors, int angles)
      : ctl(c), q(Eigen::VectorXd::Zero(angles)), m(motors) {}
  void step(double dt, const Eigen::VectorXd& desired) {
    ctl.update(dt, q, desired, m);
    q = ctl.expectedAngles();
    m = ctl.setpoints();
  }
  CableController& ctl;
  Eigen::VectorXd q, m;
};

double fastestCableSpeed(const model::ArmModel& arm, const Eigen::VectorXd& a, const Eigen::VectorXd& b, double dt) {
  Eigen::VectorXd la(arm.cables()), lb(arm.cables());
  model::cablePathLengths(arm, a, la);
  model::cablePathLengths(arm, b, lb);
  return (la - lb).cwiseAbs().maxCoeff() / dt;
}

TEST(PullerFollowerFf, ReferenceReachesAStepAtTheCableSpeedAcceleratingOverTa) {
  FfSetup s;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  IdealArm arm(c, s.motors, s.arm.angles());
  Eigen::VectorXd desired = s.zero_angles;
  desired[0] = 10 * kDeg;
  Eigen::VectorXd path0(s.arm.cables()), path1(s.arm.cables());
  model::cablePathLengths(s.arm, s.zero_angles, path0);
  model::cablePathLengths(s.arm, desired, path1);
  const double distance = (path1 - path0).cwiseAbs().maxCoeff();  // the fastest cable's travel
  const double v = s.params.ref_speed_m_s, t_a = s.params.ref_accel_time_s;
  double top = 0, arrived = -1;
  Eigen::VectorXd prev = s.zero_angles;
  for (int k = 1; k <= 300; ++k) {
    arm.step(kDt, desired);
    const double speed = fastestCableSpeed(s.arm, c.referenceAngles(), prev, kDt);
    top = std::max(top, speed);
    // Accelerating over T_a: after half of it, about half the speed.
    if (k == static_cast<int>(std::lround(0.5 * t_a / kDt))) {
      EXPECT_NEAR(speed, 0.5 * v, 0.06 * v);
    }
    if (arrived < 0 && c.referenceAngles() == desired) arrived = k * kDt;
    prev = c.referenceAngles();
  }
  EXPECT_LE(top, v * 1.01) << "limited through the Jacobian at the reference: to first order";
  EXPECT_GT(top, 0.98 * v);
  // A trapezoid: distance / v + T_a, to a cycle or two.
  EXPECT_NEAR(arrived, distance / v + t_a, 2.5 * kDt);
  EXPECT_EQ(c.referenceRates().cwiseAbs().maxCoeff(), 0.0) << "at rest on the target";
}

TEST(PullerFollowerFf, AShortMoveStillAcceleratesAndBrakesOverTa) {
  FfSetup s;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  IdealArm arm(c, s.motors, s.arm.angles());
  Eigen::VectorXd desired = s.zero_angles;
  desired[1] = 1 * kDeg;  // far too short to reach the cable speed
  double arrived = -1;
  for (int k = 1; k <= 200 && arrived < 0; ++k) {
    arm.step(kDt, desired);
    if (c.referenceAngles() == desired) arrived = k * kDt;
  }
  EXPECT_NEAR(arrived, 2 * s.params.ref_accel_time_s, 2.5 * kDt) << "a triangle of 2·T_a, arrived at " << arrived;
}

TEST(PullerFollowerFf, TheReferenceDoesNotDependOnTheControlRate) {
  FfSetup s;
  double arrival[2] = {-1, -1};
  const double dts[2] = {0.01, 0.002};
  for (int r = 0; r < 2; ++r) {
    model::ControllerParams p = s.params;
    p.rate_hz = 1.0 / dts[r];
    CableController c(s.arm, p);
    c.latch(s.zero_angles, s.motors);
    IdealArm arm(c, s.motors, s.arm.angles());
    Eigen::VectorXd desired = s.zero_angles;
    desired[2] = 8 * kDeg;
    desired[5] = -4 * kDeg;
    for (int k = 1; k <= static_cast<int>(2.0 / dts[r]) && arrival[r] < 0; ++k) {
      arm.step(dts[r], desired);
      if (c.referenceAngles() == desired) arrival[r] = k * dts[r];
    }
  }
  ASSERT_GT(arrival[0], 0.0);
  EXPECT_NEAR(arrival[0], arrival[1], 0.015);
}

TEST(PullerFollowerFf, FeedforwardBalancesTheGeometricStiffnessAndKeepsEveryCableTensioned) {
  FfSetup s;
  s.params.k_eps_per_s = 0;  // the actuation is then the feedforward's alone
  s.params.k_theta_per_s = 1e-9;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);  // no pretension cycle: T_0 is the nominal pretension
  IdealArm arm(c, s.motors, s.arm.angles());
  Eigen::VectorXd desired = s.zero_angles;
  desired[0] = 10 * kDeg;
  for (int k = 0; k < 200; ++k) arm.step(kDt, desired);
  ASSERT_EQ(c.referenceAngles(), desired);
  // J(θ_r)ᵀ(T_0 + K·ε_ff) = J(θ_0)ᵀ·T_0: the generalized torques of the pretensioned straight arm.
  const int n = s.arm.angles(), nc = s.arm.cables();
  Eigen::VectorXd L(nc), t0 = Eigen::VectorXd::Constant(nc, s.arm.cable.pretension_N), t = t0;
  Eigen::MatrixXd j0(nc, n), jr(nc, n);
  model::cablePathJacobian(s.arm, s.zero_angles, L, j0);
  model::cablePathJacobian(s.arm, desired, L, jr);
  for (int j = 0; j < nc; ++j) t[j] += s.arm.cable_stiffness_N_m[j] * c.feedforwardStretch()[j];
  const Eigen::VectorXd uncompensated = jr.transpose() * t0 - j0.transpose() * t0;
  const Eigen::VectorXd residual = jr.transpose() * t - j0.transpose() * t0;
  EXPECT_GT(uncompensated.cwiseAbs().maxCoeff(), 2.0) << "−T·h/2 per cable and joint: about 2.4 N·m at 10°";
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 0.02 * uncompensated.cwiseAbs().maxCoeff());
  // Holding the bend needs the follower (local #2) tighter and the puller #3 looser...
  EXPECT_GT(c.feedforwardStretch()[12], c.feedforwardStretch()[24] + 0.001);
  // ...and no cable below the feedforward's least tension (by Hooke's law from the elongations).
  for (int j = 0; j < nc; ++j)
    EXPECT_GE(s.arm.cable.pretension_N + s.arm.cable_stiffness_N_m[j] * c.elongations()[j],
              s.params.ff_min_tension_N - 0.1);
  // The motors hold the arm at θ_r: rigid kinematics plus ε_ff.
  Eigen::VectorXd path0(nc), path(nc);
  model::cablePathLengths(s.arm, s.zero_angles, path0);
  model::cablePathLengths(s.arm, desired, path);
  const Eigen::VectorXd actuation = c.setpoints() - s.motors;
  EXPECT_LT((actuation - (path0 - path + c.feedforwardStretch())).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(PullerFollowerFf, ElongationIsRegulatedInTheTriplesCommonModeOnly) {
  FfSetup s;
  s.params.max_speed_m_s = 10.0;  // no speed clamping
  s.params.k_eps_per_s = 20.0;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  Eigen::VectorXd desired = s.zero_angles;
  desired[0] = 10 * kDeg;
  Eigen::VectorXd tight = s.motors;
  tight[12] += 0.001;  // the follower of joint 1 stretched by 1 mm
  c.update(kDt, s.zero_angles, desired, tight);  // starts the reference
  c.update(kDt, s.zero_angles, desired, tight);
  ASSERT_EQ(c.roles()[12], CableRole::kFollower);
  const double common = c.increments()[12] - c.drivingLengths()[12];
  EXPECT_LT(common, 0.0) << "a tight triple pays out";
  for (int local = 0; local < 3; ++local) {
    const int j = s.arm.jointCable(0, local);
    EXPECT_NEAR(c.increments()[j] - c.drivingLengths()[j], common, 1e-15) << "the same on all three cables";
  }
  // The follower still pays out at least half of what the kinematics asks.
  EXPECT_LE(c.increments()[12], 0.5 * c.drivingLengths()[12] + 1e-15);
}

TEST(PullerFollowerFf, RolesDoNotChatterAtRest) {
  FfSetup s;
  CableController c(s.arm, s.params);
  c.latch(s.zero_angles, s.motors);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02 * kDeg);  // one potentiometer count
  Eigen::VectorXd q = s.zero_angles, m = s.motors;
  std::vector<CableRole> last;
  int switches = 0;
  for (int k = 0; k < 400; ++k) {
    if (k > 10) {
      for (int i = 0; i < s.arm.angles(); ++i) q[i] = noise(rng);
    }
    c.update(kDt, q, s.zero_angles, m);
    m = c.setpoints();
    if (k > 10)
      for (int j = 0; j < s.arm.cables(); ++j) switches += c.roles()[j] != last[j];
    last = c.roles();
  }
  EXPECT_EQ(switches, 0) << "the paper's law switches on every sign change of the noise";
}

TEST(PullerFollowerFf, SwitchingToItRestartsTheReferenceWhereTheArmIs) {
  FfSetup s;
  model::ControllerParams paper = s.params;
  paper.type = model::ControllerType::kPullerFollower;
  CableController c(s.arm, paper);
  c.latch(s.zero_angles, s.motors);
  Eigen::VectorXd q = s.zero_angles, l0(s.arm.cables()), l(s.arm.cables());
  q[0] = 3 * kDeg;
  model::cablePathLengths(s.arm, s.zero_angles, l0);
  model::cablePathLengths(s.arm, q, l);
  const Eigen::VectorXd m = s.motors + (l0 - l);  // the motors that hold the arm there
  c.update(kDt, q, q, m);
  c.setParams(s.params);
  c.update(kDt, q, q, m);
  EXPECT_NEAR((c.referenceAngles() - q).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_LT(c.increments().cwiseAbs().maxCoeff(), 1e-9) << "nothing jumps";
}

#ifdef CDHM_COUNT_MALLOC
TEST(CableController, UpdateAllocatesNothing) {
  FfSetup s;
  for (auto type : {model::ControllerType::kPullerFollowerFf, model::ControllerType::kPullerFollower,
                    model::ControllerType::kAngleOnly}) {
    model::ControllerParams p = s.params;
    p.type = type;
    CableController c(s.arm, p);
    Eigen::VectorXd tension = Eigen::VectorXd::Constant(s.arm.cables(), 50.0);
    c.latch(s.zero_angles, s.motors);
    Eigen::VectorXd q = s.zero_angles, d = s.zero_angles, m = s.motors;
    g_mallocs = 0;
    g_count_malloc = true;
    c.updatePretension(kDt, q, d, m, tension, 50.0);
    c.latch(q, m);
    for (int k = 0; k < 200; ++k) {
      if (k == 20) d[0] = 10 * kDeg;  // a step
      if (k == 60) d[3] = -5 * kDeg;  // another while moving
      if (k > 100) d[2] = 0.1 * std::sin(0.05 * k);  // a moving target
      c.update(kDt, q, d, m);
      q = 0.5 * (q + c.referenceAngles());
      m = c.setpoints();
    }
    g_count_malloc = false;
    EXPECT_EQ(g_mallocs.load(), 0) << io::controllerTypeName(type);
  }
}
#endif

}  // namespace
}  // namespace cdhm::control
