#pragma once
// The joint-angle controllers of the arm: the paper's puller-follower law (Eq. 9–11), the
// angle-only baseline (Fig. 7), and puller-follower with feedforward of the desired motion.
// The law with its signs: docs/control.md. Eigen + std only.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/model/arm_model.h"

namespace cdhm::control {

/// A cable's role in the last cycle: puller (Δl_jθ ≥ 0, shortens) or follower (Δl_jθ < 0).
enum class CableRole : std::uint8_t { kPuller = 0, kFollower = 1 };

/// Why a cycle's command was limited (bit flags, per joint triple in `limitFlags()`).
enum LimitFlag : std::uint8_t { kLimitNone = 0, kLimitSpeed = 1, kLimitTravel = 2, kLimitSoftAngle = 4 };

/// One controller instance for one arm. Construct once; `update` is real-time safe: no allocation,
/// no locks, no exceptions once constructed (sizes are checked by the caller's contract).
class CableController {
 public:
  CableController(const model::ArmModel& model, const model::ControllerParams& params);

  /// Replaces the parameters (type, gains, dead zones, ε_d, speed limit) from the next cycle on.
  void setParams(const model::ControllerParams& params);
  const model::ControllerParams& params() const { return m_params; }

  /// Latches the initial status: θ_0 = `angles_rad`, l_jm = 0 at the measured absolute motor
  /// positions `motor_m`; the command starts there. Call after pretension, before `update`.
  void latch(const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
             const Eigen::Ref<const Eigen::VectorXd>& motor_m);

  /// Restarts the command from the measured motor positions (after a hold or a fault), so that
  /// nothing jumps; keeps θ_0 and the latched motor zero.
  void resync(const Eigen::Ref<const Eigen::VectorXd>& motor_m);

  /// One control cycle of period `dt_s` with measured angles, desired angles (already within the
  /// soft limits) and measured absolute motor positions. Computes the new setpoints.
  /// @note real-time safe: no allocation, no blocking.
  void update(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
              const Eigen::Ref<const Eigen::VectorXd>& desired_rad,
              const Eigen::Ref<const Eigen::VectorXd>& motor_m);

  /// Pretension cycle (the initial status is not yet latched): the angle-only law holds
  /// `desired_rad` while each joint's three cables move together, which changes their tension but
  /// not the joint's angle to first order (their moment arms sum to zero), until the triple's mean
  /// tension reaches `target_N`. Returns the largest |mean tension − target| over the joints (N).
  /// Needs a provisional latch() first. @note real-time safe.
  double updatePretension(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                          const Eigen::Ref<const Eigen::VectorXd>& desired_rad,
                          const Eigen::Ref<const Eigen::VectorXd>& motor_m,
                          const Eigen::Ref<const Eigen::VectorXd>& tension_N, double target_N);

  /// Absolute motor setpoints to send (m), valid after latch.
  const Eigen::VectorXd& setpoints() const { return m_setpoint; }
  /// l_jm since the initial status, measured (m).
  const Eigen::VectorXd& motorActuation() const { return m_lm; }
  /// ε_j of Eq. (9) from this cycle's measurements (m).
  const Eigen::VectorXd& elongations() const { return m_eps; }
  /// Δl_jθ of this cycle (m; positive: the cable must shorten).
  const Eigen::VectorXd& drivingLengths() const { return m_dl_theta; }
  /// Δl_jm commanded this cycle, after the limits (m).
  const Eigen::VectorXd& increments() const { return m_dl_m; }
  const std::vector<CableRole>& roles() const { return m_roles; }
  /// Per joint: which limits scaled its three cables this cycle (LimitFlag bits).
  const std::vector<std::uint8_t>& limitFlags() const { return m_limits; }
  /// L_j(θ_0), the path lengths at the initial status (m).
  const Eigen::VectorXd& initialPaths() const { return m_path0; }
  bool latched() const { return m_latched; }

 private:
  const model::ArmModel& m_arm;
  model::ControllerParams m_params;
  bool m_latched = false;
  bool m_have_previous_desired = false;
  Eigen::VectorXd m_motor_zero, m_path0, m_path, m_path_star, m_path_desired, m_path_desired_prev, m_path_prev;
  Eigen::VectorXd m_theta_star, m_lm, m_eps, m_dl_theta, m_dl_m, m_command, m_setpoint;
  std::vector<CableRole> m_roles;
  std::vector<std::uint8_t> m_limits;
};

}  // namespace cdhm::control
