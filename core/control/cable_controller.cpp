#include "core/control/cable_controller.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "core/model/kinematics.h"

namespace cdhm::control {

CableController::CableController(const model::ArmModel& model, const model::ControllerParams& params)
    : m_arm(model), m_params(params) {
  const int c = model.cables(), n = model.angles();
  for (Eigen::VectorXd* v : {&m_motor_zero, &m_path0, &m_path, &m_path_star, &m_lm, &m_eps, &m_dl_theta, &m_dl_m,
                             &m_command, &m_setpoint, &m_path_ref, &m_eps_ff, &m_l_ff, &m_dl_ff, &m_dT, &m_tmp_c,
                             &m_stiff_inv, &m_tension_seen, &m_tension_avg, &m_eps_unintended})
    v->setZero(c);
  for (Eigen::VectorXd* v : {&m_theta_star, &m_ref, &m_ref_rate, &m_ref_cmd, &m_desired_prev, &m_servo_state,
                             &m_expected, &m_err_filtered, &m_friction, &m_gen0, &m_gen, &m_rate_des, &m_err, &m_step,
                             &m_jac_angles})
    v->setZero(n);
  m_jac.setZero(c, n);
  m_friction_max.setZero(model.joints());
  m_jac0.setZero(c, n);
  for (int j = 0; j < c; ++j) m_stiff_inv[j] = 1.0 / model.cable_stiffness_N_m[j];
  m_tension0.setConstant(c, model.cable.pretension_N);
  // The least-norm tension change ΔT with J_0ᵀ ΔT = b is ΔT = J_0 (J_0ᵀ J_0)⁻¹ b; it changes no
  // triple's mean tension (the common mode of a triple is the null space of Jᵀ). Computed once at
  // the straight arm: the arm's angles change J by a few per cent, and the right-hand sides are
  // already first-order small.
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  model::cablePathJacobian(model, zero, m_path_ref, m_jac0);
  const Eigen::MatrixXd jtj = m_jac0.transpose() * m_jac0;
  m_tension_pinv = m_jac0 * jtj.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  m_roles.assign(c, CableRole::kPuller);
  m_limits.assign(model.joints(), kLimitNone);
}

template <typename Self, typename F>
void CableController::forEachState(Self& s, F&& f) {
  // Flags and scalars, then every vector and matrix that a cycle writes, then roles and limits.
  // Not here: the parameters (they come with the commands) and the model's constants
  // (m_stiff_inv, m_tension_pinv), which the constructor computes the same way every time.
  f(s.m_latched);
  f(s.m_tension_seen_valid);
  f(s.m_tension_avg_valid);
  f(s.m_ref_valid);
  f(s.m_move_accel);
  for (auto* v : {&s.m_motor_zero, &s.m_path0, &s.m_path, &s.m_path_star, &s.m_theta_star, &s.m_lm, &s.m_eps,
                  &s.m_dl_theta, &s.m_dl_m, &s.m_command, &s.m_setpoint, &s.m_tension_seen, &s.m_tension_avg,
                  &s.m_ref, &s.m_ref_rate, &s.m_ref_cmd, &s.m_desired_prev, &s.m_servo_state, &s.m_expected,
                  &s.m_err_filtered, &s.m_tension0, &s.m_gen0, &s.m_gen, &s.m_path_ref, &s.m_eps_ff, &s.m_l_ff,
                  &s.m_dl_ff, &s.m_eps_unintended, &s.m_friction, &s.m_friction_max, &s.m_rate_des, &s.m_err,
                  &s.m_step, &s.m_dT, &s.m_tmp_c})
    f(*v);
  f(s.m_jac);
  f(s.m_jac0);
  f(s.m_roles);
  f(s.m_limits);
}

std::size_t CableController::stateSize() const {
  std::size_t n = 0;
  forEachState(*this, [&n](const auto& m) {
    using T = std::decay_t<decltype(m)>;
    if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, double>) n += 1;
    else n += static_cast<std::size_t>(m.size());
  });
  return n;
}

std::size_t CableController::stateSize(const model::ArmModel& model) {
  return CableController(model, model.controller).stateSize();
}

