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

// Ry(−b): positive b pitches x toward +z.
Eigen::Matrix3d rotYNeg(double b) {
  const double c = std::cos(b), s = std::sin(b);
  Eigen::Matrix3d R;
  R << c, 0, -s, 0, 1, 0, s, 0, c;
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

namespace {

// The rotations of one joint as plain row-major arrays, and the products the Jacobian of the path
// lengths needs, written out with the same arithmetic in the same order as Eigen's
// fixed-size ones, so that the results are the same bits: Eigen (3.4, SSE2) computes rows 0 and 1
// of a 3×3 product as packets, ((a0·b0 + a1·b1) + a2·b2), and row 2 by a scalar tree reduction,
// a0·b0 + (a1·b1 + a2·b2) (measured on random inputs: either other order differs in ~1/3 of the
// results); dot products and norms left to right. Inlined, and with each angle's cosine and sine
// computed once per joint: Eigen's 3×3 products were calls of their own there and a fifth of a
// `puller-follower-ff` update's time (docs/performance.md, "Where the time went"). The path lengths
// alone keep Eigen's expressions: written out like this they were slower (Eigen computes two rows
// at once with SSE2 there, and its calls are inlined).
using M3 = double[3][3];

inline double row01(const double a[3], double b0, double b1, double b2) { return a[0] * b0 + a[1] * b1 + a[2] * b2; }
inline double row2(const double a[3], double b0, double b1, double b2) { return a[0] * b0 + (a[1] * b1 + a[2] * b2); }

inline void product(const M3& A, const M3& B, M3& C) {
  for (int c = 0; c < 3; ++c) {
    C[0][c] = row01(A[0], B[0][c], B[1][c], B[2][c]);
    C[1][c] = row01(A[1], B[0][c], B[1][c], B[2][c]);
    C[2][c] = row2(A[2], B[0][c], B[1][c], B[2][c]);
  }
}

inline double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Rows 0 and 1 of a matrix as pairs per column (what Eigen's packets hold), row 2 as scalars: the
// product with a vector in Eigen's order, two rows at once (GCC/Clang vector extensions: each lane
// an ordinary IEEE operation, SSE2 on x86-64).
typedef double Pair __attribute__((vector_size(16)));
struct Columns {
  Pair top[3];
  double bottom[3];
  explicit Columns(const M3& A) {
    for (int k = 0; k < 3; ++k) {
      top[k] = Pair{A[0][k], A[1][k]};
      bottom[k] = A[2][k];
    }
  }
  void apply(const double x[3], double y[3]) const {
    const Pair t = top[0] * x[0] + top[1] * x[1] + top[2] * x[2];
    y[0] = t[0];
    y[1] = t[1];
    y[2] = bottom[0] * x[0] + (bottom[1] * x[1] + bottom[2] * x[2]);
  }
};

// J_i (and with `derivatives` ∂J_i/∂α, ∂J_i/∂β) of joint `joint` (1-based) at (a, b).
struct JointRotation {
  M3 J, dJ_da, dJ_db;
  JointRotation(int joint, double a, double b, bool derivatives) {
    const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
    const M3 Rz = {{ca, -sa, 0}, {sa, ca, 0}, {0, 0, 1}};
    const M3 Ry = {{cb, 0, -sb}, {0, 1, 0}, {sb, 0, cb}};  // Ry(−b)
    if (isOdd(joint)) product(Rz, Ry, J);
    else product(Ry, Rz, J);
    if (!derivatives) return;
    const M3 dRz = {{-sa, -ca, 0}, {ca, -sa, 0}, {0, 0, 0}};
    const M3 dRy = {{-sb, 0, -cb}, {0, 0, 0}, {cb, 0, -sb}};
    if (isOdd(joint)) {
      product(dRz, Ry, dJ_da);
      product(Rz, dRy, dJ_db);
    } else {
      product(Ry, dRz, dJ_da);
      product(dRy, Rz, dJ_db);
    }
  }
};

}  // namespace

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
  const double hx[3] = {h, 0.0, 0.0};
  length_m.setZero();
  jacobian.setZero();
  for (int i = 1; i <= n_joints; ++i) {
    // J and its partial derivatives for this joint's arrangement.
    const JointRotation rot(i, angles_rad[2 * (i - 1)], angles_rad[2 * (i - 1) + 1], true);
    const Columns J(rot.J), dJ_da(rot.dJ_da), dJ_db(rot.dJ_db);
    for (int j = 0; j < model.cables(); ++j) {
      if (model.cable_joint[j] < i) continue;
      const double d[3] = {model.hole_offset_m(0, j), model.hole_offset_m(1, j), model.hole_offset_m(2, j)};
      // w: the distal hole in the distal disk's frame, from the block; v = h·x̂ + J·w − d.
      const double w[3] = {hx[0] + d[0], hx[1] + d[1], hx[2] + d[2]};
      double Jw[3], v[3], dw_a[3], dw_b[3];
      J.apply(w, Jw);
      for (int r = 0; r < 3; ++r) v[r] = hx[r] + Jw[r] - d[r];
      const double l = std::sqrt(dot3(v, v));
      length_m[j] += l;
      // ∂|v|/∂q = v·(∂J/∂q · w) / |v|
      dJ_da.apply(w, dw_a);
      dJ_db.apply(w, dw_b);
      jacobian(j, 2 * (i - 1)) = dot3(v, dw_a) / l;
      jacobian(j, 2 * (i - 1) + 1) = dot3(v, dw_b) / l;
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
