#include "core/record/replay.h"

#include <QJsonArray>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/control/cable_controller.h"
#include "core/io/arm_file.h"
#include "core/io/json_reader.h"

namespace cdhm::record {
namespace {

// The keys --gains takes: the replayable fields of model::forEachField by their file names, and
// before the α and β dead zones the arm file's pair name, which sets both.
struct GainKey {
  std::string name;
  const char* alias;  // or nullptr
  bool may_be_negative;
};

const std::vector<GainKey>& keyTable() {
  static const std::vector<GainKey> keys = [] {
    std::vector<GainKey> v;
    const model::ControllerParams names_only;
    model::forEachField(names_only, [&](const model::ControllerField& f, double) {
      if (!f.replayable) return;
      if (f.file_pair && f.pair_index == 0) v.push_back({f.file_pair, nullptr, f.may_be_negative});
      v.push_back({f.file_key, f.alias, f.may_be_negative});
    });
    return v;
  }();
  return keys;
}

const GainKey* findKey(const std::string& name) {
  for (const GainKey& k : keyTable())
    if (name == k.name || (k.alias && name == k.alias)) return &k;
  return nullptr;
}

// Sets the field(s) a key of keyTable() names, from the key's unit.
void setGain(model::ControllerParams& p, const std::string& name, double value) {
  model::forEachField(p, [&](const model::ControllerField& f, double& out) {
    if (name == f.file_key || (f.file_pair && name == f.file_pair)) out = value * f.file_scale;
  });
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

bool bitEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index j = 0; j < a.size(); ++j)
    if (!(a[j] == b[j]) && !(std::isnan(a[j]) && std::isnan(b[j]))) return false;
  return true;
}

}  // namespace

const std::vector<std::string>& gainKeys() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const GainKey& k : keyTable()) v.push_back(k.name);
    return v;
  }();
  return names;
}

void ParamOverrides::apply(model::ControllerParams& p) const {
  if (type) p.type = *type;
  for (const auto& [key, value] : values)
    if (const GainKey* k = findKey(key)) setGain(p, k->name, value);
}

QJsonObject ParamOverrides::toJson() const {
  QJsonObject o;
  if (type) o["type"] = QString::fromStdString(io::controllerTypeName(*type));
  for (const auto& [key, value] : values) o[QString::fromStdString(key)] = value;
  return o;
}

bool parseGains(const std::string& text, ParamOverrides& out, std::string& error) {
  std::string known;
  for (const GainKey& k : keyTable()) known += (known.empty() ? "" : ", ") + k.name;
  std::size_t start = 0;
  int item = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string part =
        trimmed(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    ++item;
    const std::string where = "item " + std::to_string(item) + " \"" + part + "\"";
    const std::size_t eq = part.find('=');
    if (part.empty() || eq == std::string::npos || eq == 0 || eq + 1 == part.size()) {
      error = where + ": expected KEY=VALUE (e.g. k_theta=3,k_eps=5)";
      return false;
    }
    const std::string key = trimmed(part.substr(0, eq)), value = trimmed(part.substr(eq + 1));
    const GainKey* k = findKey(key);
    if (!k) {
      error = where + ": unknown key \"" + key + "\" (known: " + known +
              "; k_theta and k_eps for short)";
      return false;
    }
    double v = 0;
    if (!parseExact(value, v) || !std::isfinite(v)) {
      error = where + ": \"" + value + "\" is not a finite number";
      return false;
    }
    if (v < 0 && !k->may_be_negative) {
      error = where + ": " + k->name + " must be >= 0";
      return false;
    }
    out.values.emplace_back(k->name, v);
    if (comma == std::string::npos) return true;
    start = comma + 1;
  }
}

