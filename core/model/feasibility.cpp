#include "core/model/feasibility.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "core/model/kinematics.h"

namespace cdhm::model {
namespace {

constexpr double kEarthGravity = 9.80665;  // m/s²: the arm file describes an arm on Earth
constexpr double kDiffStep = 1e-6;         // rad, central differences of the analytic Jacobian

struct Straight {
  Eigen::VectorXd zero;
  Eigen::VectorXd length;
  Eigen::MatrixXd jacobian;  // 3N × 2N at θ = 0
};

Straight straight(const ArmModel& m) {
  Straight s{Eigen::VectorXd::Zero(m.angles()), Eigen::VectorXd(m.cables()), Eigen::MatrixXd(m.cables(), m.angles())};
  cablePathJacobian(m, s.zero, s.length, s.jacobian);
  return s;
}

// Σ_j T_j ∂²L_j/∂θ² (the tensions' geometric stiffness), by central differences of the analytic
// Jacobian: column k is (J(θ + h e_k) − J(θ − h e_k))ᵀ T / 2h. Linear in T.
Eigen::MatrixXd geometricStiffness(const ArmModel& m, const Eigen::VectorXd& tension_N) {
  const int n = m.angles();
  Eigen::MatrixXd G(n, n);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), length(m.cables());
  Eigen::MatrixXd plus(m.cables(), n), minus(m.cables(), n);
  for (int k = 0; k < n; ++k) {
    q[k] = kDiffStep;
    cablePathJacobian(m, q, length, plus);
    q[k] = -kDiffStep;
    cablePathJacobian(m, q, length, minus);
    q[k] = 0.0;
    G.col(k) = (plus - minus).transpose() * tension_N / (2.0 * kDiffStep);
  }
  return 0.5 * (G + G.transpose());
}

bool positiveDefinite(const Eigen::MatrixXd& K) {
  Eigen::LLT<Eigen::MatrixXd> llt(K);
  return llt.info() == Eigen::Success;
}

// The pretension p at which K(p) = Jᵀ diag(k) J + G(T_gravity) + p·G(1) stops being positive
// definite: the straight arm holding itself horizontal, each triple's mean tension p.
void buckling(const ArmModel& m, const Straight& s, const Eigen::VectorXd& gravity_N, Feasibility& f) {
  const Eigen::VectorXd k = Eigen::Map<const Eigen::VectorXd>(m.cable_stiffness_N_m.data(), m.cables());
  const Eigen::MatrixXd base = s.jacobian.transpose() * k.asDiagonal() * s.jacobian + geometricStiffness(m, gravity_N);
  const Eigen::MatrixXd G = geometricStiffness(m, Eigen::VectorXd::Ones(m.cables()));
  const double limit = kBucklingSearchLimit * m.cable.max_tension_N;
  double lo = 0.0, hi = limit;
  if (!positiveDefinite(base)) {
    hi = 0.0;  // not held on every axis even without pretension
  } else if (positiveDefinite(base + limit * G)) {
    f.critical_pretension_N = std::numeric_limits<double>::infinity();
    return;
  } else {
    for (int it = 0; it < 60 && hi - lo > 1e-3; ++it) {  // bisection to 1 mN
      const double mid = 0.5 * (lo + hi);
      (positiveDefinite(base + mid * G) ? lo : hi) = mid;
    }
  }
  f.critical_pretension_N = hi;
  // The mode that gives way: the least eigenvalue's vector, the joint it moves most.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(base + hi * G);
  const Eigen::VectorXd v = eig.eigenvectors().col(0);
  double best = -1.0;
  for (int i = 0; i < m.joints(); ++i) {
    const double share = v[2 * i] * v[2 * i] + v[2 * i + 1] * v[2 * i + 1];
    if (share > best) {
      best = share;
      f.buckling_joint = i + 1;
    }
  }
}

// The potential energy of the links in gravity: each link's mass at its joint centre plus half a
// pitch along its axis (as core/sim's bodies and SensorConsistency place it).
double potential(const ArmModel& m, const Eigen::VectorXd& q, ArmPose& pose) {
  forwardKinematics(m, q, 0.0, pose);
  const double half = 0.5 * m.geometry.linkPitch();
  double z = 0.0;
  for (int i = 1; i <= m.joints(); ++i)
    z += pose.joint_center[static_cast<std::size_t>(i - 1)].z() + half * pose.link_rotation[static_cast<std::size_t>(i)](2, 0);
  return m.links.mass_kg * kEarthGravity * z;
}

// The tensions that hold the straight arm horizontal, about each triple's mean (what the
// pretension step servoes to its target): −Jᵀ T + τ_g = 0. Joint i's two rows involve the cables
// anchored at i or beyond: from the distal joint in, each joint's own triple is the unknown, the
// rest known; of the triple's solutions p + c·n (n spans its null space: on the straight arm the
// triple's common mode, which moves no joint) the one whose mean is zero. False where a joint's
// triple cannot make both of its torques.
bool gravityTensions(const ArmModel& m, const Straight& s, Feasibility& f, Eigen::VectorXd& T) {
  const int n = m.angles();
  ArmPose pose;
  pose.resize(m.joints());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), tau(n);
  for (int k = 0; k < n; ++k) {  // τ_g = −∂V/∂θ
    q[k] = 1e-5;
    const double up = potential(m, q, pose);
    q[k] = -1e-5;
    const double down = potential(m, q, pose);
    q[k] = 0.0;
    tau[k] = -(up - down) / 2e-5;
  }
  f.gravity_torque_joint1_N_m = tau.head(2).norm();
  T = Eigen::VectorXd::Zero(m.cables());
  for (int i = m.joints(); i >= 1; --i) {
    const int c0 = 2 * (i - 1);
    Eigen::Matrix<double, 2, 3> A;
    Eigen::Vector2d b = tau.segment<2>(c0);
    for (int j = 0; j < m.cables(); ++j)
      if (m.cable_joint[static_cast<std::size_t>(j)] > i) b -= s.jacobian.row(j).segment<2>(c0).transpose() * T[j];
    int triple[3];
    for (int local = 0; local < 3; ++local) {
      triple[local] = m.jointCable(i - 1, local);
      A.col(local) = s.jacobian.row(triple[local]).segment<2>(c0).transpose();
    }
    const Eigen::Vector3d null = Eigen::Vector3d(A.row(0)).cross(Eigen::Vector3d(A.row(1)));
    if (!(null.norm() > 1e-12) || !(std::abs(null.sum()) > 1e-9 * null.norm())) {
      f.unheld_joint = i;
      return false;
    }
    const Eigen::Vector3d p = A.transpose() * (A * A.transpose()).ldlt().solve(b);
    const Eigen::Vector3d t = p - (p.sum() / null.sum()) * null;
    for (int local = 0; local < 3; ++local) T[triple[local]] = t[local];
  }
  return true;
}

