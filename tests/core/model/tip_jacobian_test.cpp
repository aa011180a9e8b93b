// The tip's analytic Jacobians (core/model/tip_jacobian) against central finite differences of the
// model's own forward kinematics, at random configurations within the soft limits.

#include "core/model/tip_jacobian.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/test_arm.h"

namespace cdhm::model {
namespace {

TEST(TipJacobian, AgreesWithFiniteDifferencesOfTheForwardKinematics) {
  const ArmModel& arm = test::defaultArm();
  const int n = arm.angles();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ArmPose pose, plus, minus;
  Eigen::MatrixXd Jp(3, n + 1), Jd(3, n);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(n);
    for (int k = 0; k < n; ++k) q[k] = u(rng) * arm.controller.soft_limit_rad;
    const double feed = 0.5 + 0.4 * u(rng);
    forwardKinematics(arm, q, feed, pose);
    tipJacobians(arm, pose, Jp, Jd);
    const double h = 1e-6;
    for (int k = 0; k <= n; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      double fp = feed, fm = feed;
      if (k < n) {
        qp[k] += h;
        qm[k] -= h;
      } else {
        fp += h;
        fm -= h;
      }
      forwardKinematics(arm, qp, fp, plus);
      forwardKinematics(arm, qm, fm, minus);
      const Eigen::Vector3d dp = (plus.tip_m - minus.tip_m) / (2 * h);
      EXPECT_LT((dp - Jp.col(k)).norm(), 1e-7) << "trial " << trial << " column " << k;
      if (k < n) {
        const Eigen::Vector3d dd = (plus.link_rotation.back().col(0) - minus.link_rotation.back().col(0)) / (2 * h);
        EXPECT_LT((dd - Jd.col(k)).norm(), 1e-7) << "trial " << trial << " column " << k;
      }
    }
  }
}

TEST(TipJacobian, RefusesMatricesOfTheWrongSize) {
  const ArmModel& arm = test::defaultArm();
  ArmPose pose;
  forwardKinematics(arm, Eigen::VectorXd::Zero(arm.angles()), 0.0, pose);
  Eigen::MatrixXd Jp(3, arm.angles()), Jd(3, arm.angles());
  EXPECT_THROW(tipJacobians(arm, pose, Jp, Jd), std::invalid_argument);
}

}  // namespace
}  // namespace cdhm::model
