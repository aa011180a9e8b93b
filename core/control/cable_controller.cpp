#include "core/control/cable_controller.h"

#include <algorithm>
#include <cmath>

#include "core/model/kinematics.h"

namespace cdhm::control {

CableController::CableController(const model::ArmModel& model, const model::ControllerParams& params)
    : m_arm(model), m_params(params) {
  const int c = model.cables(), n = model.angles();
  for (Eigen::VectorXd* v : {&m_motor_zero, &m_path0, &m_path, &m_path_star, &m_path_desired,
                             &m_path_desired_prev, &m_path_prev, &m_lm, &m_eps, &m_dl_theta, &m_dl_m, &m_command,
                             &m_setpoint})
    v->setZero(c);
  m_theta_star.setZero(n);
  m_roles.assign(c, CableRole::kPuller);
  m_limits.assign(model.joints(), kLimitNone);
}

void CableController::setParams(const model::ControllerParams& params) { m_params = params; }

void CableController::latch(const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                            const Eigen::Ref<const Eigen::VectorXd>& motor_m) {
  model::cablePathLengths(m_arm, angles_rad, m_path0);
  m_motor_zero = motor_m;
  m_latched = true;
  m_have_previous_desired = false;
  resync(motor_m);
}

void CableController::resync(const Eigen::Ref<const Eigen::VectorXd>& motor_m) {
  m_command = motor_m - m_motor_zero;
  m_setpoint = motor_m;
  m_dl_m.setZero();
  m_have_previous_desired = false;
}

void CableController::update(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                             const Eigen::Ref<const Eigen::VectorXd>& desired_rad,
                             const Eigen::Ref<const Eigen::VectorXd>& motor_m) {
  const int n_joints = m_arm.joints();
  const model::ControllerParams& p = m_params;
  // 1. Dead-zoned angle errors; θ* = θ + e, kept inside the soft limits.
  for (int i = 0; i < n_joints; ++i) {
    for (int axis = 0; axis < 2; ++axis) {
      const int k = 2 * i + axis;
      const double dz = axis == 0 ? p.dead_zone_alpha_rad : p.dead_zone_beta_rad;
      double e = desired_rad[k] - angles_rad[k];
      if (std::abs(e) < dz) e = 0.0;
      m_theta_star[k] = std::clamp(angles_rad[k] + e, -p.soft_limit_rad, p.soft_limit_rad);
    }
  }
  // 2. Driving lengths over every joint each cable passes: Δl_jθ = k_θ·dt·(L_j(θ) − L_j(θ*)).
  model::cablePathLengths(m_arm, angles_rad, m_path);
  model::cablePathLengths(m_arm, m_theta_star, m_path_star);
  m_dl_theta = (p.k_theta_per_s * dt_s) * (m_path - m_path_star);
  if (p.type == model::ControllerType::kPullerFollowerFf) {
    // Feedforward: the path change that the desired motion itself asks for this cycle; damping:
    // k_d times the path change the joints' own motion made since the last cycle (the
    // proportional part of a PI law in motor position; the k_θ term is its integral part).
    model::cablePathLengths(m_arm, desired_rad, m_path_desired);
    if (m_have_previous_desired) {
      m_dl_theta += m_path_desired_prev - m_path_desired;
      m_dl_theta += p.k_damping * (m_path - m_path_prev);
    }
    m_path_desired_prev = m_path_desired;
    m_path_prev = m_path;
    m_have_previous_desired = true;
  }
  // 4. Elongations, Eq. (9): ε_j = l_jm − (L_j(θ_0) − L_j(θ)).
  m_lm = motor_m - m_motor_zero;
  m_eps = m_lm - (m_path0 - m_path);
  // 3 and 5. Roles and motor increments, Eq. (10)–(11).
  const bool angle_only = p.type == model::ControllerType::kAngleOnly;
  for (int j = 0; j < m_arm.cables(); ++j) {
    const double dl = m_dl_theta[j];
    if (dl >= 0.0) {
      m_roles[j] = CableRole::kPuller;
      m_dl_m[j] = dl;
    } else {
      m_roles[j] = CableRole::kFollower;
      // The follower pays out at least half of what the kinematics asks: it never becomes a puller.
      const double dl_e = angle_only ? 0.0 : std::min(p.k_eps_per_s * dt_s * (p.eps_desired_m - m_eps[j]), -0.5 * dl);
      m_dl_m[j] = dl + dl_e;
    }
  }
  // 6. Limits per joint triple, scaling its three cables together so their ratio is kept.
  const double step_max = p.max_speed_m_s * dt_s;
  const model::MotorParams& mp = m_arm.motors;
  for (int i = 0; i < n_joints; ++i) {
    double scale = 1.0;
    std::uint8_t flags = kLimitNone;
    for (int local = 0; local < 3; ++local) {
      const int j = m_arm.jointCable(i, local);
      const double a = std::abs(m_dl_m[j]);
      if (a > step_max) {
        scale = std::min(scale, step_max / a);
        flags |= kLimitSpeed;
      }
    }
    for (int local = 0; local < 3; ++local) {
      const int j = m_arm.jointCable(i, local);
      const double d = m_dl_m[j] * scale;
      // The largest fraction of this step that keeps the command inside the travel.
      if (m_command[j] + d > mp.travel_max_m && d > 0.0) {
        scale *= std::max(0.0, (mp.travel_max_m - m_command[j]) / d);
        flags |= kLimitTravel;
      } else if (m_command[j] + d < mp.travel_min_m && d < 0.0) {
        scale *= std::max(0.0, (mp.travel_min_m - m_command[j]) / d);
        flags |= kLimitTravel;
      }
    }
    m_limits[i] = flags;
    for (int local = 0; local < 3; ++local) {
      const int j = m_arm.jointCable(i, local);
      m_dl_m[j] *= scale;
      // 7. Command: l_jm ← l_jm + Δl_jm, clamped for the case of a command already outside travel.
      m_command[j] = std::clamp(m_command[j] + m_dl_m[j], mp.travel_min_m, mp.travel_max_m);
      m_setpoint[j] = m_motor_zero[j] + m_command[j];
    }
  }
}

double CableController::updatePretension(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                                         const Eigen::Ref<const Eigen::VectorXd>& desired_rad,
                                         const Eigen::Ref<const Eigen::VectorXd>& motor_m,
                                         const Eigen::Ref<const Eigen::VectorXd>& tension_N, double target_N) {
  const model::ControllerType type = m_params.type;
  m_params.type = model::ControllerType::kAngleOnly;
  update(dt_s, angles_rad, desired_rad, motor_m);
  m_params.type = type;
  // Common mode per triple: a tension servo at 10/s through the cables' stiffness, speed-limited.
  constexpr double kTensionRatePerS = 10.0;
  const double step_max = 0.5 * m_params.max_speed_m_s * dt_s;
  const model::MotorParams& mp = m_arm.motors;
  double worst = 0.0;
  for (int i = 0; i < m_arm.joints(); ++i) {
    double mean_t = 0.0, mean_k = 0.0;
    for (int local = 0; local < 3; ++local) {
      const int j = m_arm.jointCable(i, local);
      mean_t += tension_N[j] / 3.0;
      mean_k += m_arm.cable_stiffness_N_m[j] / 3.0;
    }
    worst = std::max(worst, std::abs(mean_t - target_N));
    const double common = std::clamp(kTensionRatePerS * dt_s * (target_N - mean_t) / mean_k, -step_max, step_max);
    for (int local = 0; local < 3; ++local) {
      const int j = m_arm.jointCable(i, local);
      m_command[j] = std::clamp(m_command[j] + common, mp.travel_min_m, mp.travel_max_m);
      m_dl_m[j] += common;
      m_setpoint[j] = m_motor_zero[j] + m_command[j];
    }
  }
  return worst;
}

}  // namespace cdhm::control
