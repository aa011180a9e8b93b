// The observer's isolation and decisions (observer.h): the residual whitened by its noise, the
// hypotheses that could explain it (a contact on a link, a cable's lost tension, a sensor's
// offset), which one is decided and what the event says. Apart from observer.cpp, which estimates.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/env/arm_body.h"
#include "core/env/clearance.h"
#include "core/env/environment.h"
#include "core/observer/observer.h"

namespace cdhm::observer {
namespace {
// Weighted-residual cost of one more unknown in a hypothesis (the Schwarz criterion's log n at
// the ~24 axes of a 12-joint arm is 3.2; 2 is Akaike's): a force on a link has 3, a cable or a
// sensor 1, so a lost cable's one-dimensional pattern is not taken for a force that fits it too.
constexpr double kParameterCost = 2.0;
// Cycles without a decidable residual after which a contact is over (a new one is decided anew).
constexpr int kClearCycles = 20;
// Cycles after a cable event in which nothing else is decided: the momentum observer's residual
// of the lost tension decays over ~3 of its time constants once the model carries it.
constexpr int kSettleCycles = 12;
}  // namespace

bool Observer::expectedAt(int link) {
  if (!m_clearance) return false;
  m_clearance->compute(m_est.angles_rad, m_pose.base_m.x(), m_clear_pose, *m_body, *m_clear_result);
  return m_clear_result->valid && link < m_clear_result->parts &&
         m_clear_result->part_distance_m[static_cast<std::size_t>(link)] <= m_tuning.expected_distance_m;
}

double Observer::whiten() {
  // The residual's noise is that of the fused angles through the cables' joint stiffness (an
  // angle error δ makes the tensions err by K·J·δ and the residual by JᵀKJ·δ: strongly correlated
  // across the axes), plus the dry friction the model bounds but cannot know (uniform within
  // ±F_i). The hypotheses are compared in the residual whitened by that covariance (generalized
  // least squares): Σ = σ_θ²·(JᵀKJ)² + diag(F²/3 + floor²), Σ = L·Lᵀ.
  const double s2 = m_tuning.angle_noise_rad * m_tuning.angle_noise_rad;
  m_sigma.noalias() = m_normal * m_normal;
  m_sigma *= s2;
  if (m_tuning.dynamics && m_rate_alpha > 0) {
    inertia();  // only here: whitening runs in the cycles something may be decided
    // The momentum's noise, K·M·δq̇, with the α-β filter's steady rate variance per axis
    // σ_n²·2β²/(α(4 − 2α − β)·dt²) (Kalata, 1984).
    const double a = m_rate_alpha, b = m_rate_beta, K = 1.0 / m_tuning.residual_time_constant_s;
    const double var = m_sensor_noise_rad * m_sensor_noise_rad * 2 * b * b / (a * (4 - 2 * a - b) * m_rate_dt_s * m_rate_dt_s);
    m_sigma.noalias() += (K * K * var) * (m_inertia * m_inertia);
  }
  for (int k = 0; k < m_arm.angles(); ++k)
    m_sigma(k, k) += m_est.friction_Nm[k] * m_est.friction_Nm[k] / 3.0 + m_tuning.noise_floor_Nm * m_tuning.noise_floor_Nm;
  m_llt.compute(m_sigma);
  m_e = m_r;
  m_llt.matrixL().solveInPlace(m_e);
  return m_e.squaredNorm();
}

Observer::Hypothesis Observer::bestHypothesis(double total) {
  const Eigen::VectorXd& e = m_e;
  Hypothesis best;
  best.cost = total;
  // A force on link l at its tube's middle, normal to the tube (a contact on its side: 2
  // unknowns), whitened: L⁻¹·J_cᵀ·B.
  // Three points along the tube (near its ends and the middle): a contact at a distal link's far
  // end (the tip meeting an obstacle) leaves half its torque on the last joints unexplained at the
  // middle alone. The contact Jacobian is affine in the point and L⁻¹ linear, so a point between
  // the tube's ends has the same mix of their whitened columns: every link's ends are whitened in
  // one solve.
  const int N = m_arm.joints();
  for (int l = 1; l <= N; ++l) {
    const Eigen::Vector3d b1 = m_pose.link_rotation[l].col(1), b2 = m_pose.link_rotation[l].col(2);
    contactJacobian(l, m_pose.distal_disk[l - 1], m_cj);
    m_cj_ends.col(4 * (l - 1)).noalias() = m_cj * b1;
    m_cj_ends.col(4 * (l - 1) + 1).noalias() = m_cj * b2;
    contactJacobian(l, l < N ? m_pose.proximal_disk[l] : m_pose.tip_m, m_cj);
    m_cj_ends.col(4 * (l - 1) + 2).noalias() = m_cj * b1;
    m_cj_ends.col(4 * (l - 1) + 3).noalias() = m_cj * b2;
  }
  m_llt.matrixL().solveInPlace(m_cj_ends);
  for (int l = 1; l <= N; ++l) {
    const Eigen::Vector3d b1 = m_pose.link_rotation[l].col(1), b2 = m_pose.link_rotation[l].col(2);
    const Eigen::Vector3d start = m_pose.distal_disk[l - 1], end = l < N ? m_pose.proximal_disk[l] : m_pose.tip_m;
    const int c = 4 * (l - 1);
    for (const double along_tube : {0.5, 0.1, 0.9}) {
      m_cj2.col(0).noalias() = (1 - along_tube) * m_cj_ends.col(c) + along_tube * m_cj_ends.col(c + 2);
      m_cj2.col(1).noalias() = (1 - along_tube) * m_cj_ends.col(c + 1) + along_tube * m_cj_ends.col(c + 3);
      const Eigen::Matrix2d A = m_cj2.transpose() * m_cj2;
      const Eigen::Vector2d rhs = m_cj2.transpose() * e;
      const Eigen::Vector2d f = A.ldlt().solve(rhs);
      const double cost = total - f.dot(rhs) + 2 * kParameterCost;
      if (cost < best.cost) best = {Hypothesis::kContact, l, cost, f[0] * b1 + f[1] * b2, 0.0, start + along_tube * (end - start)};
    }
  }
  // One unknown along a whitened column: its least-squares size and what it leaves.
  auto along = [&](const auto& column, Hypothesis::Kind kind, int index, bool positive_only) {
    const double aa = column.squaredNorm();
    if (aa <= 0) return;
    const double x = column.dot(e) / aa;
    if (positive_only && x <= 0) return;
    const double cost = total - x * x * aa + kParameterCost;
    if (cost < best.cost) best = {kind, index, cost, Eigen::Vector3d::Zero(), x, Eigen::Vector3d::Zero()};
  };
  // Cable j carries ΔT > 0 less than its estimate: residual = J_jᵀ·ΔT.
  m_wj = m_jac.transpose();
  m_llt.matrixL().solveInPlace(m_wj);
  for (int j = 0; j < m_arm.cables(); ++j)
    if (!m_broken[static_cast<std::size_t>(j)]) along(m_wj.col(j), Hypothesis::kCable, j, true);
  // Sensor k reads off by δ: the residual is JᵀKJ·δ along its column.
  m_ws = m_normal;
  m_llt.matrixL().solveInPlace(m_ws);
  for (int k = 0; k < m_arm.angles(); ++k) along(m_ws.col(k), Hypothesis::kSensor, k, false);
  return best;
}

void Observer::isolate(double t_s) {
  const int n = m_arm.angles();
  const double total = whiten();
  m_est.chi2 = total;
  m_est.contact_link = 0;
  m_est.contact_force_N = 0;
  m_est.contact_direction.setZero();
  m_est.contact_expected = false;
  if (total < n + m_tuning.detect_chi2) {
    // Nothing to explain; a contact quiet this long is over (a new one is decided anew).
    m_candidate_kind = -1;
    m_candidate_cycles = 0;
    if (++m_quiet_cycles >= kClearCycles) {
      m_reported_link = m_accepted_link = 0;
      m_reported_force = m_accepted_force = 0;
    }
    return;
  }
  m_quiet_cycles = 0;
  const Hypothesis h = bestHypothesis(total);
  // It must explain the residual (what it leaves no more than noise, or no more than
  // 1 − explained_fraction of it: a contact's force off the tube's middle or while the links
  // swing leaves more than the noise where it explains nearly all), and be large enough: a
  // contact's force the threshold, a cable's loss what a 1 mm slip of that cable loses or, for a
  // break, break_fraction of its tension.
  const bool explains = h.cost < n + m_tuning.detect_chi2 || h.cost <= (1.0 - m_tuning.explained_fraction) * total;
  bool decidable = h.kind != Hypothesis::kNone && explains && total - h.cost >= m_tuning.detect_chi2;
  const double force = h.force.norm();
  if (h.kind == Hypothesis::kContact) decidable &= force >= m_params.contact_threshold_N;
  if (h.kind == Hypothesis::kCable)
    decidable &= h.scalar >= std::min(m_tuning.min_slip_m * m_arm.cable_stiffness_N_m[h.index],
                                      m_tuning.break_fraction * m_est.tension_N[h.index]);
  if (!decidable) {
    m_candidate_kind = -1;
    m_candidate_cycles = 0;
    return;
  }
  if (h.kind == Hypothesis::kContact) {
    m_est.contact_link = h.index;
    m_est.contact_force_N = force;
    if (force > 0) m_est.contact_direction = h.force / force;
    m_est.contact_point_m = h.point;
    m_est.contact_expected = m_reported_expected && m_reported_link && std::abs(m_reported_link - h.index) <= 1;
  }
  // The same hypothesis (a contact's link within ±1) for persist_cycles in a row.
  const bool same = m_candidate_kind == h.kind &&
                    (h.kind == Hypothesis::kContact ? std::abs(m_candidate_index - h.index) <= 1 : m_candidate_index == h.index);
  m_candidate_cycles = same ? m_candidate_cycles + 1 : 1;
  m_candidate_kind = h.kind;
  m_candidate_index = h.index;
  if (m_candidate_cycles >= (h.kind == Hypothesis::kSensor ? m_tuning.sensor_persist_cycles : m_tuning.persist_cycles))
    decide(t_s, h);
}

double Observer::unlaggedLoss(int cable) {
  // τ_ext ≈ r_(k−1) + (r_k − r_(k−1))/g: the torque now, not its lagged residual (a break's loss is
  // then its whole tension, a slip's the part it lost, whatever the lag of the detection), whitened
  // and fitted along the cable's column as the hypothesis was.
  m_r_now = m_r_prev + (m_r - m_r_prev) / std::max(m_lag_gain, 1e-6);
  m_llt.matrixL().solveInPlace(m_r_now);
  const double aa = m_wj.col(cable).squaredNorm();
  return aa > 0 ? m_wj.col(cable).dot(m_r_now) / aa : 0.0;
}

void Observer::decide(double t_s, const Hypothesis& h) {
  ObserverEvent ev;
  ev.t_s = t_s;
  if (h.kind == Hypothesis::kContact) {
    // A new contact: another link than the one reported (or accepted), or threshold more force.
    const double force = m_est.contact_force_N;
    const int ref_link = m_reported_link ? m_reported_link : m_accepted_link;
    const double ref_force = m_reported_link ? m_reported_force : m_accepted_force;
    if (ref_link && std::abs(ref_link - h.index) <= 1 && force < ref_force + m_params.contact_threshold_N) return;
    ev.kind = ObserverEvent::Kind::kContact;
    ev.link = h.index;
    ev.force_N = force;
    ev.direction = m_est.contact_direction;
    ev.expected = expectedAt(h.index);
    ev.holds = !ev.expected && m_params.on_contact == model::ObserverParams::OnContact::kHold;
    std::snprintf(ev.text.data(), ev.text.size(), "%s contact on link %d: %.1f N (observer)",
                  ev.expected ? "expected" : "unexpected", h.index, force);
    m_reported_link = h.index;
    m_reported_force = force;
    m_reported_expected = m_est.contact_expected = ev.expected;
  } else if (h.kind == Hypothesis::kCable) {
    const int j = h.index;
    ev.cable = j;
    ev.holds = true;
    // A break leaves the cable nothing: its loss, unlagged, is about its whole estimate; a slip
    // leaves it the rest (the lagged h.scalar of the first cycles is a part of either).
    const double loss = std::max(h.scalar, unlaggedLoss(j)), ratio = loss / std::max(m_est.tension_N[j], 1e-9);
    ev.force_N = loss;
    if (ratio >= m_tuning.break_fraction) {
      ev.kind = ObserverEvent::Kind::kCableBreak;
      m_broken[static_cast<std::size_t>(j)] = true;
      std::snprintf(ev.text.data(), ev.text.size(), "cable %d broke: %.0f N of tension lost (observer)", j + 1, loss);
    } else {
      ev.kind = ObserverEvent::Kind::kCableSlip;
      m_slip_N[j] += loss;
      ev.slip_mm = 1e3 * loss / m_arm.cable_stiffness_N_m[j];
      std::snprintf(ev.text.data(), ev.text.size(), "cable %d slipped %.1f mm: %.0f N of tension lost (observer)", j + 1,
                    ev.slip_mm, loss);
    }
    m_settle_cycles = kSettleCycles;  // settle before deciding again
    m_candidate_cycles = 0;
  } else {
    // A sensor the tensions disagree with: reported once each time the hypothesis has held
    // sensor_persist_cycles; the consistency monitor judges sensors (a stuck one holds the arm there).
    if (m_candidate_cycles != m_tuning.sensor_persist_cycles) return;
    ev.kind = ObserverEvent::Kind::kSensor;
    ev.sensor = h.index;
    ev.holds = false;
    std::snprintf(ev.text.data(), ev.text.size(), "joint %d %s sensor disagrees with the cables by %.2f deg (observer)",
                  h.index / 2 + 1, h.index % 2 ? "beta" : "alpha", h.scalar * 180.0 / 3.14159265358979323846);
  }
  m_events.push(ev);
}

}  // namespace cdhm::observer
