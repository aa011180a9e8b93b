#pragma once
// An experiment's environment in a run (docs/environments.md): the clearance of the measured body
// every cycle (telemetry.csv's clearance columns, summary.json's "clearance"), the virtual fixture
// the control cycle admits its targets through, the path's clearance checked before motion, and
// the simulated arm's contacts.

#include <QJsonObject>
#include <string>
#include <utility>
#include <vector>

#include "core/env/fixture.h"
#include "core/hw/arm.h"
#include "core/planning/path_execution.h"
#include "core/experiment/experiment.h"

namespace cdhm::experiment {

class ClearanceRun {
 public:
  /// For an experiment with an environment (e.environment set).
  ClearanceRun(const Experiment& e, const model::ArmModel& arm);

  /// The fixture for ControlCycle::setFixture, or null when the experiment turns it off.
  env::Fixture* fixture() { return m_use_fixture ? &m_fixture : nullptr; }
  /// Refuses (io::InputError naming the experiment's `path`) a path whose body comes within the
  /// margin anywhere on its feed range. Nothing when the fixture is off: the run is forced.
  void checkPath(const planning::PathExecution& exec);
  /// One cycle: the clearance of the body at `pose` (the measured angles and feed), the truth's
  /// contacts, and the fixture's stop if it made one.
  void add(double t_s, const model::ArmPose& pose, const hw::ArmTruth* truth);

  /// The arm left Running at `t_s` (the first call counts): summary.json's "stopped".
  void noteStop(double t_s, const char* state, const char* cause);
  /// telemetry.csv's further columns, after its header and after each row (no leading comma).
  static const char* csvHeader() { return "clearance_mm,clearance_link,clearance_solid"; }
  std::string csvCells() const;
  /// summary.json's "clearance".
  QJsonObject toJson() const;
  const env::ClearanceResult& last() const { return m_last; }

 private:
  const model::ArmModel& m_arm;
  const std::string m_source;  // the experiment file, which the path refusal names
  const env::Environment& m_env;
  env::Clearance m_clearance;
  env::Fixture m_fixture;
  bool m_use_fixture = true;
  env::ArmBody m_body;
  env::ClearanceResult m_last;
  double m_min_m = 0, m_min_t_s = -1;
  int m_min_part = -1, m_min_solid = -1;
  long m_contact_cycles = 0;
  int m_max_contacts = 0;
  double m_max_force_N = 0, m_first_contact_t_s = -1;
  std::uint64_t m_stops_seen = 0;
  std::vector<std::pair<double, std::string>> m_stops;
  double m_stopped_t_s = -1;
  std::string m_stopped_state, m_stopped_cause;
};

}  // namespace cdhm::experiment