void CableController::saveState(std::span<double> out) const {
  if (out.size() != stateSize()) return;
  std::size_t k = 0;
  forEachState(*this, [&](const auto& m) {
    using T = std::decay_t<decltype(m)>;
    if constexpr (std::is_same_v<T, bool>) {
      out[k++] = m ? 1.0 : 0.0;
    } else if constexpr (std::is_same_v<T, double>) {
      out[k++] = m;
    } else if constexpr (std::is_same_v<T, Eigen::VectorXd> || std::is_same_v<T, Eigen::MatrixXd>) {
      for (Eigen::Index i = 0; i < m.size(); ++i) out[k++] = m.data()[i];
    } else {
      for (const auto& e : m) out[k++] = static_cast<double>(e);
    }
  });
}

bool CableController::restoreState(std::span<const double> in) {
  if (in.size() != stateSize()) return false;
  m_jac_current = false;  // m_jac and m_path_ref come from `in`
  std::size_t k = 0;
  forEachState(*this, [&](auto& m) {
    using T = std::decay_t<decltype(m)>;
    if constexpr (std::is_same_v<T, bool>) {
      m = in[k++] != 0.0;
    } else if constexpr (std::is_same_v<T, double>) {
      m = in[k++];
    } else if constexpr (std::is_same_v<T, Eigen::VectorXd> || std::is_same_v<T, Eigen::MatrixXd>) {
      for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = in[k++];
    } else {
      for (auto& e : m) e = static_cast<typename T::value_type>(static_cast<int>(in[k++]));
    }
  });
  return true;
}

void CableController::setParams(const model::ControllerParams& params) {
  if (params.type != m_params.type) m_ref_valid = false;
  m_params = params;
}

void CableController::latch(const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                            const Eigen::Ref<const Eigen::VectorXd>& motor_m) {
  model::cablePathLengths(m_arm, angles_rad, m_path0);
  m_tension_avg_valid = false;
  // The generalized torque of the pretension at θ_0, J(θ_0)ᵀ·T_0: the balance the feedforward keeps.
  model::cablePathJacobian(m_arm, angles_rad, m_path_ref, m_jac0);
  m_jac_current = false;  // m_path_ref is L(θ_0) now
  // T_0: the tensions measured in the last pretension cycle (they carry gravity, so they are not
  // equal), else (no pretension, or an arm that reports no plausible tensions) the nominal one.
  const bool plausible = m_tension_seen_valid && m_tension_seen.allFinite() &&
                         m_tension_seen.mean() > 0.5 * m_arm.cable.pretension_N;
  if (plausible) m_tension0 = m_tension_seen;
  else m_tension0.setConstant(m_arm.cable.pretension_N);
  m_gen0.noalias() = m_jac0.transpose() * m_tension0;
  double load = 0.0;
  for (int i = m_arm.joints() - 1; i >= 0; --i) {
    for (int local = 0; local < 3; ++local) load += m_tension0[m_arm.jointCable(i, local)];
    const double mu_r = m_arm.links.pin_friction_coefficient * m_arm.links.pin_radius_m;
    m_friction_max[i] = m_arm.links.joint_friction_N_m + mu_r * load;
  }
  m_motor_zero = motor_m;
  m_latched = true;
  resync(motor_m);
}

void CableController::resync(const Eigen::Ref<const Eigen::VectorXd>& motor_m) {
  m_command = motor_m - m_motor_zero;
  m_setpoint = motor_m;
  m_dl_m.setZero();
  m_ref_valid = false;
}

double CableController::cableNorm(const Eigen::VectorXd& w) {
  // J·0 is 0 to the bit (up to the sign of a zero, which |·| drops): a rate or error that is exactly
  // zero (holding, arrived) costs no product.
  if ((w.array() == 0.0).all()) return 0.0;
  m_tmp_c.noalias() = m_jac * w;
  return m_tmp_c.cwiseAbs().maxCoeff();
}

