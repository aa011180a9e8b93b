#pragma once
// Whether an arm of the family can work at all, from its file alone (docs/arms.md): static
// figures of the model, each with the numbers a refusal names.
// - The chain's stability under its own pretension: the cables passing a joint press its links
//   together, and a bent joint shortens every cable passing it by a second-order amount, which
//   takes stiffness away (the tension's geometric stiffness Σ T_j ∂²L_j/∂θ²) from what the cables'
//   stretch gives (Jᵀ diag(k) J). Where the sum stops being positive definite the straight arm
//   buckles with the motors standing still: more cables through the proximal joints and shorter
//   links lower the pretension at which it does.
// - The tensions holding the straight arm horizontal against gravity (the largest gravity torque
//   on every joint: a bent arm's links are nearer the joints horizontally) about the pretension:
//   the pretension must keep the least of them taut and the largest below max_tension_N, and
//   their geometric stiffness enters the stability above.
// - The cable travel that one joint at its soft limits asks of a cable, the others straight.

#include <Eigen/Core>
#include <vector>

#include "core/model/arm_model.h"

namespace cdhm::model {

struct Feasibility {
  /// |τ| of gravity at joint 1, straight and horizontal.
  double gravity_torque_joint1_N_m = 0;
  /// The tensions holding the straight arm horizontal, about each triple's mean (the pretension
  /// step servoes each triple's mean to the pretension): the least and the largest, and their
  /// cables (0-based). A cable's tension there is the pretension plus its figure.
  Eigen::VectorXd gravity_tension_N;  ///< per cable (0-based); empty where unheld_joint > 0
  double gravity_least_N = 0;
  double gravity_largest_N = 0;
  int gravity_least_cable = 0;
  int gravity_largest_cable = 0;
  /// 1-based joint whose triple cannot make both of its torques (degenerate holes); 0 if none.
  int unheld_joint = 0;
  /// The pretension at which the straight arm holding itself horizontal (motors held) stops being
  /// stable; +∞ where it is stable up to kBucklingSearchLimit × max_tension_N, 0 where it is not
  /// stable at any.
  double critical_pretension_N = 0;
  int buckling_joint = 0;  ///< 1-based: the joint that moves most in the mode that gives way
  /// The largest path change |ΔL| of one cable with one joint at its soft limits (α, β, both),
  /// the others straight; and that cable (0-based) and joint (1-based).
  double travel_needed_m = 0;
  int travel_cable = 0;
  int travel_joint = 0;

  /// The least pretension that leaves every cable at `floor_N` or more holding the arm horizontal.
  double leastPretension(double floor_N) const { return floor_N - gravity_least_N; }
};

/// Where the search for the buckling pretension stops, in multiples of max_tension_N.
inline constexpr double kBucklingSearchLimit = 10.0;
/// The pretension must stay this far below the buckling one (a margin for the tensions' spread
/// while the arm moves: up to ±ff_eps_band and the gravity distribution around the pretension).
inline constexpr double kBucklingMargin = 1.2;

/// The figures above for a finalized model. Allocates; for load time, not the control loop.
Feasibility analyzeFeasibility(const ArmModel& model);

/// The reasons `model` cannot work (empty when it can): each names the field to change, the
/// figure it has and the one it would need.
std::vector<ModelError> checkFeasible(const ArmModel& model, const Feasibility& f);

}  // namespace cdhm::model
