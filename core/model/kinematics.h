#pragma once
// Kinematics of the arm: Eq. (1)–(8) of the paper with the convention of docs/kinematics.md.
// Angle vectors are [α1, β1, α2, β2, …] in rad (size 2N); cable vectors have one entry per cable
// (size 3N, 0-based j ↔ cable j+1). Every function checks sizes up front and throws
// std::invalid_argument on a mismatch; none allocates once its outputs have the right size.

#include <Eigen/Core>
#include <vector>

#include "core/model/arm_model.h"

namespace cdhm::model {

/// Orientation J_i of link i relative to link i−1 (odd i: Rz(α)·Ry(−β); even i: Ry(−β)·Rz(α)).
/// `joint` is 1-based.
Eigen::Matrix3d jointRotation(int joint, double alpha_rad, double beta_rad);

/// Length of cable `cable` (0-based) inside joint `joint` (1-based), Eq. (5):
/// l_ij = | h·x̂ + J_i·(h·x̂ + d_j) − d_j |.
double cableSegmentLength(const ArmModel& model, int joint, int cable, double alpha_rad,
                          double beta_rad);

/// Variable path length L_j(θ) of every cable, Eq. (6): the sum of l_ij over joints 1..J(j).
void cablePathLengths(const ArmModel& model, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                      Eigen::Ref<Eigen::VectorXd> length_m);

/// L_j(θ) and its Jacobian ∂L_j/∂θ (3N × 2N, analytic). A cable's row is zero beyond its anchor.
void cablePathJacobian(const ArmModel& model, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                       Eigen::Ref<Eigen::VectorXd> length_m, Eigen::Ref<Eigen::MatrixXd> jacobian);

/// Positions of every frame of the chain in the base frame B (Eq. 7–8), all in metres.
struct ArmPose {
  std::vector<Eigen::Vector3d> proximal_disk;  ///< P_i, i = 1..N (index i−1)
  std::vector<Eigen::Vector3d> joint_center;   ///< connection-block centres
  std::vector<Eigen::Vector3d> distal_disk;    ///< D_i
  std::vector<Eigen::Matrix3d> link_rotation;  ///< R_i, i = 0..N (index i)
  Eigen::Vector3d base_m = Eigen::Vector3d::Zero();  ///< the box front plate (f_b, 0, 0)
  Eigen::Vector3d tip_m = Eigen::Vector3d::Zero();   ///< P_{N+1} plus the end-effector offset

  /// Sizes the vectors for `joints` joints (call once; forwardKinematics then does not allocate).
  void resize(int joints);
};

/// Forward kinematics of the whole chain for feed f_b = `feed_m`.
void forwardKinematics(const ArmModel& model, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                       double feed_m, ArmPose& pose);

/// Elongation of Eq. (9): ε_j = l_jm − (L_j(θ_0) − L_j(θ)).
void elongations(const Eigen::Ref<const Eigen::VectorXd>& path_initial_m,
                 const Eigen::Ref<const Eigen::VectorXd>& path_m,
                 const Eigen::Ref<const Eigen::VectorXd>& motor_m, Eigen::Ref<Eigen::VectorXd> eps_m);

}  // namespace cdhm::model
