#pragma once
// The joint-angle controllers of the arm: the paper's puller-follower law (Eq. 9–11), the
// angle-only baseline (Fig. 7), and puller-follower with a reference trajectory, a compensated
// kinematic feedforward and feedback on the expected response (`puller-follower-ff`).
// The law with its signs: docs/control.md. Eigen + std only.

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/model/arm_model.h"

namespace cdhm::control {

/// A cable's role in the last cycle: puller (Δl_jθ ≥ 0, shortens) or follower (Δl_jθ < 0).
enum class CableRole : std::uint8_t { kPuller = 0, kFollower = 1 };

/// Why a cycle's command was limited (bit flags, per joint triple in `limitFlags()`).
enum LimitFlag : std::uint8_t { kLimitNone = 0, kLimitSpeed = 1, kLimitTravel = 2, kLimitSoftAngle = 4 };

/// One controller instance for one arm. Construct once; `update` is real-time safe: no allocation,
/// no locks, no exceptions once constructed (sizes are checked by the caller's contract).
/// The pretension's tension servo rate (1/s): 10/s on a tension read as it is (the simulated
/// arm's), slower behind a reading averaged over `tension_lag_s` (a CAN arm's, from the drives'
/// currents): 0.5 / lag, a damping ratio of 0.7 for the loop (at 10/s behind 0.2 s it cycled
/// between pulling in and paying out, never settling).
inline constexpr double kPretensionRatePerS = 10.0;
inline double pretensionRatePerS(double tension_lag_s) {
  return tension_lag_s > 0 ? std::min(kPretensionRatePerS, 0.5 / tension_lag_s) : kPretensionRatePerS;
}

class CableController {
 public:
  CableController(const model::ArmModel& model, const model::ControllerParams& params);

  /// Replaces the parameters (type, gains, dead zones, ε_d, speed limit) from the next cycle on.
  /// Switching to `puller-follower-ff` restarts its reference at the measured angles.
  void setParams(const model::ControllerParams& params);
  const model::ControllerParams& params() const { return m_params; }

  /// Latches the initial status: θ_0 = `angles_rad`, l_jm = 0 at the measured absolute motor
  /// positions `motor_m`; the command starts there. Call after pretension, before `update`.
  void latch(const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
             const Eigen::Ref<const Eigen::VectorXd>& motor_m);

  /// Restarts the command from the measured motor positions (after a hold or a fault), so that
  /// nothing jumps; keeps θ_0 and the latched motor zero. The reference of `puller-follower-ff`
  /// restarts at the angles measured in the next `update`.
  void resync(const Eigen::Ref<const Eigen::VectorXd>& motor_m);

  /// One control cycle of period `dt_s` with measured angles, desired angles (already within the
  /// soft limits) and measured absolute motor positions. Computes the new setpoints.
  /// @note real-time safe: no allocation, no blocking.
  void update(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
              const Eigen::Ref<const Eigen::VectorXd>& desired_rad,
              const Eigen::Ref<const Eigen::VectorXd>& motor_m);

  /// Pretension cycle (the initial status is not yet latched): the angle-only law (at k_θ, but at
  /// most 3/s) holds `desired_rad` while each joint's three cables move together, which changes
  /// their tension but not the joint's angle to first order (their moment arms sum to zero), until
  /// the triple's mean tension reaches `target_N`. Returns the largest |mean tension − target| over the joints, or
  /// the largest swing of a cable's tension about its average over the last 0.1 s if that is more
  /// (N): the initial status is to be latched with the arm at rest. Needs a provisional latch()
  /// first. @note real-time safe.
  double updatePretension(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                          const Eigen::Ref<const Eigen::VectorXd>& desired_rad,
                          const Eigen::Ref<const Eigen::VectorXd>& motor_m,
                          const Eigen::Ref<const Eigen::VectorXd>& tension_N, double target_N);
  /// The rate of the pretension's tension servo (1/s; pretensionRatePerS()).
  void setPretensionRate(double per_s) { m_pretension_rate_per_s = per_s; }
  double pretensionRate() const { return m_pretension_rate_per_s; }

  /// Absolute motor setpoints to send (m), valid after latch.
  const Eigen::VectorXd& setpoints() const { return m_setpoint; }
  /// l_jm since the initial status, measured (m).
  const Eigen::VectorXd& motorActuation() const { return m_lm; }
  /// ε_j of Eq. (9) from this cycle's measurements (m).
  const Eigen::VectorXd& elongations() const { return m_eps; }
  /// Δl_jθ of this cycle (m; positive: the cable must shorten). For `puller-follower-ff` it is the
  /// feedforward increment plus the feedback's driving length.
  const Eigen::VectorXd& drivingLengths() const { return m_dl_theta; }
  /// Δl_jm commanded this cycle, after the limits (m).
  const Eigen::VectorXd& increments() const { return m_dl_m; }
  const std::vector<CableRole>& roles() const { return m_roles; }
  /// Per joint: which limits scaled its three cables this cycle (LimitFlag bits).
  const std::vector<std::uint8_t>& limitFlags() const { return m_limits; }
  /// L_j(θ_0), the path lengths at the initial status (m).
  const Eigen::VectorXd& initialPaths() const { return m_path0; }
  bool latched() const { return m_latched; }
  /// The absolute motor positions latched as l_jm = 0 (m; zero before the first latch).
  const Eigen::VectorXd& motorZero() const { return m_motor_zero; }

