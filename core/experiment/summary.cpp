#include "core/experiment/summary.h"

#include <QJsonArray>
#include <algorithm>
#include <cmath>
#include <optional>

#include "core/control/step_analysis.h"

namespace cdhm::experiment {
namespace {

QJsonValue optionalNumber(const std::optional<double>& v) { return v ? QJsonValue(*v) : QJsonValue(QJsonValue::Null); }

}  // namespace

QJsonObject summarizeTelemetry(const Experiment& e, const model::ArmModel& arm, const std::vector<record::TelemetryRow>& rows) {
  constexpr double kBandDeg = 0.2;   // experiments.md: settling band
  constexpr double kTailS = 0.5;     // steady error: mean over the last 0.5 s of a target
  std::vector<double> t(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) t[k] = rows[k].t_s;
  QJsonArray joints;
  for (int joint : e.movedJoints()) {
    std::vector<double> des[2], act[2];
    for (int axis = 0; axis < 2; ++axis) {
      des[axis].resize(rows.size());
      act[axis].resize(rows.size());
      for (size_t k = 0; k < rows.size(); ++k) {
        des[axis][k] = rows[k].desired_deg[2 * (joint - 1) + axis];
        act[axis][k] = rows[k].angle_deg[2 * (joint - 1) + axis];
      }
    }
    QJsonObject o{{"joint", joint}};
    o["target_alpha_deg"] = rows.empty() ? 0.0 : des[0].back();
    o["target_beta_deg"] = rows.empty() ? 0.0 : des[1].back();
    o["final_alpha_deg"] = rows.empty() ? 0.0 : act[0].back();
    o["final_beta_deg"] = rows.empty() ? 0.0 : act[1].back();
    // Every step of either axis; the joint's figures are the worst of its steps.
    QJsonArray steps;
    std::optional<double> settling;
    bool unsettled = false;
    double overshoot = 0, steady = 0;
    for (int axis = 0; axis < 2; ++axis) {
      for (const auto& s : control::analyseSteps(t, des[axis], act[axis], kBandDeg, kTailS)) {
        steps.append(QJsonObject{{"axis", axis == 0 ? "alpha" : "beta"}, {"t_s", s.t_start_s}, {"target_deg", s.target},
                                 {"rise_time_s", optionalNumber(s.rise_time_s)},
                                 {"settling_time_s", optionalNumber(s.settling_time_s)},
                                 {"overshoot_deg", s.overshoot}, {"steady_error_deg", s.steady_error},
                                 {"final_deg", s.final_value}});
        if (!s.settling_time_s) unsettled = true;
        else settling = std::max(settling.value_or(0.0), *s.settling_time_s);
        overshoot = std::max(overshoot, s.overshoot);
        steady = std::max(steady, s.steady_error);
      }
    }
    o["settling_time_s"] = unsettled ? QJsonValue(QJsonValue::Null) : optionalNumber(settling);
    o["overshoot_deg"] = overshoot;
    o["steady_error_deg"] = steady;
    const double rms_a = control::rmsError(t, des[0], act[0]), rms_b = control::rmsError(t, des[1], act[1]);
    o["rms_error_deg"] = std::sqrt(0.5 * (rms_a * rms_a + rms_b * rms_b));
    o["steps"] = steps;
    joints.append(o);
  }
  // Waveform windows: ε range of each cable in the first and the last cycle (gradual drift).
  std::optional<std::pair<double, double>> first_cycle, last_cycle;
  if (!e.waveforms.empty()) {
    const Waveform& w = e.waveforms.front();
    first_cycle = {w.start_s, w.start_s + w.period_s};
    last_cycle = {w.end_s() - w.period_s, w.end_s()};
  }
  QJsonArray cables;
  for (int j = 0; j < arm.cables(); ++j) {
    double lo = 1e300, hi = -1e300;
    int switches = 0;
    double r1lo = 1e300, r1hi = -1e300, r2lo = 1e300, r2hi = -1e300;
    for (size_t k = 0; k < rows.size(); ++k) {
      const double v = rows[k].eps_mm[j];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      if (k > 0 && rows[k].role[j] != rows[k - 1].role[j]) ++switches;
      if (first_cycle && t[k] >= first_cycle->first && t[k] < first_cycle->second) {
        r1lo = std::min(r1lo, v);
        r1hi = std::max(r1hi, v);
      }
      if (last_cycle && t[k] >= last_cycle->first && t[k] < last_cycle->second) {
        r2lo = std::min(r2lo, v);
        r2hi = std::max(r2hi, v);
      }
    }
    QJsonObject o{{"cable", j + 1}, {"joint", arm.cable_joint[j]}, {"eps_min_mm", rows.empty() ? 0 : lo},
                  {"eps_max_mm", rows.empty() ? 0 : hi}, {"eps_final_mm", rows.empty() ? 0 : rows.back().eps_mm[j]},
                  {"role_switches", switches}};
    if (first_cycle && r1hi >= r1lo && r2hi >= r2lo) {
      o["eps_range_first_cycle_mm"] = r1hi - r1lo;
      o["eps_range_last_cycle_mm"] = r2hi - r2lo;
    }
    cables.append(o);
  }
  return QJsonObject{{"joints", joints}, {"cables", cables}};
}

}  // namespace cdhm::experiment
