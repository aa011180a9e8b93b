// loadMcapRecording (mcap_recording.h): an MCAP recording back into a Recording, as loadRecording
// reads telemetry.csv and controller.jsonl.

#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <cmath>
#include <fstream>
#include <limits>

#include "core/io/json_reader.h"
#include "core/record/mcap_recording.h"

namespace cdhm::record {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One message's JSON, with what is wrong named by its topic and index.
class MessageReader {
 public:
  MessageReader(const std::string& path, const std::string& topic, std::size_t index,
                const std::string& data)
      : m_path(path), m_where(topic + " message " + std::to_string(index + 1)) {
    QJsonParseError err{};
    const QJsonDocument doc = QJsonDocument::fromJson(
        QByteArray::fromRawData(data.data(), static_cast<qsizetype>(data.size())), &err);
    if (!doc.isObject()) fail("", "not a JSON object (" + err.errorString().toStdString() + ")");
    m_o = doc.object();
  }
  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw io::InputError(m_path, m_where + (field.empty() ? "" : "." + field), why);
  }
  double number(const char* key) const {
    const QJsonValue v = m_o.value(key);
    if (!v.isDouble()) fail(key, "missing or not a number");
    return v.toDouble();
  }
  std::uint64_t cycle() const {
    const double c = number("cycle");
    if (c < 0 || c != std::floor(c) || c > 9.007199254740992e15)
      fail("cycle", "not a cycle number");
    return static_cast<std::uint64_t>(c);
  }
  std::string string(const char* key) const {
    const QJsonValue v = m_o.value(key);
    if (!v.isString()) fail(key, "missing or not a string");
    return v.toString().toStdString();
  }
  bool boolean(const char* key) const {
    const QJsonValue v = m_o.value(key);
    if (!v.isBool()) fail(key, "missing or not true/false");
    return v.toBool();
  }
  /// An array of `n` numbers (null: NaN).
  Eigen::VectorXd numbers(const char* key, int n) const {
    const QJsonValue v = m_o.value(key);
    if (!v.isArray()) fail(key, "missing or not an array");
    const QJsonArray a = v.toArray();
    if (a.size() != n)
      fail(key, "has " + std::to_string(a.size()) + " values, the arm " + std::to_string(n) +
                    ": recorded with another arm file?");
    Eigen::VectorXd out(n);
    for (int k = 0; k < n; ++k) {
      if (a[k].isNull())
        out[k] = kNaN;
      else if (a[k].isDouble())
        out[k] = a[k].toDouble();
      else
        fail(std::string(key) + "[" + std::to_string(k) + "]", "not a number");
    }
    return out;
  }
  const QJsonObject& object() const { return m_o; }

 private:
  const std::string& m_path;
  std::string m_where;
  QJsonObject m_o;
};

QJsonObject headerOf(const io::mcap::File& f, const std::string& path) {
  for (const io::mcap::Metadata& m : f.metadata) {
    if (m.name != "cdhm.recording") continue;
    const auto it = m.values.find("header_json");
    if (it == m.values.end())
      throw io::InputError(path, "metadata cdhm.recording", "has no header_json");
    QJsonParseError err{};
    const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(it->second), &err);
    if (!doc.isObject())
      throw io::InputError(path, "metadata cdhm.recording.header_json",
                           "not a JSON object (" + err.errorString().toStdString() + ")");
    const QJsonObject h = doc.object();
    if (h.value("format").toString() != "cdhm-recording")
      throw io::InputError(path, "metadata cdhm.recording.header_json.format",
                           "is not \"cdhm-recording\"");
    return h;
  }
  throw io::InputError(path, "metadata",
                       "no cdhm.recording record: not a recording of this program");
}

// The /arm/cables, /arm/tip or /arm/state message of the cycle `r` (its /arm/joints read):
// `parts` counts what of the cycle was read, `origin` and `zero` the references last given.
void readPart(const MessageReader& in, const std::string& t, int c, RecordedCycle& r, int& parts,
              Eigen::VectorXd& origin, Eigen::VectorXd& zero) {
  if (t == "/arm/cables") {
    if (parts != 1) in.fail("", "out of order: /arm/cables follows /arm/joints");
    r.motor_m = in.numbers("motor_m", c);
    if (in.object().contains("motor_origin_m")) {
      origin = in.numbers("motor_origin_m", c);
      zero = in.numbers("setpoint_zero_m", c);
    }
    if (origin.size() != c) in.fail("motor_origin_m", "missing in the first message");
    r.ctl_motor_m = r.motor_m + origin;
    r.eps_m = in.numbers("eps_m", c);
    const std::string roles = in.string("role");
    if (roles.size() != static_cast<std::size_t>(c) ||
        roles.find_first_not_of("PF") != std::string::npos)
      in.fail("role", "\"" + roles + "\": one P or F per cable");
    for (char ch : roles)
      r.roles.push_back(ch == 'F' ? control::CableRole::kFollower : control::CableRole::kPuller);
    r.tension_N = in.object().value("tension_N").isNull() ? Eigen::VectorXd::Constant(c, kNaN)
                                                          : in.numbers("tension_N", c);
    r.ctl_tension_N = in.boolean("pretension") ? r.tension_N : Eigen::VectorXd::Constant(c, kNaN);
    r.ctl_setpoint_m = in.numbers("setpoint_m", c);
    r.cmd_mm = (r.ctl_setpoint_m - zero) * 1000.0;
    parts = 2;
  } else if (t == "/arm/tip") {
    if (parts != 2) in.fail("", "out of order: /arm/tip follows /arm/cables");
    const QJsonObject p = in.object().value("pose").toObject().value("position").toObject();
    for (int d = 0; d < 3; ++d) {
      const QJsonValue v = p.value(QString(QChar('x' + d)));
      if (!v.isDouble())
        in.fail(std::string("pose.position.") + char('x' + d), "missing or not a number");
      r.tip_m[d] = v.toDouble();
    }
    r.feed_m = in.number("feed_m");
    parts = 3;
  } else {
    if (parts != 3) in.fail("", "out of order: /arm/state follows /arm/tip");
    const std::string state = in.string("state");
    if (!parseStateName(state, r.state)) in.fail("state", "unknown state \"" + state + "\"");
    r.calls = in.string("calls");
    if (r.calls.find_first_not_of("rRLTU!") != std::string::npos)
      in.fail("calls", "\"" + r.calls + "\": letters of rRLTU");
    parts = 4;
  }
}

}  // namespace

