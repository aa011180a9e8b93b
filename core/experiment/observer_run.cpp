#include "core/experiment/observer_run.h"

#include <QJsonArray>
#include <cmath>
#include <cstdio>

#include "core/env/environment.h"

namespace cdhm::experiment {
namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

QJsonValue numberOrNull(double v, double invalid_below = 0) { return v < invalid_below ? QJsonValue() : QJsonValue(v); }

double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

void cell(std::string& out, double v, const char* format = "%.4g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  out += ',';
  out += buf;
}
}  // namespace

ObserverRun::ObserverRun(const Experiment& e, const model::ArmModel& arm, const hw::Arm& hw, runtime::ControlCycle& cycle)
    : m_arm(arm), m_truth(hw.truth() != nullptr), m_link_truth(static_cast<std::size_t>(arm.joints() + 1)) {
  if (const auto world = e.physicsEnvironment())
    for (const env::Solid& s : world->solids) m_solid_names.push_back(s.name);
  m_pose.resize(arm.joints());
  cycle.setEnvironment(e.environment);
  cycle.setObserverParams(e.observer);
}

void ObserverRun::addTo(QJsonObject& summary) const {
  summary["observer"] = observerJson();
  if (!m_truth) return;
  QJsonObject truth = summary["truth"].toObject();
  truth["contacts"] = truthContacts();
  summary["truth"] = truth;
}

std::string ObserverRun::csvHeader() const {
  std::string h;
  auto add = [&](const std::string& s) {
    if (!h.empty()) h += ',';
    h += s;
  };
  for (int j = 1; j <= m_arm.cables(); ++j) add("tension_est_N_" + std::to_string(j));
  add("tip_est_x_mm");
  add("tip_est_y_mm");
  add("tip_est_z_mm");
  for (int i = 1; i <= m_arm.joints(); ++i) {
    add("ext_torque_Nm_alpha_" + std::to_string(i));
    add("ext_torque_Nm_beta_" + std::to_string(i));
  }
  add("contact_link");
  add("contact_force_N");
  if (m_truth) {
    for (int i = 1; i <= m_arm.joints(); ++i) {
      add("alpha_true_deg_" + std::to_string(i));
      add("beta_true_deg_" + std::to_string(i));
    }
    add("feed_true_mm");
    add("tip_true_x_mm");
    add("tip_true_y_mm");
    add("tip_true_z_mm");
    add("contact_true_link");
    add("contact_true_force_N");
  }
  return h;
}

std::string ObserverRun::csvCells() const {
  std::string out;
  const observer::ObserverEstimate& e = *m_est;
  for (int j = 0; j < m_arm.cables(); ++j) cell(out, e.tension_N[j], "%.3f");
  for (int a = 0; a < 3; ++a) cell(out, 1e3 * e.tip_m[a], "%.3f");
  for (int k = 0; k < m_arm.angles(); ++k) cell(out, e.ext_torque_Nm[k], "%.5f");
  cell(out, e.contact_link, "%.0f");
  cell(out, e.contact_force_N, "%.3f");
  if (m_truth && m_last_truth) {
    for (int k = 0; k < m_arm.angles(); ++k) cell(out, m_last_truth->angles_rad[k] * kRadToDeg, "%.5f");
    cell(out, 1e3 * m_last_truth->feed_m, "%.4f");
    for (int a = 0; a < 3; ++a) cell(out, 1e3 * m_last_truth->tip_m[a], "%.4f");
    cell(out, m_true_link, "%.0f");
    cell(out, m_true_force, "%.3f");
  }
  return out.empty() ? out : out.substr(1);
}

