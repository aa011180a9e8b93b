#include "core/observer/observer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/env/arm_body.h"
#include "core/env/clearance.h"
#include "core/env/environment.h"

namespace cdhm::observer {
namespace {
constexpr double kStandardGravity = 9.80665;  // m/s² (the real arm's; sensor_consistency.cpp's too)
}  // namespace

const char* eventKindName(ObserverEvent::Kind kind) {
  switch (kind) {
    case ObserverEvent::Kind::kContact: return "contact";
    case ObserverEvent::Kind::kCableBreak: return "break";
    case ObserverEvent::Kind::kCableSlip: return "slip";
    case ObserverEvent::Kind::kOverTension: return "over_tension";
    case ObserverEvent::Kind::kSensor: return "sensor";
  }
  return "?";
}

Observer::Observer(const model::ArmModel& arm, const model::ObserverParams& params, const ObserverTuning& tuning)
    : m_arm(arm), m_params(params), m_tuning(tuning), m_ldlt(arm.angles()), m_llt(arm.angles()) {
  const int n = arm.angles(), c = arm.cables(), N = arm.joints();
  m_est.angles_rad.setZero(n);
  m_est.tension_N.setZero(c);
  m_est.ext_torque_Nm.setZero(n);
  m_est.residual_Nm.setZero(n);
  m_est.friction_Nm.setZero(n);
  m_theta0.setZero(n);
  m_avg.setZero(n);
  // One count of the sensors' noise, in rad, through the calibration's mean gain.
  double gain = 0;
  for (const model::SensorCalibration& cal : arm.sensors.calibration) gain += std::abs(cal.gain_counts_per_deg);
  gain = arm.sensors.calibration.empty() ? 50.0 : gain / static_cast<double>(arm.sensors.calibration.size());
  m_sensor_noise_rad = std::max(1.0, arm.sensors.noise_counts) / gain * 3.14159265358979323846 / 180.0;
  m_motor0.setZero(c);
  m_tension0.setZero(c);
  m_path0.setZero(c);
  m_slip_N.setZero(c);
  m_broken.assign(static_cast<std::size_t>(c), false);
  m_over_reported.assign(static_cast<std::size_t>(c), false);
  m_motor_prev.setZero(c);
  m_dmotor.setZero(c);
  m_dtheta.setZero(n);
  m_rates.setZero(n);
  m_rate_angle.setZero(n);
  m_kj.setZero(c, n);
  m_normal.setZero(n, n);
  m_pose.resize(N);
  m_clear_pose.resize(N);
  m_path.setZero(c);
  m_gravity.setZero(n);
  m_cable_torque.setZero(n);
  m_jac.setZero(c, n);
  m_axis.setZero(3, n);
  m_origin.setZero(3, n);
  m_com.setZero(3, N);
  m_momentum.setZero(n);
  m_momentum0.setZero(n);
  m_integral.setZero(n);
  m_r.setZero(n);
  m_r_prev.setZero(n);
  m_r_now.setZero(n);
  m_excess.setZero(n);
  m_sigma.setZero(n, n);
  m_cj2.setZero(n, 2);
  m_wj.setZero(n, c);
  m_ws.setZero(n, n);
  m_e.setZero(n);
  m_cj.setZero(n, 3);
  m_cj_ends.setZero(n, 4 * N);
  m_inertia.setZero(n, n);
  m_jv.setZero(3, n);
  m_jw.setZero(3, n);
}

Observer::~Observer() = default;

void Observer::setEnvironment(std::shared_ptr<const env::Environment> environment) {
  m_env = std::move(environment);
  m_clearance.reset();
  if (m_env && !m_env->solids.empty()) {
    m_clearance = std::make_unique<env::Clearance>(*m_env, m_arm);
    m_body = std::make_unique<env::ArmBody>();
    m_clear_result = std::make_unique<env::ClearanceResult>();
  }
}

void Observer::latch(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, const Eigen::Ref<const Eigen::VectorXd>& motor_m,
                     const Eigen::Ref<const Eigen::VectorXd>& tension_N, bool balance) {
  m_tension0 = tension_N.cwiseMax(0.0);
  m_balance_latch = balance;
  latchAt(angles_rad, motor_m);
}

void Observer::latch(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, const Eigen::Ref<const Eigen::VectorXd>& motor_m,
                     double tension_N) {
  m_tension0.setConstant(std::max(0.0, tension_N));
  m_balance_latch = true;  // the first update makes them balance the arm as it rests
  latchAt(angles_rad, motor_m);
}

void Observer::latchAt(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, const Eigen::Ref<const Eigen::VectorXd>& motor_m) {
  // The sensors' mean where it has settled (update() before the latch), else this reading.
  const bool averaged = m_avg_time_s >= 2 * m_tuning.fusion_time_constant_s && (m_avg - angles_rad).cwiseAbs().maxCoeff() < 0.005;
  if (averaged) m_theta0 = m_avg;
  else m_theta0 = angles_rad;
  m_motor0 = motor_m;
  model::cablePathLengths(m_arm, m_theta0, m_path0);
  m_slip_N.setZero();
  std::fill(m_broken.begin(), m_broken.end(), false);
  std::fill(m_over_reported.begin(), m_over_reported.end(), false);
  m_est.angles_rad = m_theta0;
  m_rate_angle = m_theta0;
  m_rates.setZero();
  m_motor_prev = motor_m;
  m_latched = true;
  m_avg_time_s = -1;
  m_first = true;
  m_candidate_kind = m_candidate_index = -1;
  m_candidate_cycles = m_quiet_cycles = m_settle_cycles = 0;
  m_accepted_link = m_reported_link = 0;
  m_accepted_force = m_reported_force = 0;
  m_est.contact_link = 0;
  m_est.contact_force_N = 0;
  m_est.valid = false;
}

void Observer::balanceLatchTensions() {
  // Tensions assumed, not measured: the least change ΔT (in the cables' stiffness metric, the
  // stretch an elastic arm would take) that makes them hold the resting arm against gravity,
  // Jᵀ·(T + ΔT) = Q_g: ΔT = K·J·(JᵀKJ)⁻¹·(Q_g − Jᵀ·T). What stays unexplained later is then the
  // change since the latch, not the guess. Kinematics at θ_0 are this cycle's (the first).
  m_dtheta.noalias() = m_jac.transpose() * m_tension0;
  m_dtheta = m_gravity - m_dtheta;
  m_ldlt.solveInPlace(m_dtheta);
  m_tension0.noalias() += m_kj * m_dtheta;
  m_tension0 = m_tension0.cwiseMax(0.0);
  m_balance_latch = false;
}

void Observer::acceptPresentContact() {
  m_accepted_link = m_est.contact_link;
  m_accepted_force = m_est.contact_force_N;
}

void Observer::fuse(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& sensor, const Eigen::Ref<const Eigen::VectorXd>& motor_m) {
  // The motors' motion as joint motion at constant cable tension (the quasi-static balance
  // Jᵀ·K·(J·Δθ + Δl) = 0), with J and JᵀKJ of the last cycle's fused angles.
  m_dmotor = motor_m - m_motor_prev;
  m_motor_prev = motor_m;
  m_dtheta.noalias() = -(m_kj.transpose() * m_dmotor);
  m_ldlt.solveInPlace(m_dtheta);
  const double g = std::min(1.0, dt_s / m_tuning.fusion_time_constant_s);
  // The motors' prediction holds while the cables' tension does not change: where it does (the
  // arm pressed against something, a cable gone) the prediction runs off. The fused angle is kept
  // within max_deviation of the sensor: a few of its noise, never a runaway.
  const double bound = m_tuning.max_deviation_sigma * m_sensor_noise_rad;
  Eigen::VectorXd& q = m_est.angles_rad;
  for (int k = 0; k < q.size(); ++k) {
    const double predicted = q[k] + m_dtheta[k];
    q[k] = sensor[k] - std::clamp(sensor[k] - (predicted + g * (sensor[k] - predicted)), -bound, bound);
  }
  rates(dt_s, sensor);
}

void Observer::rates(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& sensor) {
  // A steady-state α-β (Kalman) filter per axis on the sensors, its gains from the tracking index
  // λ = σ_a·dt²/σ_n (Kalata, 1984): the rates' noise is then σ_n·√β/dt-ish instead of a count per
  // cycle, for about dt/√β of lag (~10 ms at 1 kHz with the shipped arm's one-count noise).
  if (dt_s != m_rate_dt_s) {
    const double lambda = m_tuning.rate_acceleration_rad_s2 * dt_s * dt_s / m_sensor_noise_rad;
    const double r = (4.0 + lambda - std::sqrt(8.0 * lambda + lambda * lambda)) / 4.0;
    m_rate_alpha = 1.0 - r * r;
    m_rate_beta = 2.0 * (2.0 - m_rate_alpha) - 4.0 * std::sqrt(1.0 - m_rate_alpha);
    m_rate_dt_s = dt_s;
  }
  for (int k = 0; k < m_rates.size(); ++k) {
    const double predicted = m_rate_angle[k] + m_rates[k] * dt_s;
    const double innovation = sensor[k] - predicted;
    m_rate_angle[k] = predicted + m_rate_alpha * innovation;
    m_rates[k] += m_rate_beta / dt_s * innovation;
  }
}

void Observer::kinematics(double feed_m) {
  const model::Geometry& geo = m_arm.geometry;
  model::forwardKinematics(m_arm, m_est.angles_rad, feed_m, m_pose);
  m_est.tip_m = m_pose.tip_m;
  model::cablePathJacobian(m_arm, m_est.angles_rad, m_path, m_jac);
  // K·J and the cables' joint stiffness JᵀKJ, factored for next cycle's fusion.
  for (int j = 0; j < m_arm.cables(); ++j) m_kj.row(j) = m_arm.cable_stiffness_N_m[j] * m_jac.row(j);
  m_normal.noalias() = m_jac.transpose() * m_kj;
  m_ldlt.compute(m_normal);
  const double half = 0.5 * geo.linkPitch();
  for (int i = 1; i <= m_arm.joints(); ++i) {
    const Eigen::Matrix3d& Rp = m_pose.link_rotation[i - 1];
    const double a = m_est.angles_rad[2 * (i - 1)], b = m_est.angles_rad[2 * (i - 1) + 1];
    Eigen::Vector3d wa, wb;
    if (i % 2 == 1) {  // R_i = R_{i−1}·Rz(α)·Ry(−β): α about the parent's z, β about −y after α
      wa = Rp.col(2);
      wb = -(Rp * Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0));
    } else {  // R_i = R_{i−1}·Ry(−β)·Rz(α)
      wb = -Rp.col(1);
      wa = Rp * Eigen::Vector3d(-std::sin(b), 0.0, std::cos(b));
    }
    m_axis.col(2 * (i - 1)) = wa;
    m_axis.col(2 * (i - 1) + 1) = wb;
    m_origin.col(2 * (i - 1)) = m_pose.joint_center[i - 1];
    m_origin.col(2 * (i - 1) + 1) = m_pose.joint_center[i - 1];
    m_com.col(i - 1) = m_pose.joint_center[i - 1] + half * m_pose.link_rotation[i].col(0);
  }
  // Gravity: Q_k = w_k · Σ_{l ≥ i} (c_l − o_k) × F_g, with the sums from the tip inward.
  const Eigen::Vector3d Fg(0.0, 0.0, -m_arm.links.mass_kg * kStandardGravity);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = m_arm.joints(); i >= 1; --i) {
    sum += m_com.col(i - 1);
    const double count = m_arm.joints() - i + 1;
    for (int ax = 0; ax < 2; ++ax) {
      const int k = 2 * (i - 1) + ax;
      m_gravity[k] = m_axis.col(k).dot((sum - count * m_origin.col(k)).cross(Fg));
    }
  }
}