bool isMcapFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  return in.read(magic, 8) && std::string_view(magic, 8) == std::string_view("\x89MCAP0\r\n", 8);
}

QJsonObject readMcapRecordingHeader(const std::string& path) {
  return headerOf(io::mcap::readFile(path), path);
}

Recording loadMcapRecording(const std::string& path, const model::ArmModel& arm) {
  return mcapRecordingOf(io::mcap::readFile(path), path, arm);
}

Recording mcapRecordingOf(const io::mcap::File& f, const std::string& path,
                          const model::ArmModel& arm) {
  Recording rec;
  rec.dir = QFileInfo(QString::fromStdString(path)).absolutePath().toStdString();
  rec.header = headerOf(f, path);
  rec.version = kRecordingFormatVersion;
  rec.source = path;
  rec.exact = false;
  rec.arm_file = rec.header.value("arm_file").toString().toStdString();
  rec.rate_hz = rec.header.value("rate_hz").toDouble(arm.controller.rate_hz);
  std::map<std::uint16_t, std::string> topic;
  for (const char* t : {"/arm/joints", "/arm/cables", "/arm/tip", "/arm/state"}) {
    const io::mcap::Channel* c = f.channel(t);
    if (!c)
      throw io::InputError(path, std::string("channel ") + t,
                           "missing: not a recording of this program");
    if (c->message_encoding != "json")
      throw io::InputError(path, std::string("channel ") + t,
                           "encoding \"" + c->message_encoding + "\", not json");
  }
  for (const auto& [id, c] : f.channels) topic[id] = c.topic;
  const int n = arm.angles(), c = arm.cables();
  std::map<std::string, std::size_t> counts;
  // The parts of a cycle come in the writer's order: joints, cables, tip, state.
  int parts = 4;                 // of rows.back()
  Eigen::VectorXd origin, zero;  // the references /arm/cables last gave
  for (const io::mcap::Message& m : f.messages) {
    const std::string& t = topic[m.channel_id];
    const std::size_t index = counts[t]++;
    if (t == "/arm/joints") {
      const MessageReader in(path, t, index, m.data);
      if (parts != 4 && !rec.rows.empty())
        in.fail("", "cycle " + std::to_string(rec.rows.back().cycle) + " is incomplete");
      RecordedCycle r;
      r.line = static_cast<int>(rec.rows.size()) + 1;
      r.t_s = in.number("t_s");
      r.cycle = in.cycle();
      r.desired_rad = in.numbers("desired_rad", n);
      r.angles_rad = in.numbers("measured_rad", n);
      r.ctl_angles_rad = r.angles_rad;
      r.ctl_desired_rad = in.numbers("controller_desired_rad", n);
      rec.rows.push_back(std::move(r));
      parts = 1;
      continue;
    }
    if (t == "/arm/controller_params") {
      const MessageReader in(path, t, index, m.data);
      RecordedParams p;
      p.cycle = in.cycle();
      p.params = controllerParamsFromJson(in.object().value("params").toObject(), path,
                                          t + " message " + std::to_string(index + 1) + ".params");
      rec.params.push_back(p);
      continue;
    }
    if (t == "/arm/controller_state") {
      const MessageReader in(path, t, index, m.data);
      rec.state_cycle = in.cycle();
      const Eigen::VectorXd s =
          in.numbers("state", static_cast<int>(in.object().value("state").toArray().size()));
      rec.state.assign(s.data(), s.data() + s.size());
      rec.has_controller = true;
      continue;
    }
    if (t != "/arm/cables" && t != "/arm/tip" && t != "/arm/state")
      continue;  // scene, events, URDF
    const MessageReader in(path, t, index, m.data);
    const std::uint64_t cycle = in.cycle();
    if (rec.rows.empty() || rec.rows.back().cycle != cycle || parts == 4)
      in.fail("cycle",
              "cycle " + std::to_string(cycle) + " without its /arm/joints message before it");
    RecordedCycle& r = rec.rows.back();
    readPart(in, t, c, r, parts, origin, zero);
  }
  // A file cut short may end within a cycle: that cycle is dropped (the CSV's last line alike).
  if (parts != 4 && !rec.rows.empty()) {
    if (f.complete)
      throw io::InputError(path, "cycle " + std::to_string(rec.rows.back().cycle), "is incomplete");
    rec.rows.pop_back();
  }
  if (!f.complete) rec.header["mcap_cut"] = QString::fromStdString(f.cut);
  return rec;
}

}  // namespace cdhm::record
