#include "core/control/sensor_consistency.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/model/kinematics.h"
#include "core/model/units.h"

namespace cdhm::control {
namespace {
// Gauss-Newton stops once the largest angle step is below this (rad; 1e-5° ≈ far below a count).
constexpr double kStepTolRad = 2e-7;
constexpr double kStandardGravity = 9.80665;  // m/s²
}  // namespace

void sensorName(int sensor, char* out, std::size_t size) {
  std::snprintf(out, size, "joint %d %s", sensor / 2 + 1, sensor % 2 == 0 ? "\u03b1" : "\u03b2");
}

SensorConsistency::SensorConsistency(const model::ArmModel& model, const SensorConsistencyConfig& config)
    : m_arm(model), m_config(config), m_ldlt(model.angles()) {
  const int n = model.angles(), c = model.cables();
  m_window = std::max(1, static_cast<int>(std::lround(config.window_s / std::max(config.period_s, 1e-6))));
  for (Eigen::VectorXd* v : {&m_implied, &m_gradient, &m_delta, &m_residual, &m_filtered, &m_sum, &m_factored_at})
    v->setZero(n);
  for (Eigen::VectorXd* v : {&m_target, &m_path, &m_cable_residual}) v->setZero(c);
  for (Eigen::VectorXd* v : {&m_q_work, &m_torque, &m_torque0, &m_torque_rhs}) v->setZero(n);
  for (Eigen::VectorXd* v : {&m_gravity_eps, &m_eps_total}) v->setZero(c);
  m_pose.resize(model.joints());
  m_potential_before.assign(static_cast<std::size_t>(model.joints()) + 1, 0.0);
  m_jac.setZero(c, n);
  m_normal.setZero(n, n);
  m_ring.setZero(n, m_window);
  m_status.assign(n, SensorStatus::kOk);
  m_over_since.assign(n, -1.0);
  m_under_since.assign(n, -1.0);
  m_anchor_implied.assign(n, 0.0);
  m_anchor_count.assign(n, 0);
  m_anchor_valid.assign(n, false);
}

void SensorConsistency::restart() {
  m_have_estimate = false;
  m_last_eval_s = -1e300;
  m_ring.setZero();
  m_sum.setZero();
  m_ring_pos = m_ring_fill = 0;
  std::fill(m_over_since.begin(), m_over_since.end(), -1.0);
  std::fill(m_under_since.begin(), m_under_since.end(), -1.0);
  std::fill(m_anchor_valid.begin(), m_anchor_valid.end(), false);
}

int SensorConsistency::estimate(const Eigen::Ref<const Eigen::VectorXd>& start_rad,
                                const Eigen::Ref<const Eigen::VectorXd>& motor_actuation_m,
                                const Eigen::Ref<const Eigen::VectorXd>& path_initial_m,
                                const Eigen::Ref<const Eigen::VectorXd>& eps_model_m) {
  // The path lengths the motors imply: L(q̂) = L(θ_0) − l_m + ε_model.
  m_target = path_initial_m - motor_actuation_m + eps_model_m;
  if (start_rad.data() != m_implied.data()) m_implied = start_rad;
  // L, J, JᵀJ and its factors at the first iterate are those the gravity stretch just computed at
  // the same angles, when it did (the same bits: a function of the angles alone).
  const bool factored = m_factored && m_factored_at == m_implied;
  m_factored = false;
  int it = 0;
  for (; it < m_config.max_iterations; ++it) {
    if (it > 0 || !factored) {
      model::cablePathJacobian(m_arm, m_implied, m_path, m_jac);
      m_normal.noalias() = m_jac.transpose() * m_jac;
      m_ldlt.compute(m_normal);
    }
    m_cable_residual = m_path - m_target;
    m_gradient.noalias() = m_jac.transpose() * m_cable_residual;
    m_delta = m_ldlt.solve(m_gradient);
    m_implied -= m_delta;
    if (m_delta.cwiseAbs().maxCoeff() < kStepTolRad) {
      ++it;
      break;
    }
  }
  model::cablePathLengths(m_arm, m_implied, m_path);
  m_cable_residual = m_path - m_target;
  m_fit_rms = std::sqrt(m_cable_residual.squaredNorm() / static_cast<double>(m_arm.cables()));
  return it;
}

double SensorConsistency::potential(const Eigen::Ref<const Eigen::VectorXd>& angles_rad) {
  // Link i's centre of mass is half a link pitch along its axis from its joint centre (as the
  // simulated arm places it, core/sim/mjcf_builder.cpp); the feed does not change any torque.
  model::forwardKinematics(m_arm, angles_rad, 0.0, m_pose);
  const double half = 0.5 * m_arm.geometry.linkPitch();
  double z = 0.0;
  for (int i = 0; i < m_arm.joints(); ++i) {
    m_potential_before[static_cast<std::size_t>(i)] = z;
    z += m_pose.joint_center[i].z() + half * m_pose.link_rotation[i + 1](2, 0);
  }
  return m_arm.links.mass_kg * kStandardGravity * z;
}

double SensorConsistency::potentialFrom(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, int joint) {
  // forwardKinematics' steps (core/model/kinematics.cpp) from joint `joint` on, and potential()'s sum.
  const model::Geometry& g = m_arm.geometry;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const double half = 0.5 * g.linkPitch();
  Eigen::Matrix3d R_prev = m_pose.link_rotation[joint];
  Eigen::Vector3d P = m_pose.proximal_disk[joint];
  double z = m_potential_before[static_cast<std::size_t>(joint)];
  for (int i = joint + 1; i <= m_arm.joints(); ++i) {
    const Eigen::Matrix3d R = R_prev * model::jointRotation(i, angles_rad[2 * (i - 1)], angles_rad[2 * (i - 1) + 1]);
    const Eigen::Vector3d center = P + g.disk_height_m * (R_prev * x);
    const Eigen::Vector3d distal = center + g.disk_height_m * (R * x);
    z += center.z() + half * R(2, 0);
    P = distal + g.tube_length_m * (R * x);
    R_prev = R;
  }
  return m_arm.links.mass_kg * kStandardGravity * z;
}

void SensorConsistency::gravityTorque(const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                                      Eigen::Ref<Eigen::VectorXd> out) {
  constexpr double kStep = 1e-6;  // rad
  // A step of joint i's angle moves the chain from joint i on only: each stepped potential starts
  // from the unstepped chain's frames before joint i (half the work of 24 whole chains).
  const double v0 = potential(angles_rad);
  m_q_work = angles_rad;
  for (int k = 0; k < m_arm.angles(); ++k) {
    m_q_work[k] += kStep;
    out[k] = -(potentialFrom(m_q_work, k / 2) - v0) / kStep;
    m_q_work[k] = angles_rad[k];
  }
}

void SensorConsistency::computeGravityStretch(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad,
                                              const Eigen::Ref<const Eigen::VectorXd>& angles_rad) {
  gravityTorque(theta0_rad, m_torque0);
  gravityStretchAt(angles_rad);
}

void SensorConsistency::gravityStretchAt(const Eigen::Ref<const Eigen::VectorXd>& angles_rad) {
  gravityTorque(angles_rad, m_torque);
  m_torque_rhs = m_torque - m_torque0;
  // ΔT = J (JᵀJ)⁻¹ b: the least-norm tension change with Jᵀ ΔT = b (the common mode of a triple,
  // which changes no torque, is not modelled, and the estimate does not see it either).
  model::cablePathJacobian(m_arm, angles_rad, m_path, m_jac);
  m_normal.noalias() = m_jac.transpose() * m_jac;
  m_ldlt.compute(m_normal);
  m_factored_at = angles_rad;
  m_factored = true;
  m_gradient = m_ldlt.solve(m_torque_rhs);
  m_gravity_eps.noalias() = m_jac * m_gradient;
  for (int j = 0; j < m_arm.cables(); ++j) m_gravity_eps[j] /= m_arm.cable_stiffness_N_m[j];
}

bool SensorConsistency::update(double t_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                               const Eigen::Ref<const Eigen::VectorXi>& counts,
                               const Eigen::Ref<const Eigen::VectorXd>& motor_actuation_m,
                               const Eigen::Ref<const Eigen::VectorXd>& path_initial_m,
                               const Eigen::Ref<const Eigen::VectorXd>& eps_model_m,
                               const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, bool judge_status) {
  // 1e-9 s of slack: a period made of summed cycle times must not miss by rounding.
  if (t_s - m_last_eval_s < m_config.period_s - 1e-9) return false;
  m_last_eval_s = t_s;
  // From the previous estimate (the sensors do not enter it), or the measured angles at a start.
  if (!m_have_estimate) m_implied = angles_rad;
  m_eps_total = eps_model_m;
  if (m_config.gravity_stretch) {
    // At the previous estimate (one evaluation old: the stretch changes slowly with the angles).
    // Q_g(θ_0) once per run (θ_0 is latched before the arm starts).
    if (!m_have_estimate) computeGravityStretch(theta0_rad, m_implied);
    else gravityStretchAt(m_implied);
    m_eps_total += m_gravity_eps;
  }
  estimate(m_implied, motor_actuation_m, path_initial_m, m_eps_total);
  m_have_estimate = true;
  ++m_evaluations;
  m_residual = angles_rad - m_implied;
  // Moving mean: replace the oldest column of the ring.
  if (m_ring_fill == m_window) m_sum -= m_ring.col(m_ring_pos);
  else ++m_ring_fill;
  m_ring.col(m_ring_pos) = m_residual;
  m_sum += m_residual;
  m_ring_pos = (m_ring_pos + 1) % m_window;
  m_filtered = m_sum / static_cast<double>(m_ring_fill);
  if (judge_status) {
    judgeStuck(t_s, counts);
    judge(t_s);
  } else {
    // Nothing judged: the anchors and persistence timers start afresh when judging resumes.
    std::fill(m_anchor_valid.begin(), m_anchor_valid.end(), false);
    std::fill(m_over_since.begin(), m_over_since.end(), -1.0);
    std::fill(m_under_since.begin(), m_under_since.end(), -1.0);
  }
  return true;
}

void SensorConsistency::judgeStuck(double t_s, const Eigen::Ref<const Eigen::VectorXi>& counts) {
  // Count anchors: where each count was when it last moved, and the implied angle then.
  for (int k = 0; k < m_arm.angles(); ++k) {
    if (!m_anchor_valid[k]) {
      m_anchor_valid[k] = true;
      m_anchor_count[k] = counts[k];
      m_anchor_implied[k] = m_implied[k];
    }
    const int moved = std::abs(counts[k] - m_anchor_count[k]);
    if (m_status[k] == SensorStatus::kStuck && moved > m_config.unstuck_counts) {
      m_status[k] = SensorStatus::kOk;
      raise(SensorWarning::Kind::kCleared, k, t_s, m_filtered[k] * kRadToDeg, 0.0);
      m_over_since[k] = m_under_since[k] = -1.0;
    }
    if (moved > m_config.stuck_counts) {
      m_anchor_count[k] = counts[k];
      m_anchor_implied[k] = m_implied[k];
    } else if (m_status[k] != SensorStatus::kStuck) {
      const double move_deg = (m_implied[k] - m_anchor_implied[k]) * kRadToDeg;
      if (std::abs(move_deg) > m_config.stuck_move_deg) {
        m_status[k] = SensorStatus::kStuck;  // takes over a drift warning: the cause is known
        raise(SensorWarning::Kind::kStuck, k, t_s, m_filtered[k] * kRadToDeg, move_deg);
      }
    }
  }
}

void SensorConsistency::judge(double t_s) {
  // The moving mean is judged once its window is full.
  if (m_ring_fill < m_window) return;
  const double thr = m_config.drift_threshold_deg * kDegToRad;
  for (int k = 0; k < m_arm.angles(); ++k) {
    const double r = std::abs(m_filtered[k]);
    if (m_status[k] == SensorStatus::kOk) {
      if (r > thr) {
        if (m_over_since[k] < 0) m_over_since[k] = t_s;
        if (t_s - m_over_since[k] >= m_config.drift_persist_s - 1e-9) {
          m_status[k] = SensorStatus::kDrift;
          m_under_since[k] = -1.0;
          raise(SensorWarning::Kind::kDrift, k, t_s, m_filtered[k] * kRadToDeg, 0.0);
        }
      } else {
        m_over_since[k] = -1.0;
      }
    } else if (m_status[k] == SensorStatus::kDrift) {
      if (r < m_config.clear_fraction * thr) {
        if (m_under_since[k] < 0) m_under_since[k] = t_s;
        if (t_s - m_under_since[k] >= m_config.clear_persist_s - 1e-9) {
          m_status[k] = SensorStatus::kOk;
          m_over_since[k] = -1.0;
          raise(SensorWarning::Kind::kCleared, k, t_s, m_filtered[k] * kRadToDeg, 0.0);
        }
      } else {
        m_under_since[k] = -1.0;
      }
    }
  }
}

void SensorConsistency::raise(SensorWarning::Kind kind, int sensor, double t_s, double residual_deg,
                              double move_deg) {
  // Kept for the control thread to hand over (no allocation: a fixed ring, oldest dropped).
  SensorWarning& w = m_warnings.push();
  w.kind = kind;
  w.sensor = sensor;
  w.t_s = t_s;
  w.residual_deg = residual_deg;
  w.implied_move_deg = move_deg;
  w.persisted_s = kind == SensorWarning::Kind::kDrift ? m_config.drift_persist_s : 0.0;
  char name[32];
  sensorName(sensor, name, sizeof(name));
  switch (kind) {
    case SensorWarning::Kind::kDrift:
      std::snprintf(w.text.data(), w.text.size(), "%s: drift: measured - implied %+.2f deg for %.1f s", name,
                    residual_deg, m_config.drift_persist_s);
      break;
    case SensorWarning::Kind::kStuck:
      std::snprintf(w.text.data(), w.text.size(), "%s: stuck: count unchanged while the implied angle moved %+.2f deg",
                    name, move_deg);
      break;
    case SensorWarning::Kind::kCleared:
      std::snprintf(w.text.data(), w.text.size(), "%s: consistent again (measured - implied %+.2f deg)", name,
                    residual_deg);
      break;
  }
}

}  // namespace cdhm::control
