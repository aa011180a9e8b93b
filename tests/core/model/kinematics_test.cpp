// Tests of core/model/kinematics: the checks of docs/kinematics.md, Eq. (4) of the paper, the
// symmetry of a joint's three cables, and the analytic Jacobian against finite differences.

#include "core/model/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tests/support/test_arm.h"

namespace cdhm::model {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using test::defaultArm;

Eigen::VectorXd randomAngles(const ArmModel& arm, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-arm.geometry.joint_limit_rad, arm.geometry.joint_limit_rad);
  Eigen::VectorXd q(arm.angles());
  for (int k = 0; k < arm.angles(); ++k) q[k] = u(rng);
  return q;
}

TEST(Kinematics, ZeroAnglesGiveTwoHEverywhere) {
  const ArmModel& arm = defaultArm();
  const double h = arm.geometry.disk_height_m;
  for (int i = 1; i <= arm.joints(); ++i)
    for (int j = 0; j < arm.cables(); ++j)
      EXPECT_NEAR(cableSegmentLength(arm, i, j, 0.0, 0.0), 2.0 * h, 1e-15) << "joint " << i << " cable " << j + 1;
  Eigen::VectorXd L(arm.cables());
  cablePathLengths(arm, Eigen::VectorXd::Zero(arm.angles()), L);
  for (int j = 0; j < arm.cables(); ++j) EXPECT_NEAR(L[j], 2.0 * h * arm.cable_joint[j], 1e-14);
}

TEST(Kinematics, ZeroAnglesTipAtTheEndOfTheStraightArm) {
  const ArmModel& arm = defaultArm();
  const Geometry& g = arm.geometry;
  ArmPose pose;
  const double feed = 0.3;
  forwardKinematics(arm, Eigen::VectorXd::Zero(arm.angles()), feed, pose);
  const Eigen::Vector3d expected(feed + g.base_tube_length_m + 12 * (2 * g.disk_height_m + g.tube_length_m), 0, 0);
  EXPECT_NEAR((pose.tip_m - expected).norm(), 0.0, 1e-12);
  // Overall length of the paper's arm: 1.8 m of links.
  EXPECT_NEAR(12 * g.linkPitch(), 1.8, 1e-12);
  // Joint centres are a pitch apart along x.
  for (int i = 0; i < 12; ++i)
    EXPECT_NEAR(pose.joint_center[i].x(), feed + g.base_tube_length_m + g.disk_height_m + i * g.linkPitch(), 1e-12);
}

TEST(Kinematics, Joint1AlphaStepMakesLocal1And3PullersAnd2Follower) {
  // Section V.A: α1 0→10°: cables #1 and #3 shorten (pullers), #2 lengthens (follower).
  const ArmModel& arm = defaultArm();
  const double l0 = 2.0 * arm.geometry.disk_height_m;
  const double l1 = cableSegmentLength(arm, 1, arm.jointCable(0, 0), 10 * kDeg, 0.0);
  const double l2 = cableSegmentLength(arm, 1, arm.jointCable(0, 1), 10 * kDeg, 0.0);
  const double l3 = cableSegmentLength(arm, 1, arm.jointCable(0, 2), 10 * kDeg, 0.0);
  EXPECT_LT(l1, l0);
  EXPECT_GT(l2, l0);
  EXPECT_LT(l3, l0);
  // β1 0→10° pitches toward +z: #1 (on top) shortens, #2 and #3 (below the yaw axis) lengthen.
  EXPECT_LT(cableSegmentLength(arm, 1, arm.jointCable(0, 0), 0.0, 10 * kDeg), l0);
  EXPECT_GT(cableSegmentLength(arm, 1, arm.jointCable(0, 1), 0.0, 10 * kDeg), l0);
  EXPECT_GT(cableSegmentLength(arm, 1, arm.jointCable(0, 2), 0.0, 10 * kDeg), l0);
}