ReplayResult replayController(const Recording& rec, const model::ArmModel& arm,
                              const ParamOverrides& overrides) {
  const std::string csv = rec.dir + "/telemetry.csv", ctl = rec.dir + "/controller.jsonl";
  if (rec.version < 2 || rec.rows.empty() || rec.rows.front().ctl_motor_m.size() == 0)
    throw io::InputError(
        csv, "",
        "has no controller columns (ctl_*: recording format 2): it can be shown, not replayed");
  if (!rec.has_controller)
    throw io::InputError(ctl, "", "has no controller state: the recording cannot be replayed");
  control::CableController controller(arm, arm.controller);
  if (rec.state.size() != controller.stateSize())
    throw io::InputError(
        ctl, "state",
        "has " + std::to_string(rec.state.size()) + " values, this arm's controller " +
            std::to_string(controller.stateSize()) + " (another arm or program version?)");
  const model::ControllerParams* first = rec.paramsAt(rec.state_cycle);
  if (!first)
    throw io::InputError(
        ctl, "", "has no controller parameters for cycle " + std::to_string(rec.state_cycle));
  // The replay starts right after the cycle whose state was recorded.
  std::size_t start = rec.rows.size();
  for (std::size_t k = 0; k < rec.rows.size(); ++k)
    if (rec.rows[k].cycle == rec.state_cycle) {
      start = k + 1;
      break;
    }
  if (start > rec.rows.size())
    throw io::InputError(
        ctl, "state",
        "is of cycle " + std::to_string(rec.state_cycle) + ", which telemetry.csv does not have");

  ReplayResult result;
  result.first_row = start;
  result.recorded_params = *first;
  model::ControllerParams recorded = *first, used = *first;
  overrides.apply(used);
  result.replay_params = used;
  controller.setParams(used);
  controller.restoreState(rec.state);
  const double dt = 1.0 / rec.rate_hz;  // the control loop's period, computed as it does
  const std::size_t rows = rec.rows.size();
  result.setpoint_m.resize(rows);
  result.zero_m.resize(rows);
  result.computed.assign(rows, 0);
  for (std::size_t k = 0; k < start; ++k) {
    result.setpoint_m[k] = rec.rows[k].ctl_setpoint_m;
    result.zero_m[k] = rec.rows[k].ctl_setpoint_m - rec.rows[k].cmd_mm / 1000.0;
  }
  for (std::size_t k = start; k < rows; ++k) {
    const RecordedCycle& row = rec.rows[k];
    const RecordedCycle& prev = rec.rows[k - 1];
    if (row.cycle != prev.cycle + 1) result.gaps.emplace_back(k, row.cycle - prev.cycle - 1);
    // More calls in one cycle than a row holds ('!'): not all of them are on record.
    else if (row.calls.find('!') != std::string::npos)
      result.gaps.emplace_back(k, 0);
    // The parameters the recorded controller had this cycle (set before its step), overridden.
    if (const model::ControllerParams* p = rec.paramsAt(row.cycle); p && !(*p == recorded)) {
      recorded = *p;
      used = *p;
      overrides.apply(used);
      controller.setParams(used);
    }
    // The recorded calls, in their order, on the recorded inputs.
    char last = 0;
    for (char call : row.calls) {
      switch (call) {
        case 'r':
          controller.resync(prev.ctl_motor_m);
          break;
        case 'R':
          controller.resync(row.ctl_motor_m);
          break;
        case 'L':
          controller.latch(row.ctl_angles_rad, row.ctl_motor_m);
          last = call;
          break;
        case 'T':
          controller.setPretensionRate(rec.header.value("pretension_rate_per_s").toDouble(control::kPretensionRatePerS));
          controller.updatePretension(dt, row.ctl_angles_rad, row.ctl_desired_rad, row.ctl_motor_m,
                                      row.ctl_tension_N, arm.cable.pretension_N);
          last = call;
          break;
        case 'U':
          controller.update(dt, row.ctl_angles_rad, row.ctl_desired_rad, row.ctl_motor_m);
          last = call;
          break;
        default:
          break;
      }
    }
    // The cycle sent the controller's setpoints after a pretension or control cycle; otherwise
    // (a latch last, a hold, a fault, no call) positions it measured, whatever the gains.
    const bool computed = last == 'T' || last == 'U';
    result.setpoint_m[k] = computed ? controller.setpoints() : row.ctl_setpoint_m;
    result.zero_m[k] = controller.motorZero();
    result.computed[k] = computed ? 1 : 0;
  }
  return result;
}

