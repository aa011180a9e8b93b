#include "core/experiment/clearance_run.h"

#include <QJsonArray>
#include <cstdio>
#include <limits>

#include "core/env/path_clearance.h"
#include "core/io/json_reader.h"

namespace cdhm::experiment {

ClearanceRun::ClearanceRun(const Experiment& e, const model::ArmModel& arm)
    : m_arm(arm),
      m_source(e.source),
      m_env(*e.environment),
      m_clearance(*e.environment, arm),
      m_fixture(m_clearance, env::FixtureSettings{.margin_m = e.environment->margin_m}),
      m_use_fixture(e.fixture),
      m_min_m(std::numeric_limits<double>::infinity()) {}

void ClearanceRun::checkPath(const planning::PathExecution& exec) {
  if (!m_use_fixture) return;
  const auto issue = env::checkPathClearance(exec.planner(), exec.feedBegin(), exec.feedEnd(), m_clearance, m_env.margin_m,
                                             m_fixture.settings().tracking_m);
  if (issue) throw io::InputError(m_source, "path", issue->message);
}

void ClearanceRun::add(double t_s, const model::ArmPose& pose, const hw::ArmTruth* truth) {
  env::armBody(m_arm, pose, m_body);
  m_clearance.compute(m_body, m_last);
  if (m_last.distance_m < m_min_m) {
    m_min_m = m_last.distance_m;
    m_min_t_s = t_s;
    m_min_part = m_last.part;
    m_min_solid = m_last.solid;
  }
  if (truth && truth->contacts > 0) {
    if (m_contact_cycles == 0) m_first_contact_t_s = t_s;
    ++m_contact_cycles;
    m_max_contacts = std::max(m_max_contacts, truth->contacts);
    m_max_force_N = std::max(m_max_force_N, truth->contact_force_N);
  }
  if (m_fixture.stops() > m_stops_seen) {
    m_stops_seen = m_fixture.stops();
    m_stops.emplace_back(t_s, m_fixture.stopText());
  }
}

void ClearanceRun::noteStop(double t_s, const char* state, const char* cause) {
  if (m_stopped_t_s >= 0) return;
  m_stopped_t_s = t_s;
  m_stopped_state = state;
  m_stopped_cause = cause;
}

std::string ClearanceRun::csvCells() const {
  char cells[200];
  std::snprintf(cells, sizeof cells, "%.3f,%s,%s", m_last.distance_m * 1e3, env::partName(m_arm, m_last.part).c_str(),
                m_last.solid >= 0 ? m_env.solids[static_cast<std::size_t>(m_last.solid)].name.c_str() : "");
  return cells;
}

QJsonObject ClearanceRun::toJson() const {
  QJsonArray stops;
  for (const auto& [t, why] : m_stops) stops.append(QJsonObject{{"t_s", t}, {"reason", QString::fromStdString(why)}});
  auto name = [&](int solid) { return solid >= 0 ? QString::fromStdString(m_env.solids[static_cast<std::size_t>(solid)].name) : QString(); };
  QJsonObject out{{"environment", QString::fromStdString(m_env.name)},
                     {"margin_m", m_env.margin_m},
                     {"min_m", m_min_m},
                     {"link", QString::fromStdString(env::partName(m_arm, m_min_part))},
                     {"solid", name(m_min_solid)},
                     {"t_s", m_min_t_s},
                     {"contacts", static_cast<double>(m_contact_cycles)},
                     {"first_contact_t_s", m_first_contact_t_s},
                     {"max_simultaneous_contacts", m_max_contacts},
                     {"max_contact_force_N", m_max_force_N},
                     {"fixture", m_use_fixture},
                     {"fixture_stops", static_cast<double>(m_stops.size())},
                     {"fixture_slowed_cycles", static_cast<double>(m_fixture.slowedCycles())},
                     {"stops", stops}};
  if (m_stopped_t_s >= 0)
    out["stopped"] = QJsonObject{{"t_s", m_stopped_t_s},
                                 {"state", QString::fromStdString(m_stopped_state)},
                                 {"cause", QString::fromStdString(m_stopped_cause)}};
  return out;
}

}  // namespace cdhm::experiment
