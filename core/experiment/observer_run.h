#pragma once
// The observer's part of an experiment run (design/observer.md): its telemetry columns, the
// events it decided, its estimates against the simulated arm's truth, and the truth's contacts,
// for summary.json's `observer` and `truth` sections.

#include <QJsonArray>
#include <QJsonObject>
#include <string>
#include <vector>

#include "core/experiment/experiment.h"
#include "core/hw/arm.h"
#include "core/model/arm_model.h"
#include "core/model/kinematics.h"
#include "core/observer/observer.h"
#include "core/runtime/control_cycle.h"

namespace cdhm::env {
struct Environment;
}

namespace cdhm::experiment {

class ObserverRun {
 public:
  /// For `e` on `hw`: the truth's contacts name the simulated arm's solids in its order (the
  /// environment's, then the hidden obstacles). Gives `cycle` the experiment's observer settings
  /// and known solids.
  ObserverRun(const Experiment& e, const model::ArmModel& arm, const hw::Arm& hw, runtime::ControlCycle& cycle);

  /// telemetry.csv's observer columns (design/observer.md), after the recording's own.
  std::string csvHeader() const;
  /// This cycle's cells, in csvHeader()'s order.
  std::string csvCells() const;

  /// After each cycle of the experiment (t: its clock): the estimate, the events decided, the
  /// truth, the observer's cost. Whether the observer has stopped the arm (a result: the run goes on).
  bool add(double t, const runtime::ControlCycle& cycle, const hw::ArmTruth* truth);

  /// summary.json's `observer`, and `truth.contacts` where the arm has truth.
  void addTo(QJsonObject& summary) const;

 private:
  const model::ArmModel& m_arm;
  bool m_truth;
  std::vector<std::string> m_solid_names;
  std::uint64_t m_seen = 0;
  std::vector<observer::ObserverEvent> m_events;
  double m_held_at = -1;  // the experiment's time the observer stopped the arm, or −1
  // The estimate against the truth (sums of squares).
  double m_tip_sq = 0, m_sensor_tip_sq = 0, m_angle_sq = 0, m_tension_sq = 0, m_tension_max = 0;
  long m_samples = 0, m_tension_samples = 0;
  double m_cost_sum = 0, m_cost_max = 0;
  long m_cost_n = 0;
  model::ArmPose m_pose;
  // Truth contacts per link.
  struct LinkTruth {
    double t_first = -1, t_5N = -1, max_force = 0;
    int solid = -1;
  };
  std::vector<LinkTruth> m_link_truth;
  // This cycle, for csvCells.
  QJsonObject observerJson() const;
  QJsonArray truthContacts() const;
  const observer::ObserverEstimate* m_est = nullptr;
  const hw::ArmTruth* m_last_truth = nullptr;
  int m_true_link = 0;
  double m_true_force = 0;
};

}  // namespace cdhm::experiment
