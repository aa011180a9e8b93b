// The observer's kinematics against the arm model's own: each joint axis's world direction and
// centre against finite differences of the forward kinematics, and the generalized gravity force
// against finite differences of the links' potential energy.

#include <gtest/gtest.h>

#include <cmath>

#include "core/model/kinematics.h"
#include "core/observer/observer.h"
#include "tests/support/malloc_counter.h"
#include "tests/support/test_arm.h"

namespace cdhm::observer {
namespace {

Eigen::VectorXd somePose(const model::ArmModel& arm) {
  Eigen::VectorXd q(arm.angles());
  for (int k = 0; k < q.size(); ++k) q[k] = 0.3 * std::sin(1.7 * k + 0.4);
  return q;
}

// One update on a still arm at `q` (the sensors and the latch there).
void settleAt(Observer& obs, const model::ArmModel& arm, const Eigen::VectorXd& q) {
  const Eigen::VectorXd motors = Eigen::VectorXd::Zero(arm.cables());
  obs.latch(q, motors, Eigen::VectorXd::Constant(arm.cables(), 50.0));
  obs.update(0.01, 0.01, q, motors, 0.1, nullptr);
}

TEST(ObserverKinematics, EachAxisMovesTheChainBeyondItAsItsDirectionAndCentreSay) {
  const model::ArmModel& arm = test::defaultArm();
  Observer obs(arm, arm.observer);
  const Eigen::VectorXd q = somePose(arm);
  settleAt(obs, arm, q);
  model::ArmPose pose, moved;
  model::forwardKinematics(arm, q, 0.1, pose);
  const double h = 1e-7;
  for (int k = 0; k < arm.angles(); ++k) {
    Eigen::VectorXd qk = q;
    qk[k] += h;
    model::forwardKinematics(arm, qk, 0.1, moved);
    // The tip moves by w_k × (tip − o_k)·h.
    Eigen::Matrix<double, Eigen::Dynamic, 3> jac(arm.angles(), 3);
    obs.contactJacobian(arm.joints(), pose.tip_m, jac);
    const Eigen::Vector3d fd = (moved.tip_m - pose.tip_m) / h;
    // Row k of the contact Jacobian is w_k × (p − o_k): its dot with a unit force is the torque;
    // the point's velocity under axis k is the same vector.
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(jac(k, a), fd[a], 1e-6) << "axis " << k << " component " << a;
  }
}

TEST(ObserverKinematics, GravityIsMinusTheGradientOfTheLinksPotential) {
  const model::ArmModel& arm = test::defaultArm();
  Observer obs(arm, arm.observer);
  const Eigen::VectorXd q = somePose(arm);
  settleAt(obs, arm, q);
  auto potential = [&](const Eigen::VectorXd& angles) {
    model::ArmPose p;
    model::forwardKinematics(arm, angles, 0.1, p);
    double z = 0;
    for (int i = 0; i < arm.joints(); ++i) z += p.joint_center[i].z() + 0.5 * arm.geometry.linkPitch() * p.link_rotation[i + 1](2, 0);
    return arm.links.mass_kg * 9.80665 * z;
  };
  const double h = 1e-6;
  for (int k = 0; k < arm.angles(); ++k) {
    Eigen::VectorXd a = q, b = q;
    a[k] += h;
    b[k] -= h;
    EXPECT_NEAR(obs.gravityTorque()[k], -(potential(a) - potential(b)) / (2 * h), 1e-6) << "axis " << k;
  }
}

// The observer's update allocates nothing: a moving, noisy arm whose residual is decided on (every
// hypothesis compared) as well as a quiet one. Not under AddressSanitizer (it owns malloc).
TEST(ObserverKinematics, UpdateAllocatesNothing) {
#ifndef CDHM_COUNT_MALLOC
  GTEST_SKIP() << "malloc is not counted under this build";
#else
  const model::ArmModel& arm = test::defaultArm();
  Observer obs(arm, arm.observer);
  Eigen::VectorXd q = somePose(arm), sensors = q;
  Eigen::VectorXd motors = Eigen::VectorXd::Zero(arm.cables()), tension = Eigen::VectorXd::Constant(arm.cables(), 50.0);
  obs.latch(q, motors, tension);
  obs.update(0.01, 0.01, q, motors, 0.1, &tension);
  g_mallocs = 0;
  g_count_malloc = true;
  for (int c = 2; c < 200; ++c) {
    // Motors that move against sensors that do not: a residual far beyond the noise.
    for (int j = 0; j < arm.cables(); ++j) motors[j] += 1e-5 * std::sin(0.1 * c + j);
    for (int k = 0; k < arm.angles(); ++k) sensors[k] = q[k] + 1e-4 * std::cos(0.3 * c + k);
    obs.update(0.01 * c, 0.01, sensors, motors, 0.1, &tension);
  }
  g_count_malloc = false;
  EXPECT_EQ(g_mallocs.load(), 0);
  EXPECT_GT(obs.estimate().chi2, arm.angles() + 30.0) << "the residual was meant to be decided on";
#endif
}

}  // namespace
}  // namespace cdhm::observer
