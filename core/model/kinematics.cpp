#include "core/model/kinematics.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cdhm::model {
namespace {

Eigen::Matrix3d rotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

// d/da of rotZ(a).
Eigen::Matrix3d rotZDot(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << -s, -c, 0, c, -s, 0, 0, 0, 0;
  return R;
}

// Ry(−b): positive b pitches x toward +z.
Eigen::Matrix3d rotYNeg(double b) {
  const double c = std::cos(b), s = std::sin(b);
  Eigen::Matrix3d R;
  R << c, 0, -s, 0, 1, 0, s, 0, c;
  return R;
}

// d/db of rotYNeg(b).
Eigen::Matrix3d rotYNegDot(double b) {
  const double c = std::cos(b), s = std::sin(b);
  Eigen::Matrix3d R;
  R << -s, 0, -c, 0, 0, 0, c, 0, -s;
  return R;
}

bool isOdd(int joint) { return joint % 2 == 1; }

void checkAngles(const ArmModel& model, Eigen::Index n, const char* what) {
  if (n != model.angles())
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(model.angles()) +
                                " angles, got " + std::to_string(n));
}

void checkCables(const ArmModel& model, Eigen::Index n, const char* what) {
  if (n != model.cables())
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(model.cables()) +
                                " cables, got " + std::to_string(n));
}

}  // namespace

Eigen::Matrix3d jointRotation(int joint, double alpha_rad, double beta_rad) {
  return isOdd(joint) ? Eigen::Matrix3d(rotZ(alpha_rad) * rotYNeg(beta_rad))
                      : Eigen::Matrix3d(rotYNeg(beta_rad) * rotZ(alpha_rad));
}

double cableSegmentLength(const ArmModel& model, int joint, int cable, double alpha_rad,
                          double beta_rad) {
  const double h = model.geometry.disk_height_m;
  const Eigen::Vector3d hx(h, 0.0, 0.0);
  const Eigen::Vector3d d = model.hole_offset_m.col(cable);
  return (hx + jointRotation(joint, alpha_rad, beta_rad) * (hx + d) - d).norm();
}

void cablePathLengths(const ArmModel& model, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                      Eigen::Ref<Eigen::VectorXd> length_m) {
  checkAngles(model, angles_rad.size(), "cablePathLengths");
  checkCables(model, length_m.size(), "cablePathLengths");
  const int n_joints = model.joints();
  const double h = model.geometry.disk_height_m;
  const Eigen::Vector3d hx(h, 0.0, 0.0);
  length_m.setZero();
  for (int i = 1; i <= n_joints; ++i) {
    const Eigen::Matrix3d J = jointRotation(i, angles_rad[2 * (i - 1)], angles_rad[2 * (i - 1) + 1]);
    const Eigen::Vector3d Jhx = J * hx;
    // Every cable anchored at joint i or beyond passes joint i.
    for (int j = 0; j < model.cables(); ++j) {
      if (model.cable_joint[j] < i) continue;
      const Eigen::Vector3d d = model.hole_offset_m.col(j);
      length_m[j] += (hx + Jhx + J * d - d).norm();
    }
  }
}

void cablePathJacobian(const ArmModel& model, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                       Eigen::Ref<Eigen::VectorXd> length_m, Eigen::Ref<Eigen::MatrixXd> jacobian) {
  checkAngles(model, angles_rad.size(), "cablePathJacobian");
  checkCables(model, length_m.size(), "cablePathJacobian");
  if (jacobian.rows() != model.cables() || jacobian.cols() != model.angles())
    throw std::invalid_argument("cablePathJacobian: jacobian must be " +
                                std::to_string(model.cables()) + " x " +
                                std::to_string(model.angles()));
  const int n_joints = model.joints();
  const double h = model.geometry.disk_height_m;
  const Eigen::Vector3d hx(h, 0.0, 0.0);
  length_m.setZero();
  jacobian.setZero();
  for (int i = 1; i <= n_joints; ++i) {
    const double a = angles_rad[2 * (i - 1)], b = angles_rad[2 * (i - 1) + 1];
    // J and its partial derivatives for this joint's arrangement.
    Eigen::Matrix3d J, dJ_da, dJ_db;
    if (isOdd(i)) {
      J = rotZ(a) * rotYNeg(b);
      dJ_da = rotZDot(a) * rotYNeg(b);
      dJ_db = rotZ(a) * rotYNegDot(b);
    } else {
      J = rotYNeg(b) * rotZ(a);
      dJ_da = rotYNeg(b) * rotZDot(a);
      dJ_db = rotYNegDot(b) * rotZ(a);
    }
    for (int j = 0; j < model.cables(); ++j) {
      if (model.cable_joint[j] < i) continue;
      const Eigen::Vector3d d = model.hole_offset_m.col(j);
      const Eigen::Vector3d w = hx + d;  // the distal hole in the distal disk's frame, from the block
      const Eigen::Vector3d v = hx + J * w - d;
      const double l = v.norm();
      length_m[j] += l;
      // ∂|v|/∂q = v·(∂J/∂q · w) / |v|
      jacobian(j, 2 * (i - 1)) = v.dot(dJ_da * w) / l;
      jacobian(j, 2 * (i - 1) + 1) = v.dot(dJ_db * w) / l;
    }
  }
}

void ArmPose::resize(int joints) {
  proximal_disk.resize(joints);
  joint_center.resize(joints);
  distal_disk.resize(joints);
  link_rotation.resize(joints + 1);
}

void forwardKinematics(const ArmModel& model, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                       double feed_m, ArmPose& pose) {
  checkAngles(model, angles_rad.size(), "forwardKinematics");
  const int n_joints = model.joints();
  if (static_cast<int>(pose.joint_center.size()) != n_joints ||
      static_cast<int>(pose.link_rotation.size()) != n_joints + 1)
    pose.resize(n_joints);
  const Geometry& g = model.geometry;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  pose.base_m = Eigen::Vector3d(feed_m, 0.0, 0.0);
  pose.link_rotation[0].setIdentity();
  Eigen::Vector3d P = pose.base_m + g.base_tube_length_m * x;
  for (int i = 1; i <= n_joints; ++i) {
    const Eigen::Matrix3d& R_prev = pose.link_rotation[i - 1];
    const Eigen::Matrix3d R =
        R_prev * jointRotation(i, angles_rad[2 * (i - 1)], angles_rad[2 * (i - 1) + 1]);
    pose.link_rotation[i] = R;
    pose.proximal_disk[i - 1] = P;
    pose.joint_center[i - 1] = P + g.disk_height_m * (R_prev * x);
    pose.distal_disk[i - 1] = pose.joint_center[i - 1] + g.disk_height_m * (R * x);
    P = pose.distal_disk[i - 1] + g.tube_length_m * (R * x);
  }
  pose.tip_m = P + pose.link_rotation[n_joints] * g.end_effector_offset_m;
}

void elongations(const Eigen::Ref<const Eigen::VectorXd>& path_initial_m,
                 const Eigen::Ref<const Eigen::VectorXd>& path_m,
                 const Eigen::Ref<const Eigen::VectorXd>& motor_m, Eigen::Ref<Eigen::VectorXd> eps_m) {
  const Eigen::Index n = eps_m.size();
  if (path_initial_m.size() != n || path_m.size() != n || motor_m.size() != n)
    throw std::invalid_argument("elongations: all four vectors must have one entry per cable");
  eps_m = motor_m - (path_initial_m - path_m);
}

}  // namespace cdhm::model