void Observer::tensions() {
  Eigen::VectorXd& T = m_est.tension_N;
  for (int j = 0; j < m_arm.cables(); ++j) {
    if (m_broken[static_cast<std::size_t>(j)]) {
      T[j] = 0.0;
      continue;
    }
    const double eps = (m_motor_prev[j] - m_motor0[j]) - (m_path0[j] - m_path[j]);
    T[j] = std::max(0.0, m_tension0[j] + m_arm.cable_stiffness_N_m[j] * eps - m_slip_N[j]);
  }
  m_cable_torque.noalias() = -(m_jac.transpose() * T);
}

void Observer::residual(double dt_s) {
  const int n = m_arm.angles(), N = m_arm.joints();
  const double damping = m_arm.links.joint_damping_N_m_s;
  const double K = 1.0 / m_tuning.residual_time_constant_s;
  m_r_prev = m_r;
  // The residual follows the external torque as r_k − r_(k−1) = g·(τ_ext − r_(k−1)) (a first-order
  // lag, g = K·dt, or the filter's gain): unlagged() inverts it for a cable's loss.
  m_lag_gain = m_tuning.dynamics ? K * dt_s : (m_first ? 1.0 : std::min(1.0, dt_s * K));
  if (m_tuning.dynamics) {
    // Generalized momentum p_k = w_k · H_i, H_i the angular momentum about joint i's centre of the
    // links beyond it: Σ (c_l − o_i) × m·v_l + I_l·ω_l (v_l by differences of the centres, ω_l
    // from the fused rates).
    const double m = m_arm.links.mass_kg;
    const Eigen::Vector3d I = m_arm.links.inertia_kg_m2;
    Eigen::Vector3d omega_out = Eigen::Vector3d::Zero();
    // ω of each link: Σ of the axes' rates up to it; its spin momentum in the base frame.
    Eigen::Vector3d spin_sum = Eigen::Vector3d::Zero(), cross_sum = Eigen::Vector3d::Zero(), mv_sum = Eigen::Vector3d::Zero();
    std::array<Eigen::Vector3d, 64> omega{};
    for (int i = 1; i <= N; ++i) {
      omega_out += m_axis.col(2 * (i - 1)) * m_rates[2 * (i - 1)] + m_axis.col(2 * (i - 1) + 1) * m_rates[2 * (i - 1) + 1];
      omega[static_cast<std::size_t>(i - 1)] = omega_out;
    }
    // v_l = Σ_{i ≤ l} Δω_i × (c_l − o_i) = ω_l × c_l − Σ_{i ≤ l} Δω_i × o_i (the joints' rates).
    std::array<Eigen::Vector3d, 64> velocity{};
    Eigen::Vector3d moment = Eigen::Vector3d::Zero(), previous = Eigen::Vector3d::Zero();
    for (int i = 1; i <= N; ++i) {
      const Eigen::Vector3d& w = omega[static_cast<std::size_t>(i - 1)];
      moment += (w - previous).cross(m_pose.joint_center[i - 1]);
      previous = w;
      velocity[static_cast<std::size_t>(i - 1)] = w.cross(m_com.col(i - 1)) - moment;
    }
    for (int i = N; i >= 1; --i) {
      const Eigen::Vector3d& v = velocity[static_cast<std::size_t>(i - 1)];
      const Eigen::Matrix3d& R = m_pose.link_rotation[i];
      spin_sum += R * I.cwiseProduct(R.transpose() * omega[static_cast<std::size_t>(i - 1)]);
      cross_sum += m_com.col(i - 1).cross(m * v);
      mv_sum += m * v;
      for (int ax = 0; ax < 2; ++ax) {
        const int k = 2 * (i - 1) + ax;
        m_momentum[k] = m_axis.col(k).dot(cross_sum - m_origin.col(k).cross(mv_sum) + spin_sum);
      }
    }
    if (m_first) {
      m_momentum0 = m_momentum;
      m_integral.setZero();
      m_r.setZero();
    }
    for (int k = 0; k < n; ++k) {
      m_integral[k] += (m_cable_torque[k] + m_gravity[k] - damping * m_rates[k] + m_r[k]) * dt_s;
      m_r[k] = K * (m_momentum[k] - m_momentum0[k] - m_integral[k]);
    }
  } else {
    const double a = m_first ? 1.0 : std::min(1.0, dt_s * K);
    for (int k = 0; k < n; ++k) {
      const double raw = -(m_cable_torque[k] + m_gravity[k]) + damping * m_rates[k];
      m_r[k] += a * (raw - m_r[k]);
    }
  }
  // The dry-friction bound of each joint: its pins loaded by every cable passing it.
  const double mu_r = m_arm.links.pin_friction_coefficient * m_arm.links.pin_radius_m;
  double load = 0.0;
  for (int i = N; i >= 1; --i) {
    for (int local = 0; local < 3; ++local) load += m_est.tension_N[m_arm.jointCable(i - 1, local)];
    const double f = m_arm.links.joint_friction_N_m + mu_r * load;
    m_est.friction_Nm[2 * (i - 1)] = m_est.friction_Nm[2 * (i - 1) + 1] = f;
  }
  for (int k = 0; k < n; ++k) {
    const double r = m_r[k], f = m_est.friction_Nm[k];
    m_excess[k] = std::abs(r) > f ? (r > 0 ? r - f : r + f) : 0.0;
  }
  m_est.residual_Nm = m_r;
  m_est.ext_torque_Nm = m_excess;
}

