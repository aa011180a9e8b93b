#pragma once
// The tip's Jacobians (docs/kinematics.md's convention), analytic: how the tip's position and the
// distal link's direction move with every joint angle and the feed, from a pose of
// forwardKinematics. Each universal joint turns the distal chain about two axes through its
// centre c_i:
//   odd i  (J_i = Rz(α)·Ry(−β)): ω_α = R_{i−1}·ẑ,  ω_β = −R_i·ŷ
//   even i (J_i = Ry(−β)·Rz(α)): ω_α = R_i·ẑ,      ω_β = −R_{i−1}·ŷ
// so ∂p_tip/∂θ = ω × (p_tip − c_i) and ∂d/∂θ = ω × d for the distal direction d = R_N·x̂; the feed
// moves everything along x̂. Checked against finite differences in tests/core/model.

#include <Eigen/Core>

#include "core/model/arm_model.h"
#include "core/model/kinematics.h"

namespace cdhm::model {

/// The tip's position Jacobian (3 × (2N + 1): columns [α1, β1, …, αN, βN, feed]) and the distal
/// direction's (3 × 2N), both in the base frame, at `pose` (forwardKinematics of the same model).
/// Sizes are checked (std::invalid_argument). @note real-time safe: no allocation.
void tipJacobians(const ArmModel& model, const ArmPose& pose, Eigen::Ref<Eigen::MatrixXd> position,
                  Eigen::Ref<Eigen::MatrixXd> direction);

}  // namespace cdhm::model