void travel(const ArmModel& m, const Straight& s, Feasibility& f) {
  const double lim = m.controller.soft_limit_rad;
  const double dirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.angles()), length(m.cables());
  for (int i = 0; i < m.joints(); ++i) {
    for (const auto& d : dirs) {
      q[2 * i] = d[0] * lim;
      q[2 * i + 1] = d[1] * lim;
      cablePathLengths(m, q, length);
      Eigen::Index j = 0;
      const double change = (length - s.length).cwiseAbs().maxCoeff(&j);
      if (change > f.travel_needed_m) {
        f.travel_needed_m = change;
        f.travel_cable = static_cast<int>(j);
        f.travel_joint = i + 1;
      }
    }
    q[2 * i] = q[2 * i + 1] = 0.0;
  }
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

Feasibility analyzeFeasibility(const ArmModel& model) {
  Feasibility f;
  const Straight s = straight(model);
  Eigen::VectorXd gravity_N;
  if (gravityTensions(model, s, f, gravity_N)) {
    Eigen::Index lo = 0, hi = 0;
    f.gravity_least_N = gravity_N.minCoeff(&lo);
    f.gravity_largest_N = gravity_N.maxCoeff(&hi);
    f.gravity_least_cable = static_cast<int>(lo);
    f.gravity_largest_cable = static_cast<int>(hi);
    buckling(model, s, gravity_N, f);
    f.gravity_tension_N = gravity_N;
  }
  travel(model, s, f);
  return f;
}