void Observer::inertia() {
  // M = Σ_l m·J_v,lᵀ·J_v,l + J_ω,lᵀ·R_l·I·R_lᵀ·J_ω,l: the momentum's p = M·q̇, for the noise the
  // rates' own noise puts in the residual (whiten()).
  const int N = m_arm.joints();
  const double m = m_arm.links.mass_kg;
  m_inertia.setZero();
  for (int l = 1; l <= N; ++l) {
    const int cols = 2 * l;
    const Eigen::Matrix3d& R = m_pose.link_rotation[l];
    const Eigen::Matrix3d Iw = R * m_arm.links.inertia_kg_m2.asDiagonal() * R.transpose();
    for (int k = 0; k < cols; ++k) {
      m_jv.col(k) = m_axis.col(k).cross(m_com.col(l - 1) - m_origin.col(k));
      m_jw.col(k) = Iw * m_axis.col(k);
    }
    m_inertia.topLeftCorner(cols, cols).noalias() += m * m_jv.leftCols(cols).transpose() * m_jv.leftCols(cols);
    m_inertia.topLeftCorner(cols, cols).noalias() += m_axis.leftCols(cols).transpose() * m_jw.leftCols(cols);
  }
}

void Observer::contactJacobian(int link, const Eigen::Vector3d& point, Eigen::Ref<Eigen::MatrixXd> out) const {
  // The torque on axis k of a force F at `point`: w_k · ((p − o_k) × F) = (w_k × (p − o_k)) · F.
  out.setZero();
  for (int k = 0; k < 2 * link; ++k) out.row(k) = m_axis.col(k).cross(point - m_origin.col(k)).transpose();
}

