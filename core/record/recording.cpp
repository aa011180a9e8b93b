#include "core/record/recording.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/model/units.h"

namespace cdhm::record {

std::string recordingColumnsHeader(const model::ArmModel& arm) {
  std::string h = "state,calls,cycle";
  for (int i = 1; i <= arm.joints(); ++i) {
    const std::string n = std::to_string(i);
    h += ",ctl_alpha_des_rad_" + n + ",ctl_alpha_rad_" + n + ",ctl_beta_des_rad_" + n +
         ",ctl_beta_rad_" + n;
  }
  for (int j = 1; j <= arm.cables(); ++j) {
    const std::string n = std::to_string(j);
    h += ",cmd_mm_" + n + ",ctl_motor_m_" + n + ",ctl_setpoint_m_" + n + ",ctl_tension_N_" + n;
  }
  return h;
}

void appendExact(std::string& s, double v) {
  s += ',';
  if (std::isnan(v)) {
    s += "nan";
    return;
  }
  if (std::isinf(v)) {
    s += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32];
  // Without a precision, to_chars writes the shortest form that reads back as exactly `v`.
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

bool parseExact(std::string_view text, double& out) {
  if (text == "nan") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (text == "inf" || text == "-inf") {
    out = text[0] == '-' ? -std::numeric_limits<double>::infinity()
                         : std::numeric_limits<double>::infinity();
    return true;
  }
  if (text.empty()) return false;
  const char* first = text.data();
  if (*first == '+') ++first;
  const auto r = std::from_chars(first, text.data() + text.size(), out);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

QJsonObject controllerParamsToJson(const model::ControllerParams& p) {
  QJsonObject o{{"type", QString::fromStdString(io::controllerTypeName(p.type))}};
  model::forEachField(p, [&](const model::ControllerField& f, double v) { o[f.key] = v; });
  return o;
}

model::ControllerParams controllerParamsFromJson(const QJsonObject& o, const std::string& file,
                                                 const std::string& field) {
  const io::JsonReader r(file, o, field);
  model::ControllerParams p;
  const std::string type = r.string("type");
  if (!io::parseControllerType(type, p.type)) r.fail("type", "unknown controller \"" + type + "\"");
  model::forEachField(p, [&](const model::ControllerField& f, double& v) { v = r.number(f.key); });
  r.finish();
  return p;
}

bool parseStateName(std::string_view name, runtime::State& out) {
  for (runtime::State s : {runtime::State::kDisconnected, runtime::State::kConnected, runtime::State::kPretensioning, runtime::State::kReady,
                  runtime::State::kRunning, runtime::State::kHolding, runtime::State::kFault, runtime::State::kEStopped})
    if (name == runtime::stateName(s)) {
      out = s;
      return true;
    }
  return false;
}

const model::ControllerParams* Recording::paramsAt(std::uint64_t cycle) const {
  const model::ControllerParams* p = nullptr;
  for (const RecordedParams& rp : params) {
    if (rp.cycle > cycle) break;
    p = &rp.params;
  }
  return p;
}

void snapshotOf(const RecordedCycle& row, runtime::ArmSnapshot& s) {
  s.t_s = row.t_s;
  s.state = row.state;
  s.desired_rad = row.desired_rad;
  s.angles_rad = row.angles_rad;
  s.motor_m = row.motor_m;
  s.eps_m = row.eps_m;
  s.tension_N = row.tension_N;
  s.roles = row.roles;
  s.feed_m = row.feed_m;
  s.tip_m = row.tip_m;
  s.fault = {};
  s.path = {};
}

}  // namespace cdhm::record