QJsonObject replaySummary(const Recording& rec, const model::ArmModel& arm,
                          const ParamOverrides& overrides, const ReplayResult& r) {
  const int c = arm.cables();
  std::vector<double> sum2(static_cast<std::size_t>(c), 0.0),
      max_abs(static_cast<std::size_t>(c), 0.0);
  std::size_t replayed = 0, identical = 0;
  for (std::size_t k = 0; k < rec.rows.size(); ++k) {
    if (!r.computed[k]) continue;
    ++replayed;
    const Eigen::VectorXd& a = r.setpoint_m[k];
    const Eigen::VectorXd& b = rec.rows[k].ctl_setpoint_m;
    if (bitEqual(a, b)) ++identical;
    for (int j = 0; j < c; ++j) {
      const double d = (a[j] - b[j]) * 1000;
      sum2[static_cast<std::size_t>(j)] += d * d;
      max_abs[static_cast<std::size_t>(j)] =
          std::max(max_abs[static_cast<std::size_t>(j)], std::abs(d));
    }
  }
  QJsonArray cables;
  double total2 = 0, worst = 0;
  for (int j = 0; j < c; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const double rms = replayed ? std::sqrt(sum2[u] / static_cast<double>(replayed)) : 0.0;
    total2 += sum2[u];
    worst = std::max(worst, max_abs[u]);
    cables.append(QJsonObject{{"cable", j + 1},
                              {"joint", arm.cable_joint[u]},
                              {"rms_diff_mm", rms},
                              {"max_abs_diff_mm", max_abs[u]}});
  }
  QJsonArray gaps;
  for (const auto& [row, missing] : r.gaps)
    gaps.append(QJsonObject{{"line", rec.rows[row].line},
                            {"cycles_missing", static_cast<double>(missing)}});
  QJsonObject o{
      {"recording", QString::fromStdString(rec.dir)},
      {"read_from", QString::fromStdString(rec.source)},
      {"inputs", rec.exact ? "exact (telemetry.csv, controller.jsonl)"
                           : "to 1e-10 (an MCAP file: a replay is not bit for bit; docs/mcap.md)"},
      {"arm_file", QString::fromStdString(arm.source)},
      {"rows", static_cast<double>(rec.rows.size())},
      {"first_replayed_line", r.first_row < rec.rows.size() ? rec.rows[r.first_row].line : 0},
      {"replayed_rows", static_cast<double>(replayed)},
      {"identical_rows", static_cast<double>(identical)},
      {"identical", replayed > 0 && identical == replayed && r.gaps.empty()},
      {"rms_diff_mm", replayed ? std::sqrt(total2 / (static_cast<double>(replayed) * c)) : 0.0},
      {"max_abs_diff_mm", worst},
      {"controller", QJsonObject{{"recorded", controllerParamsToJson(r.recorded_params)},
                                 {"replayed", controllerParamsToJson(r.replay_params)},
                                 {"overrides", overrides.toJson()}}},
      {"cables", cables},
      {"gaps", gaps}};
  return o;
}

bool writeReplayCsv(const std::string& path, const Recording& rec, const ReplayResult& r,
                    std::string& error) {
  std::ofstream out(path, std::ios::out | std::ios::trunc);
  if (!out) {
    error = path + ": cannot be written";
    return false;
  }
  const int c = static_cast<int>(r.setpoint_m.empty() ? 0 : r.setpoint_m.front().size());
  out << "t_s,state,calls,replayed";
  for (int j = 1; j <= c; ++j) out << ",cmd_mm_" << j << ",replay_cmd_mm_" << j << ",diff_mm_" << j;
  out << '\n';
  std::string line;
  char buf[64];
  for (std::size_t k = 0; k < rec.rows.size(); ++k) {
    const RecordedCycle& row = rec.rows[k];
    std::snprintf(buf, sizeof buf, "%.6f", row.t_s);
    line = buf;
    line += ',';
    line += runtime::stateName(row.state);
    line += ',';
    line += row.calls;
    line += r.computed[k] ? ",1" : ",0";
    for (int j = 0; j < c; ++j) {
      const double zero = r.zero_m[k][j];
      std::snprintf(buf, sizeof buf, ",%.10g,%.10g,%.10g", (row.ctl_setpoint_m[j] - zero) * 1000,
                    (r.setpoint_m[k][j] - zero) * 1000,
                    (r.setpoint_m[k][j] - row.ctl_setpoint_m[j]) * 1000);
      line += buf;
    }
    out << line << '\n';
  }
  out.close();
  if (!out) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace cdhm::record