void Observer::update(double t_s, double dt_s, const Eigen::Ref<const Eigen::VectorXd>& sensor_angles_rad,
                      const Eigen::Ref<const Eigen::VectorXd>& motor_m, double feed_m, const Eigen::VectorXd* measured_tension_N) {
  if (!(dt_s > 0)) return;
  if (!m_latched) {
    // Before the latch (the pretension's rest): the sensors' mean over the fusion's time
    // constant, the latch's angles (one sample errs by the sensors' noise, and through the cables'
    // stiffness every tension after it).
    const double g = m_avg_time_s < 0 ? 1.0 : std::min(1.0, dt_s / m_tuning.fusion_time_constant_s);
    m_avg += g * (sensor_angles_rad - m_avg);
    m_avg_time_s = std::max(0.0, m_avg_time_s) + dt_s;
    return;
  }
  if (m_first) {
    m_motor_prev = motor_m;
    kinematics(feed_m);  // J and JᵀKJ for the first fusion
    if (m_balance_latch) balanceLatchTensions();
  }
  fuse(dt_s, sensor_angles_rad, motor_m);
  kinematics(feed_m);
  tensions();
  residual(dt_s);
  if (m_settle_cycles > 0) --m_settle_cycles;
  else if (!m_first) isolate(t_s);
  m_first = false;
  m_est.valid = true;
  // Over tension: the estimate or the arm's own measurement beyond the cables' safe working load.
  for (int j = 0; j < m_arm.cables(); ++j) {
    const double est = m_est.tension_N[j];
    const double meas = measured_tension_N ? (*measured_tension_N)[j] : 0.0;
    const double worst = std::max(est, meas);
    if (worst <= m_arm.cable.max_tension_N || m_over_reported[static_cast<std::size_t>(j)]) continue;
    // A cable decided broken or slipped has an estimate its model no longer describes (its path
    // lengthens as the arm swings away from it): only the arm's own measurement says more.
    if (meas < est && (m_broken[static_cast<std::size_t>(j)] || m_slip_N[j] > 0)) continue;
    m_over_reported[static_cast<std::size_t>(j)] = true;
    ObserverEvent ev;
    ev.kind = ObserverEvent::Kind::kOverTension;
    ev.t_s = t_s;
    ev.cable = j;
    ev.force_N = worst;
    ev.holds = true;
    std::snprintf(ev.text.data(), ev.text.size(), "cable %d at %.0f N %s, beyond its %.0f N (observer)", j + 1, worst,
                  meas >= est ? "measured" : "estimated", m_arm.cable.max_tension_N);
    m_events.push(ev);
  }
}

}  // namespace cdhm::observer