void CableController::feedforwardAtReference() {
  // Dry friction of the cross pins opposes the reference's motion: −f_i·tanh(θ̇_r/ω_s), with
  // f_i = (joint friction + μ·r_pin·ΣT over the cables passing joint i)·ff_friction.
  for (int k = 0; k < m_arm.angles(); ++k)
    m_friction[k] = -m_params.ff_friction * m_friction_max[k / 2] * std::tanh(m_ref_rate[k] / kFrictionRateRadS);
  // Torque balance at θ_r with the tensions T_0 + K·ε_ff: J(θ_r)ᵀ(T_0 + K ε_ff) = J(θ_0)ᵀ T_0.
  // Without ε_ff the change of J under the pretension, (J(θ_r) − J(θ_0))ᵀ T_0, is the negative
  // geometric stiffness (−T·h/2 per joint and cable) that makes the arm overshoot its kinematics.
  // Two passes: the second balances what the first one's common mode adds at θ_r.
  m_eps_ff.setZero();
  for (int pass = 0; pass < 2; ++pass) {
    m_dT = m_tension0 + m_eps_ff.cwiseQuotient(m_stiff_inv);  // the tensions intended so far
    m_gen.noalias() = m_jac.transpose() * m_dT;
    m_err = m_gen0 - m_gen + m_friction;  // scratch: the torque the extra stretch must still supply
    m_dT.noalias() = m_tension_pinv * m_err;
    m_eps_ff += m_dT.cwiseProduct(m_stiff_inv);
    // That least-norm stretch leaves every triple's mean tension at T_0. Its common mode, which
    // changes no torque at the straight arm, puts the triple's tightest cable (the follower that
    // holds the bend) at ε_d, as the paper's follower objective asks, as far as that keeps every
    // cable of the triple within ε_d ± ff_eps_band_m (commonModeShift), and never takes a cable
    // below T_min by Hooke's law, T_j ≈ T_0j + k_j·(ε_ff,j + the stretch measured beyond what the
    // feedforward intended). At 10° on joint 1 the balance needs ≈ 80 N between the follower and the
    // inside cable, so the T_min bound binds there and the follower stays ≈ +1.1 mm.
    for (int i = 0; i < m_arm.joints(); ++i) {
      double tightest = -1e300, loosest = 1e300, floor = -1e300;
      for (int local = 0; local < 3; ++local) {
        const int j = m_arm.jointCable(i, local);
        tightest = std::max(tightest, m_eps_ff[j]);
        loosest = std::min(loosest, m_eps_ff[j]);
        floor = std::max(floor, (m_params.ff_min_tension_N - m_tension0[j]) * m_stiff_inv[j] - m_eps_unintended[j] -
                                    m_eps_ff[j]);
      }
      const double shift = std::max(commonModeShift(tightest, loosest, m_params.eps_desired_m - tightest), floor);
      for (int local = 0; local < 3; ++local) m_eps_ff[m_arm.jointCable(i, local)] += shift;
    }
  }
  // The motor actuation that puts the arm at θ_r: the rigid kinematics plus that stretch.
  m_l_ff = m_path0 - m_path_ref + m_eps_ff;
}