  /// The number of values saveState() writes: every member that update(), latch(), resync() and
  /// updatePretension() change (not the parameters, not the model's constants).
  std::size_t stateSize() const;
  /// stateSize() for a controller of `model`, without one at hand.
  static std::size_t stateSize(const model::ArmModel& model);
  /// Writes the whole mutable state into `out` (stateSize() values; flags as 0/1, roles as 0/1),
  /// so that restoreState() on a controller of the same model makes it continue bit for bit as
  /// this one would (a recording's start, for its replay). @note real-time safe: no allocation.
  void saveState(std::span<double> out) const;
  /// The state saveState() wrote. False (and nothing changed) when `in` has not stateSize() values.
  bool restoreState(std::span<const double> in);

  /// `puller-follower-ff`: the reference θ_r the feedforward follows (rad), its rate (rad/s), the
  /// response the feedback expects to measure (θ_r through the servo lag, the sensor filter and
  /// one cycle), and the stretch ε_ff each cable needs at θ_r (m). Not updated by the other types.
  const Eigen::VectorXd& referenceAngles() const { return m_ref; }
  const Eigen::VectorXd& referenceRates() const { return m_ref_rate; }
  const Eigen::VectorXd& expectedAngles() const { return m_expected; }
  const Eigen::VectorXd& feedforwardStretch() const { return m_eps_ff; }

 private:
  // The steps of update(), in order (numbered as in the paper's Section III and docs/control.md).
  void angleTargets(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                    const Eigen::Ref<const Eigen::VectorXd>& desired_rad, bool ff);
  void drivingLengths(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad, bool ff);
  void motorIncrementsFf(double dt_s);
  void motorIncrementsPaper(double dt_s, bool angle_only);
  void limitAndCommand(double dt_s);
  /// `puller-follower-ff`: advances the expected response and the reference, and sets
  /// m_dl_ff (the feedforward increment of this cycle) and m_eps_ff.
  void updateReference(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                       const Eigen::Ref<const Eigen::VectorXd>& desired_rad);
  /// Calls `f` on every member of the mutable state, in the order of saveState() (Self is
  /// CableController or const CableController).
  template <typename Self, typename F>
  static void forEachState(Self& self, F&& f);
  /// max_j |(∂L_j/∂θ)(θ_r) · w|: the fastest cable's path rate for an angle rate w.
  double cableNorm(const Eigen::VectorXd& w);
  /// ε_ff and l_ff at the reference (m_jac must be the Jacobian at m_ref).
  void feedforwardAtReference();

  /// puller-follower-ff: below this path speed (m/s) a cable keeps the role it had.
  static constexpr double kRoleHoldSpeedMS = 1e-4;
  /// puller-follower-ff: the common-mode shift of a triple whose elongations span [eps_lo, eps_hi]:
  /// `wanted` (the follower objective) clamped to keep the triple inside ε_d ± ff_eps_band_m, or the
  /// centring shift where the span is wider than the band. The caller applies the T_min floor.
  double commonModeShift(double eps_hi, double eps_lo, double wanted) const;
  /// puller-follower-ff: the rate (rad/s) over which the friction feedforward changes sign.
  static constexpr double kFrictionRateRadS = 0.1;
  /// puller-follower-ff: averaging time (s) of the stretch measured beyond what was intended.
  static constexpr double kUnintendedTimeConstantS = 0.2;
  /// Pretension: time constant (s) of the average a cable's tension must have settled to.
  static constexpr double kTensionSettleTimeConstantS = 0.1;
  /// Pretension: the angle-only gain that holds the pose, at most (1/s).
  static constexpr double kPretensionAngleGainPerS = 3.0;
  double m_pretension_rate_per_s = kPretensionRatePerS;

  const model::ArmModel& m_arm;
  model::ControllerParams m_params;
  bool m_latched = false;
  Eigen::VectorXd m_motor_zero, m_path0, m_path, m_path_star;
  Eigen::VectorXd m_theta_star, m_lm, m_eps, m_dl_theta, m_dl_m, m_command, m_setpoint;
  std::vector<CableRole> m_roles;
  std::vector<std::uint8_t> m_limits;
  // Pretension: the last tensions seen and their average.
  bool m_tension_seen_valid = false, m_tension_avg_valid = false;
  Eigen::VectorXd m_tension_seen, m_tension_avg;
  // puller-follower-ff (all preallocated): the reference and the expected response...
  bool m_ref_valid = false;
  double m_move_accel = 0.0;  ///< the reference's acceleration for the present move (m/s² of cable)
  Eigen::VectorXd m_ref, m_ref_rate, m_ref_cmd, m_desired_prev, m_servo_state, m_expected, m_err_filtered;
  // ...the feedforward: T_0, J(θ_0)ᵀT_0, J(θ_r), ε_ff, l_ff and its increment, friction...
  Eigen::VectorXd m_tension0, m_gen0, m_gen, m_path_ref, m_eps_ff, m_l_ff, m_dl_ff, m_eps_unintended;
  Eigen::VectorXd m_stiff_inv, m_friction, m_friction_max;
  Eigen::MatrixXd m_jac, m_jac0;
  /// The θ_r that m_jac and m_path_ref are J(θ_r) and L(θ_r) of, while m_jac_current (a cache: not
  /// in the saved state, cleared where either is overwritten otherwise).
  Eigen::VectorXd m_jac_angles;
  bool m_jac_current = false;
  /// J_0 (J_0ᵀ J_0)⁻¹ at the straight arm: the least-norm tension change for a torque change.
  Eigen::MatrixXd m_tension_pinv;
  // ...and scratch.
  Eigen::VectorXd m_rate_des, m_err, m_step, m_dT, m_tmp_c;
};

}  // namespace cdhm::control
