// The consistency monitor's gravity stretch steps each angle from the chain's frames before its
// joint (SensorConsistency::potentialFrom) instead of recomputing the whole chain: the same
// arithmetic, so the same bits as the stretch from 1 + 24 whole chains (computed here as the
// monitor did before, from forwardKinematics alone).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "core/control/sensor_consistency.h"
#include "core/model/kinematics.h"
#include "tests/support/test_arm.h"

namespace cdhm::control {
namespace {

double wholeChainPotential(const model::ArmModel& arm, const Eigen::VectorXd& q) {
  model::ArmPose pose;
  model::forwardKinematics(arm, q, 0.0, pose);
  const double half = 0.5 * arm.geometry.linkPitch();
  double z = 0.0;
  for (int i = 0; i < arm.joints(); ++i) z += pose.joint_center[i].z() + half * pose.link_rotation[i + 1](2, 0);
  return arm.links.mass_kg * 9.80665 * z;
}

Eigen::VectorXd wholeChainTorque(const model::ArmModel& arm, const Eigen::VectorXd& q) {
  const double v0 = wholeChainPotential(arm, q);
  Eigen::VectorXd out(arm.angles()), stepped = q;
  for (int k = 0; k < arm.angles(); ++k) {
    stepped[k] += 1e-6;
    out[k] = -(wholeChainPotential(arm, stepped) - v0) / 1e-6;
    stepped[k] = q[k];
  }
  return out;
}

TEST(SensorConsistencyGravity, SteppingFromTheFramesBeforeEachJointGivesTheWholeChainsBits) {
  const model::ArmModel& arm = test::defaultArm();
  SensorConsistency sc(arm);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  Eigen::VectorXd theta0(arm.angles()), q(arm.angles()), path(arm.cables());
  Eigen::MatrixXd jac(arm.cables(), arm.angles());
  for (int trial = 0; trial < 20; ++trial) {
    for (int k = 0; k < arm.angles(); ++k) {
      theta0[k] = trial % 5 == 0 ? 0.0 : 0.1 * u(rng);
      q[k] = u(rng);
    }
    sc.computeGravityStretch(theta0, q);
    // The stretch as the monitor computes it from the torques (sensor_consistency.cpp).
    const Eigen::VectorXd rhs = wholeChainTorque(arm, q) - wholeChainTorque(arm, theta0);
    model::cablePathJacobian(arm, q, path, jac);
    Eigen::MatrixXd normal(arm.angles(), arm.angles());
    normal.noalias() = jac.transpose() * jac;
    Eigen::LDLT<Eigen::MatrixXd> ldlt(arm.angles());
    ldlt.compute(normal);
    const Eigen::VectorXd gradient = ldlt.solve(rhs);
    Eigen::VectorXd stretch(arm.cables());
    stretch.noalias() = jac * gradient;
    for (int j = 0; j < arm.cables(); ++j) {
      stretch[j] /= arm.cable_stiffness_N_m[j];
      ASSERT_EQ(sc.gravityStretch()[j], stretch[j]) << "trial " << trial << ", cable " << j;
    }
  }
}

}  // namespace
}  // namespace cdhm::control