void CableController::updateReference(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                                      const Eigen::Ref<const Eigen::VectorXd>& desired_rad) {
  const model::ControllerParams& p = m_params;
  const int n = m_arm.angles();
  if (!m_ref_valid) {
    // Start at rest where the arm is.
    for (int k = 0; k < n; ++k) m_ref[k] = std::clamp(angles_rad[k], -p.soft_limit_rad, p.soft_limit_rad);
    m_ref_rate.setZero();
    m_move_accel = std::min(p.ref_speed_m_s, 0.9 * p.max_speed_m_s) / p.ref_accel_time_s;
    m_ref_cmd = m_ref;
    m_servo_state = m_ref;
    m_expected = m_ref;
    m_desired_prev = m_ref;  // a target away from the arm is a step to it
    model::cablePathJacobian(m_arm, m_ref, m_path_ref, m_jac);
    m_jac_angles = m_ref;
    m_jac_current = true;
    m_eps_unintended.setZero();
    m_err_filtered.setZero();
    feedforwardAtReference();
    m_eps_unintended = m_eps - m_eps_ff;
    feedforwardAtReference();
    m_ref_valid = true;
  }
  // The measured stretch the feedforward did not intend (gravity, the feedback's corrections),
  // averaged over kUnintendedTimeConstantS: it enters the tension estimate of the T_min bound.
  m_eps_unintended += (1.0 - std::exp(-dt_s / kUnintendedTimeConstantS)) * (m_eps - m_eps_ff - m_eps_unintended);
  // Expected measurement now: the reference commanded last cycle through the position servo's lag
  // and the sensor's filter (both first order, stepped at ≤ 1 ms), so the feedback does not wind
  // up on the lag the feedforward's own motion must have.
  {
    const int sub = std::max(1, static_cast<int>(std::ceil(dt_s / 1e-3 - 1e-9)));
    const double h = dt_s / sub;
    const double a_servo = 1.0 - std::exp(-h / std::max(m_arm.motors.servo_time_constant_s, 1e-6));
    const double a_sensor = 1.0 - std::exp(-h * 2.0 * std::numbers::pi * m_arm.sensors.filter_cutoff_hz);
    for (int s = 0; s < sub; ++s) {
      m_servo_state += a_servo * (m_ref_cmd - m_servo_state);
      m_expected += a_sensor * (m_servo_state - m_expected);
    }
  }
  // Reference: a time-optimal profile toward θ_d with the fastest cable's path speed ≤ v_r, plus the
  // desired motion's own rate when that is within v_r (a step has none). It accelerates and brakes
  // over T_a, one period of the arm's first bending mode, so neither phase leaves the arm swinging:
  // at a = v_r/T_a, or for a move too short to reach v_r at a = distance/T_a² (a triangle of 2·T_a).
  // The reference keeps a tenth of the commanded speed limit free for the feedback.
  const double v = std::min(p.ref_speed_m_s, 0.9 * p.max_speed_m_s), t_a = p.ref_accel_time_s;
  m_rate_des = (desired_rad - m_desired_prev) / dt_s;
  m_desired_prev = desired_rad;
  const double v_des = cableNorm(m_rate_des);
  const bool jump = v_des > 2.0 * v;
  if (jump) m_rate_des.setZero();  // a new target, not a motion to follow
  else if (v_des > v) m_rate_des *= v / v_des;
  m_err = desired_rad - m_ref;
  const double dist = cableNorm(m_err);
  if (jump && cableNorm(m_ref_rate) < 1e-12) m_move_accel = std::min(v / t_a, std::max(dist, 1e-9) / (t_a * t_a));
  else if (jump || v_des > 0.0 || m_move_accel <= 0.0) m_move_accel = v / t_a;
  const double a = m_move_accel;
  m_step = m_rate_des;  // the rate the reference should have now
  if (dist > 0.0) {
    // The speed from which a constant deceleration a stops exactly at the target in whole cycles.
    const double brake = a * dt_s * (std::sqrt(0.25 + 2.0 * dist / (a * dt_s * dt_s)) - 0.5);
    const double speed = std::min({v, brake, dist / dt_s});
    m_step += (speed / dist) * m_err;
  }
  m_step -= m_ref_rate;  // the change of rate wanted, limited to a·dt
  const double dv = cableNorm(m_step);
  if (dv > a * dt_s) m_step *= a * dt_s / dv;
  m_ref_rate += m_step;
  const double speed = cableNorm(m_ref_rate);
  if (speed > v) m_ref_rate *= v / speed;
  m_ref += dt_s * m_ref_rate;
  m_err = desired_rad - m_ref;
  m_step = m_rate_des - m_ref_rate;  // scratch
  if (cableNorm(m_err) < 1e-9 && cableNorm(m_step) < a * dt_s) {
    m_ref = desired_rad;  // arrived: no residue from rounding
    m_ref_rate = m_rate_des;
  }
  for (int k = 0; k < n; ++k) m_ref[k] = std::clamp(m_ref[k], -p.soft_limit_rad, p.soft_limit_rad);
  m_ref_cmd = m_ref;
  // Feedforward increment: the change of the actuation that holds the arm at θ_r.
  m_dl_ff = m_l_ff;
  // J(θ_r) and L(θ_r) are functions of θ_r alone: while the reference holds still (the arm holding,
  // or arrived) they are the last cycle's, to the bit.
  if (!m_jac_current || m_jac_angles != m_ref) {
    model::cablePathJacobian(m_arm, m_ref, m_path_ref, m_jac);
    m_jac_angles = m_ref;
    m_jac_current = true;
  }
  feedforwardAtReference();
  m_dl_ff = m_l_ff - m_dl_ff;
}