TEST(Kinematics, OddJointsReproduceEquation4TermByTerm) {
  const ArmModel& arm = defaultArm();
  const double r = arm.geometry.hole_radius_m, h = arm.geometry.disk_height_m;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-30 * kDeg, 30 * kDeg);
  for (int trial = 0; trial < 200; ++trial) {
    const double a = u(rng), b = u(rng);
    const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
    for (int j = 0; j < arm.cables(); ++j) {
      const double phi = (j) * std::numbers::pi / 18.0;  // Table I: φ_j = (j−1)π/18, 1-based
      const double cp = std::cos(phi), sp = std::sin(phi);
      // Eq. (4), as printed:
      const Eigen::Vector3d p2(-r * ca * sb * cp + r * sa * sp + h * ca * cb + h,
                               -r * sa * sb * cp - r * ca * sp + h * sa * cb, r * cb * cp + h * sb);
      // Eq. (1): p_ij1 in {p,i}.
      const Eigen::Vector3d p1(0, -r * sp, r * cp);
      for (int joint : {1, 3, 5, 7, 9, 11}) {
        const Eigen::Vector3d hx(h, 0, 0);
        const Eigen::Vector3d d = arm.hole_offset_m.col(j);
        ASSERT_NEAR((d - p1).norm(), 0.0, 1e-15);
        const Eigen::Vector3d ours = hx + jointRotation(joint, a, b) * (hx + d);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(ours[k], p2[k], 1e-15) << "component " << k;
        EXPECT_NEAR(cableSegmentLength(arm, joint, j, a, b), (p2 - p1).norm(), 1e-15);
      }
    }
  }
}