bool ObserverRun::add(double t, const runtime::ControlCycle& cycle, const hw::ArmTruth* truth) {
  const observer::Observer& obs = cycle.observer();
  const hw::ArmReading& reading = cycle.reading();
  const double cost_us = cycle.observerCostUs();
  const bool stopped = cycle.observerStops() > 0;
  if (stopped && m_held_at < 0) m_held_at = t;
  m_est = &obs.estimate();
  m_last_truth = truth;
  observer::ObserverEvent ev;
  while (obs.takeEvent(m_seen, ev)) {
    ev.t_s = t;  // the experiment's clock (the observer's is the control time)
    m_events.push_back(ev);
  }
  if (m_est->valid) {
    m_cost_sum += cost_us;
    m_cost_max = std::max(m_cost_max, cost_us);
    ++m_cost_n;
  }
  m_true_link = 0;
  m_true_force = 0;
  if (!truth) return stopped;
  // The truth's contacts: the link with the largest force this cycle, and per link its history.
  for (int l = 0; l < truth->link_contact_force_N.size(); ++l) {
    const double f = truth->link_contact_force_N[l];
    if (f > m_true_force) {
      m_true_force = f;
      m_true_link = l;
    }
    LinkTruth& lt = m_link_truth[static_cast<std::size_t>(l)];
    if (f > 0 && lt.t_first < 0) lt.t_first = t;
    if (f >= 5.0 && lt.t_5N < 0) lt.t_5N = t;
    if (f > lt.max_force) {
      lt.max_force = f;
      lt.solid = truth->link_contact_solid[static_cast<std::size_t>(l)];
    }
  }
  if (!m_est->valid) return stopped;
  const double tip = (m_est->tip_m - truth->tip_m).squaredNorm();
  model::forwardKinematics(m_arm, reading.angles_rad, reading.feed_m, m_pose);
  m_tip_sq += tip;
  m_sensor_tip_sq += (m_pose.tip_m - truth->tip_m).squaredNorm();
  m_angle_sq += (m_est->angles_rad - truth->angles_rad).squaredNorm() / m_arm.angles();
  ++m_samples;
  for (int j = 0; j < m_arm.cables(); ++j) {
    const double d = m_est->tension_N[j] - truth->tension_N[j];
    m_tension_sq += d * d;
    m_tension_max = std::max(m_tension_max, std::abs(d));
    ++m_tension_samples;
  }
  return stopped;
}

QJsonObject ObserverRun::observerJson() const {
  QJsonArray contacts, faults, sensors;
  for (const observer::ObserverEvent& e : m_events) {
    switch (e.kind) {
      case observer::ObserverEvent::Kind::kContact:
        contacts.append(QJsonObject{{"t_s", round3(e.t_s)},
                                    {"link", e.link},
                                    {"force_N", round3(e.force_N)},
                                    {"direction", QJsonArray{round3(e.direction.x()), round3(e.direction.y()), round3(e.direction.z())}},
                                    {"expected", e.expected}});
        break;
      case observer::ObserverEvent::Kind::kCableBreak:
      case observer::ObserverEvent::Kind::kCableSlip:
      case observer::ObserverEvent::Kind::kOverTension: {
        QJsonObject f{{"t_s", round3(e.t_s)}, {"cable", e.cable + 1}, {"kind", observer::eventKindName(e.kind)},
                      {"force_N", round3(e.force_N)}};
        if (e.kind == observer::ObserverEvent::Kind::kCableSlip) f["slip_mm"] = round3(e.slip_mm);
        faults.append(f);
        break;
      }
      case observer::ObserverEvent::Kind::kSensor:
        sensors.append(QJsonObject{{"t_s", round3(e.t_s)}, {"joint", e.sensor / 2 + 1}, {"axis", e.sensor % 2 ? "beta" : "alpha"}});
        break;
    }
  }
  QJsonObject o{{"contacts", contacts}, {"cable_faults", faults}, {"sensor_disagreements", sensors},
                {"held_at_s", numberOrNull(m_held_at)}};
  if (m_truth && m_samples > 0) {
    o["estimate"] = QJsonObject{
        {"tip_rms_mm", round3(1e3 * std::sqrt(m_tip_sq / m_samples))},
        {"sensor_tip_rms_mm", round3(1e3 * std::sqrt(m_sensor_tip_sq / m_samples))},
        {"angle_rms_deg", std::round(1e5 * kRadToDeg * std::sqrt(m_angle_sq / m_samples)) / 1e5},
        {"tension_rms_N", round3(std::sqrt(m_tension_sq / std::max(1L, m_tension_samples)))},
        {"tension_max_abs_N", round3(m_tension_max)}};
  }
  if (m_cost_n > 0)
    o["cost_us"] = QJsonObject{{"mean", std::round(10 * m_cost_sum / m_cost_n) / 10}, {"max", std::round(10 * m_cost_max) / 10}};
  return o;
}

QJsonArray ObserverRun::truthContacts() const {
  QJsonArray out;
  for (std::size_t l = 0; l < m_link_truth.size(); ++l) {
    const LinkTruth& lt = m_link_truth[l];
    if (lt.t_first < 0) continue;
    const QString solid = lt.solid == hw::ArmTruth::kPushed ? QStringLiteral("push")
                          : lt.solid >= 0 && lt.solid < static_cast<int>(m_solid_names.size())
                              ? QString::fromStdString(m_solid_names[static_cast<std::size_t>(lt.solid)])
                              : QString();
    out.append(QJsonObject{{"link", static_cast<int>(l)},
                           {"solid", solid},
                           {"t_first_s", round3(lt.t_first)},
                           {"t_5N_s", numberOrNull(lt.t_5N)},
                           {"max_force_N", round3(lt.max_force)}});
  }
  return out;
}

}  // namespace cdhm::experiment