double CableController::commonModeShift(double eps_hi, double eps_lo, double wanted) const {
  // The shifts that keep the triple within ε_d ± band; where its range is wider than the band, the
  // one that centres it (the smallest largest |ε − ε_d| the torque balance allows).
  const double band = m_params.ff_eps_band_m;
  const double lower = m_params.eps_desired_m - band - eps_lo;
  const double upper = m_params.eps_desired_m + band - eps_hi;
  if (band <= 0.0) return wanted;
  if (lower > upper) return m_params.eps_desired_m - 0.5 * (eps_hi + eps_lo);
  return std::clamp(wanted, lower, upper);
}

void CableController::update(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                             const Eigen::Ref<const Eigen::VectorXd>& desired_rad,
                             const Eigen::Ref<const Eigen::VectorXd>& motor_m) {
  const model::ControllerParams& p = m_params;
  const bool ff = p.type == model::ControllerType::kPullerFollowerFf;
  // 4. Elongations, Eq. (9): ε_j = l_jm − (L_j(θ_0) − L_j(θ)).
  model::cablePathLengths(m_arm, angles_rad, m_path);
  m_lm = motor_m - m_motor_zero;
  m_eps = m_lm - (m_path0 - m_path);
  // puller-follower-ff: the feedback acts on the error from the response expected of the reference.
  if (ff) updateReference(dt_s, angles_rad, desired_rad);
  angleTargets(dt_s, angles_rad, desired_rad, ff);
  drivingLengths(dt_s, angles_rad, ff);
  // 3 and 5. Roles and motor increments, Eq. (10)–(11).
  if (ff) motorIncrementsFf(dt_s);
  else motorIncrementsPaper(dt_s, p.type == model::ControllerType::kAngleOnly);
  limitAndCommand(dt_s);
}

void CableController::angleTargets(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                                   const Eigen::Ref<const Eigen::VectorXd>& desired_rad, bool ff) {
  const model::ControllerParams& p = m_params;
  const double a_fb = p.fb_filter_time_s > 0.0 ? 1.0 - std::exp(-dt_s / p.fb_filter_time_s) : 1.0;
  // 1. Dead-zoned angle errors; θ* = θ + e, kept inside the soft limits.
  for (int i = 0; i < m_arm.joints(); ++i) {
    for (int axis = 0; axis < 2; ++axis) {
      const int k = 2 * i + axis;
      const double dz = axis == 0 ? p.dead_zone_alpha_rad : p.dead_zone_beta_rad;
      double e = desired_rad[k] - angles_rad[k];
      if (ff) {
        // The error from the expected response, low-passed below the arm's first bending mode
        // (≈ 3.5 Hz): what is left there is the ringing of the motion, not a static error to integrate.
        m_err_filtered[k] += a_fb * (m_expected[k] - angles_rad[k] - m_err_filtered[k]);
        e = m_err_filtered[k];
      }
      if (std::abs(e) < dz) e = 0.0;
      m_theta_star[k] = std::clamp(angles_rad[k] + e, -p.soft_limit_rad, p.soft_limit_rad);
    }
  }
}

void CableController::drivingLengths(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad, bool ff) {
  const model::ControllerParams& p = m_params;
  // 2. Driving lengths over every joint each cable passes: Δl_jθ = k_θ·dt·(L_j(θ) − L_j(θ*)).
  if (!ff) {
    model::cablePathLengths(m_arm, m_theta_star, m_path_star);
    m_dl_theta = (p.k_theta_per_s * dt_s) * (m_path - m_path_star);
  } else {
    // puller-follower-ff: the feedback's errors are small (the feedforward makes the motion), so
    // L(θ) − L(θ*) is taken to first order through the Jacobian at the reference, coupling and all;
    // plus the feedforward of the reference's motion.
    m_err = m_theta_star - angles_rad;
    m_dl_theta.noalias() = (-p.k_theta_per_s * dt_s) * (m_jac * m_err);
    m_dl_theta += m_dl_ff;
  }
}