TEST(Kinematics, EvenJointsApplyTheTurnedCross) {
  // Even joints: J = Ry(−β)·Rz(α); at pure α or pure β both arrangements agree, in between they differ.
  const Eigen::Matrix3d odd = jointRotation(1, 0.2, 0.3), even = jointRotation(2, 0.2, 0.3);
  EXPECT_GT((odd - even).norm(), 1e-3);
  EXPECT_NEAR((jointRotation(1, 0.2, 0.0) - jointRotation(2, 0.2, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((jointRotation(1, 0.0, 0.3) - jointRotation(2, 0.0, 0.3)).norm(), 0.0, 1e-15);
  // Even joint link direction: Ry(−β)Rz(α)x̂ = (cos α cos β, sin α, cos α sin β).
  const Eigen::Vector3d x = even.col(0);
  EXPECT_NEAR((x - Eigen::Vector3d(std::cos(0.2) * std::cos(0.3), std::sin(0.2), std::cos(0.2) * std::sin(0.3))).norm(), 0, 1e-15);
}

TEST(Kinematics, OddJointLinkDirection) {
  const ArmModel& arm = defaultArm();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(arm.angles());
  const double a = 12 * kDeg, b = -7 * kDeg;
  q[0] = a;
  q[1] = b;
  ArmPose pose;
  forwardKinematics(arm, q, 0.0, pose);
  const Eigen::Vector3d dir = (pose.proximal_disk[1] - pose.distal_disk[0]).normalized();
  EXPECT_NEAR((dir - Eigen::Vector3d(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b))).norm(), 0, 1e-12);
  // Positive α yaws toward +y, positive β pitches toward +z.
  q.setZero();
  q[0] = 10 * kDeg;
  forwardKinematics(arm, q, 0.0, pose);
  EXPECT_GT(pose.tip_m.y(), 0.1);
  q.setZero();
  q[1] = 10 * kDeg;
  forwardKinematics(arm, q, 0.0, pose);
  EXPECT_GT(pose.tip_m.z(), 0.1);
}

TEST(Kinematics, ThreeCablesOfAJointFollowThe120DegreePattern) {
  const ArmModel& arm = defaultArm();
  const double r = arm.geometry.hole_radius_m;
  Eigen::VectorXd L(arm.cables());
  Eigen::MatrixXd Jac(arm.cables(), arm.angles());
  cablePathJacobian(arm, Eigen::VectorXd::Zero(arm.angles()), L, Jac);
  for (int i = 0; i < arm.joints(); ++i) {
    double sum_a = 0, sum_b = 0;
    for (int local = 0; local < 3; ++local) {
      const int j = arm.jointCable(i, local);
      const double phi = arm.hole_angle_rad[j];
      // First order: Δl = r·(α sin φ − β cos φ), the pattern of three holes 120° apart.
      EXPECT_NEAR(Jac(j, 2 * i), r * std::sin(phi), 1e-15);
      EXPECT_NEAR(Jac(j, 2 * i + 1), -r * std::cos(phi), 1e-15);
      EXPECT_NEAR(phi - arm.hole_angle_rad[arm.jointCable(i, 0)], local * 2.0 * std::numbers::pi / 3.0, 1e-12);
      sum_a += Jac(j, 2 * i);
      sum_b += Jac(j, 2 * i + 1);
    }
    EXPECT_NEAR(sum_a, 0.0, 1e-15);
    EXPECT_NEAR(sum_b, 0.0, 1e-15);
  }
  // Exact mirror symmetry: with α = 0, the cables at φ and 2π − φ (#2 and #3 of joint 1) are equal.
  for (double b : {-25.0, -5.0, 3.0, 20.0}) {
    EXPECT_NEAR(cableSegmentLength(arm, 1, arm.jointCable(0, 1), 0.0, b * kDeg),
                cableSegmentLength(arm, 1, arm.jointCable(0, 2), 0.0, b * kDeg), 1e-15);
  }
  // The sum of the three lengths changes only at second order.
  const double eps = 1e-3;
  double sum = 0;
  for (int local = 0; local < 3; ++local) sum += cableSegmentLength(arm, 1, arm.jointCable(0, local), eps, -eps);
  EXPECT_LT(std::abs(sum - 6.0 * arm.geometry.disk_height_m), 10 * eps * eps * arm.geometry.disk_height_m);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  const ArmModel& arm = defaultArm();
  std::mt19937 rng(7);
  Eigen::VectorXd L(arm.cables()), Lp(arm.cables()), Lm(arm.cables()), L2(arm.cables());
  Eigen::MatrixXd Jac(arm.cables(), arm.angles());
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = randomAngles(arm, rng);
    cablePathJacobian(arm, q, L, Jac);
    cablePathLengths(arm, q, L2);
    EXPECT_NEAR((L - L2).norm(), 0.0, 1e-15);
    const double step = 1e-6;
    for (int k = 0; k < arm.angles(); ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += step;
      qm[k] -= step;
      cablePathLengths(arm, qp, Lp);
      cablePathLengths(arm, qm, Lm);
      const Eigen::VectorXd fd = (Lp - Lm) / (2 * step);
      EXPECT_NEAR((fd - Jac.col(k)).cwiseAbs().maxCoeff(), 0.0, 1e-9) << "angle " << k;
    }
    // A cable does not depend on joints beyond its anchor.
    for (int j = 0; j < arm.cables(); ++j)
      for (int i = arm.cable_joint[j]; i < arm.joints(); ++i) {
        EXPECT_EQ(Jac(j, 2 * i), 0.0);
        EXPECT_EQ(Jac(j, 2 * i + 1), 0.0);
      }
  }
}

// cablePathLengths and cablePathJacobian write their 3×3 products out (kinematics.cpp) so that they
// give the bits of the Eigen expressions they replaced: every shipped experiment's telemetry stays
// byte for byte what it was (scripts/same-results.sh). The expressions, as they were, against them.
TEST(Kinematics, WrittenOutProductsGiveTheBitsOfTheEigenExpressions) {
  const ArmModel& arm = defaultArm();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Eigen::VectorXd q(arm.angles()), L(arm.cables()), LJ(arm.cables());
  Eigen::MatrixXd J(arm.cables(), arm.angles());
  const Eigen::Vector3d hx(arm.geometry.disk_height_m, 0.0, 0.0);
  long compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    for (int k = 0; k < q.size(); ++k) q[k] = trial % 4 == 0 ? 0.0 : u(rng);
    cablePathLengths(arm, q, L);
    cablePathJacobian(arm, q, LJ, J);
    Eigen::VectorXd L_ref = Eigen::VectorXd::Zero(arm.cables()), LJ_ref = L_ref;
    Eigen::MatrixXd J_ref = Eigen::MatrixXd::Zero(arm.cables(), arm.angles());
    for (int i = 1; i <= arm.joints(); ++i) {
      const double a = q[2 * (i - 1)], b = q[2 * (i - 1) + 1];
      Eigen::Matrix3d Rz, dRz, Ry, dRy;
      Rz << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
      dRz << -std::sin(a), -std::cos(a), 0, std::cos(a), -std::sin(a), 0, 0, 0, 0;
      Ry << std::cos(b), 0, -std::sin(b), 0, 1, 0, std::sin(b), 0, std::cos(b);
      dRy << -std::sin(b), 0, -std::cos(b), 0, 0, 0, std::cos(b), 0, -std::sin(b);
      const bool odd = i % 2 == 1;
      const Eigen::Matrix3d R = odd ? Eigen::Matrix3d(Rz * Ry) : Eigen::Matrix3d(Ry * Rz);
      const Eigen::Matrix3d dR_da = odd ? Eigen::Matrix3d(dRz * Ry) : Eigen::Matrix3d(Ry * dRz);
      const Eigen::Matrix3d dR_db = odd ? Eigen::Matrix3d(Rz * dRy) : Eigen::Matrix3d(dRy * Rz);
      const Eigen::Vector3d Rhx = R * hx;
      for (int j = 0; j < arm.cables(); ++j) {
        if (arm.cable_joint[j] < i) continue;
        const Eigen::Vector3d d = arm.hole_offset_m.col(j);
        L_ref[j] += (hx + Rhx + R * d - d).norm();
        const Eigen::Vector3d w = hx + d;
        const Eigen::Vector3d v = hx + R * w - d;
        const double l = v.norm();
        LJ_ref[j] += l;
        J_ref(j, 2 * (i - 1)) = v.dot(dR_da * w) / l;
        J_ref(j, 2 * (i - 1) + 1) = v.dot(dR_db * w) / l;
      }
    }
    for (int j = 0; j < arm.cables(); ++j) {
      ASSERT_EQ(L[j], L_ref[j]) << "trial " << trial << ", cable " << j;
      ASSERT_EQ(LJ[j], LJ_ref[j]) << "trial " << trial << ", cable " << j;
      for (int k = 0; k < arm.angles(); ++k) ASSERT_EQ(J(j, k), J_ref(j, k)) << "trial " << trial << ", cable " << j << ", angle " << k;
      compared += 2 + arm.angles();
    }
  }
  EXPECT_EQ(compared, 200L * arm.cables() * (2 + arm.angles()));
}