std::vector<ModelError> checkFeasible(const ArmModel& m, const Feasibility& f) {
  std::vector<ModelError> errors;
  const double p = m.cable.pretension_N, floor = m.controller.ff_min_tension_N;
  auto cable = [&](int j) {
    return "cable " + std::to_string(j + 1) + " (joint " + std::to_string(m.cable_joint[static_cast<std::size_t>(j)]) + "'s)";
  };
  if (f.unheld_joint > 0) {
    errors.push_back({"geometry", "joint " + std::to_string(f.unheld_joint) +
                                      "'s three cables cannot make both of its torques (their holes are in a line)"});
    return errors;
  }
  const std::string holding = "the arm holding itself straight and horizontal (" +
                              fixed(f.gravity_torque_joint1_N_m, 1) + " N m of gravity on joint 1)";
  const double least = f.leastPretension(floor);
  if (p * kBucklingMargin > f.critical_pretension_N) {
    const std::string why =
        f.critical_pretension_N > 0.0
            ? "buckles at " + fixed(f.critical_pretension_N, 1) + " N of pretension (joint " + std::to_string(f.buckling_joint) +
                  " gives way first); at most " + fixed(f.critical_pretension_N / kBucklingMargin, 1) +
                  " N keeps the margin of " + fixed(kBucklingMargin, 1)
            : "is not stable at any pretension";
    errors.push_back({"cables.pretension_N",
                      fixed(p, 1) + " N is too much: with the motors held, " + holding + " " + why +
                          (least * kBucklingMargin > f.critical_pretension_N
                               ? ", and keeping every cable taut takes " + fixed(least, 1) +
                                     " N: no pretension works (a lighter arm, longer links, fewer joints or stiffer cables)"
                               : " (longer links, fewer joints or stiffer cables raise it)")});
  }
  if (p < least)
    errors.push_back({"cables.pretension_N", fixed(p, 1) + " N is too little: " + holding + " leaves " +
                                                 cable(f.gravity_least_cable) + " at " + fixed(p + f.gravity_least_N, 1) +
                                                 " N, below controller.ff_min_tension_N " + fixed(floor, 1) +
                                                 " N; it takes at least " + fixed(least, 1) + " N"});
  if (p + f.gravity_largest_N > m.cable.max_tension_N)
    errors.push_back({"cables.max_tension_N", holding + " at " + fixed(p, 0) + " N of pretension takes " +
                                                  fixed(p + f.gravity_largest_N, 0) + " N on " +
                                                  cable(f.gravity_largest_cable) + ", above " +
                                                  fixed(m.cable.max_tension_N, 0) + " N"});
  const double reach = std::min(-m.motors.travel_min_m, m.motors.travel_max_m);
  if (f.travel_needed_m > reach) {
    errors.push_back({"motors.travel_m",
                      "joint " + std::to_string(f.travel_joint) + " at its " +
                          fixed(m.controller.soft_limit_rad * 180.0 / 3.14159265358979323846, 0) +
                          " deg soft limits changes cable " + std::to_string(f.travel_cable + 1) + "'s path by " +
                          fixed(1e3 * f.travel_needed_m, 1) + " mm, beyond the motors' +-" + fixed(1e3 * reach, 1) +
                          " mm (lower controller.soft_limit_deg or give the motors more travel)"});
  }
  return errors;
}

}  // namespace cdhm::model