void CableController::motorIncrementsFf(double dt_s) {
  const model::ControllerParams& p = m_params;
  // puller-follower-ff: pullers and followers take their driving lengths. Each triple's
  // elongation is regulated in its common mode, the one motion of its three cables that changes
  // their tension but not the joint's torque (so this loop cannot fight the angle loop). The
  // differences between the three elongations are the torque balance's (a joint held against the
  // geometric stiffness or gravity needs a tighter follower and a looser puller); the common mode
  // takes the followers' mean ε to ε_d, as the paper asks, as far as that keeps every cable of the
  // triple within ε_d ± ff_eps_band_m (commonModeShift), and never takes a cable below T_min by
  // Hooke's law. While a follower pays out it still pays out at least half of what the kinematics
  // asks (Eq. 11). At rest the regulation goes on with the roles the motion left: regulating only
  // while a follower moves, as the paper's law does, left joint 6's follower at −1.4 mm after the
  // six-joint sequence.
  for (int i = 0; i < m_arm.joints(); ++i) {
    double floor = -1e300, bound = 1e300, follower_eps = 0.0;
    double eps_lo = 1e300, eps_hi = -1e300;
    int followers = 0;
    for (int local = 0; local < 3; ++local) {
      const int j = m_arm.jointCable(i, local);
      const double dl = m_dl_theta[j];
      // A cable keeps its role while its driving length is below kRoleHoldSpeedMS·dt either way,
      // so a role changes with the motion, not with the feedback's small corrections at rest.
      if (dl > kRoleHoldSpeedMS * dt_s) m_roles[j] = CableRole::kPuller;
      else if (dl < -kRoleHoldSpeedMS * dt_s) m_roles[j] = CableRole::kFollower;
      floor = std::max(floor, (p.ff_min_tension_N - m_tension0[j]) * m_stiff_inv[j] - m_eps[j]);
      eps_lo = std::min(eps_lo, m_eps[j]);
      eps_hi = std::max(eps_hi, m_eps[j]);
      if (m_roles[j] == CableRole::kFollower) {
        follower_eps += m_eps[j];
        ++followers;
        if (dl < 0.0) bound = std::min(bound, -0.5 * dl);
      }
    }
    const double wanted = followers ? p.eps_desired_m - follower_eps / followers
                                    : p.eps_desired_m - 0.5 * (eps_lo + eps_hi);
    const double error = std::max(commonModeShift(eps_hi, eps_lo, wanted), floor);
    const double common = std::min(p.k_eps_per_s * dt_s * error, bound);
    for (int local = 0; local < 3; ++local) {
      const int j = m_arm.jointCable(i, local);
      m_dl_m[j] = m_dl_theta[j] + common;
    }
  }
}

void CableController::motorIncrementsPaper(double dt_s, bool angle_only) {
  const model::ControllerParams& p = m_params;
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
}

void CableController::limitAndCommand(double dt_s) {
  const model::ControllerParams& p = m_params;
  // 6. Limits per joint triple, scaling its three cables together so their ratio is kept.
  const double step_max = p.max_speed_m_s * dt_s;
  const model::MotorParams& mp = m_arm.motors;
  for (int i = 0; i < m_arm.joints(); ++i) {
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
  m_tension_seen = tension_N;
  m_tension_seen_valid = true;
  // The initial status must be latched at rest: while the arm still swings (it is released under
  // gravity at the start), a cable's tension moves about its recent average, and that swing counts
  // as an error too. Otherwise ε = 0 would be an instant of the swing, and the settled arm would
  // show elongations of ±0.5 mm before anything has moved.
  if (!m_tension_avg_valid) m_tension_avg = tension_N;
  m_tension_avg_valid = true;
  m_tension_avg += (1.0 - std::exp(-dt_s / kTensionSettleTimeConstantS)) * (tension_N - m_tension_avg);
  const double swing = (tension_N - m_tension_avg).cwiseAbs().maxCoeff();
  // The angle-only law holds the pose meanwhile, at no more than kPretensionAngleGainPerS: a gain
  // that makes the running law oscillate would keep the tensions from ever settling.
  const model::ControllerType type = m_params.type;
  const double k_theta = m_params.k_theta_per_s;
  m_params.type = model::ControllerType::kAngleOnly;
  m_params.k_theta_per_s = std::min(k_theta, kPretensionAngleGainPerS);
  update(dt_s, angles_rad, desired_rad, motor_m);
  m_params.type = type;
  m_params.k_theta_per_s = k_theta;
  // Common mode per triple: a tension servo through the cables' stiffness, speed-limited.
  const double kTensionRatePerS = m_pretension_rate_per_s;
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
    worst = std::max({worst, std::abs(mean_t - target_N), swing});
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