TEST(Kinematics, PathLengthsAreSumsOfSegments) {
  const ArmModel& arm = defaultArm();
  std::mt19937 rng(11);
  const Eigen::VectorXd q = randomAngles(arm, rng);
  Eigen::VectorXd L(arm.cables());
  cablePathLengths(arm, q, L);
  for (int j = 0; j < arm.cables(); ++j) {
    double sum = 0;
    for (int i = 1; i <= arm.cable_joint[j]; ++i) sum += cableSegmentLength(arm, i, j, q[2 * (i - 1)], q[2 * (i - 1) + 1]);
    EXPECT_NEAR(L[j], sum, 1e-15);
  }
}

TEST(Kinematics, ElongationIsMotorActuationMinusPathShortening) {
  Eigen::VectorXd L0(3), L(3), lm(3), eps(3);
  L0 << 0.03, 0.03, 0.03;
  L << 0.029, 0.031, 0.03;
  lm << 0.001, -0.0005, 0.0002;
  elongations(L0, L, lm, eps);
  EXPECT_NEAR(eps[0], 0.0, 1e-15);      // pulled in exactly the shortening
  EXPECT_NEAR(eps[1], 0.0005, 1e-15);   // lengthened path, paid out less: stretched
  EXPECT_NEAR(eps[2], 0.0002, 1e-15);
}

TEST(Kinematics, SizeMismatchesAreRefused) {
  const ArmModel& arm = defaultArm();
  Eigen::VectorXd L(arm.cables());
  EXPECT_THROW(cablePathLengths(arm, Eigen::VectorXd::Zero(5), L), std::invalid_argument);
  Eigen::VectorXd short_out(3);
  EXPECT_THROW(cablePathLengths(arm, Eigen::VectorXd::Zero(arm.angles()), short_out), std::invalid_argument);
}

}  // namespace
}  // namespace cdhm::model
