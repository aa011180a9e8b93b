#include "core/record/csv_recording.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/model/units.h"
#include "core/record/telemetry.h"

namespace cdhm::record {
namespace {

// Splits a CSV line at commas (no quoting in these files).
void splitCells(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(line.substr(start));
      return;
    }
    cells.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

// A JSON number, or the strings appendExact writes for the others.
bool jsonToDouble(const QJsonValue& v, double& out) {
  if (v.isDouble()) {
    out = v.toDouble();
    return true;
  }
  if (!v.isString()) return false;
  const std::string s = v.toString().toStdString();
  return parseExact(s, out);
}

// Reads the lines of a text file; the last one is flagged when no newline ends it (a recording cut
// by a crash or a kill).
struct Lines {
  std::vector<std::string> lines;
  bool last_complete = true;
};
Lines readLines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(path, "", "cannot be read");
  Lines l;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    l.lines.push_back(line);
  }
  // getline sets eof without fail on a last line without '\n'.
  in.clear();
  in.seekg(0, std::ios::end);
  const auto size = static_cast<long long>(in.tellg());
  if (size > 0) {
    in.seekg(size - 1);
    char c = 0;
    in.get(c);
    l.last_complete = c == '\n';
  }
  return l;
}

}  // namespace

QJsonObject readCsvRecordingHeader(const std::string& dir) {
  const std::string path = dir + "/header.json";
  if (!QFileInfo::exists(QString::fromStdString(path)))
    throw io::InputError(path, "", "missing: " + dir + " is not a recording directory");
  const QJsonObject h = io::readJsonObjectFile(path);
  if (h.value("format").toString() != "cdhm-recording")
    throw io::InputError(path, "format", "is not \"cdhm-recording\"");
  return h;
}

namespace {

// The cells of one telemetry line, read in order; the first bad one is remembered with its line
// and column (1-based) and what it held.
class CellReader {
 public:
  CellReader(const std::vector<std::string_view>& cells, std::string where)
      : m_cells(cells), m_where(std::move(where)) {}
  double number(bool allow_empty = false) {
    const std::string_view cell = m_cells[m_at++];
    double v = std::numeric_limits<double>::quiet_NaN();
    if (allow_empty && cell.empty()) return v;
    if (!parseExact(cell, v)) fail("\"" + std::string(cell) + "\"");
    return v;
  }
  std::string_view text() { return m_cells[m_at++]; }
  /// Marks the cell just read bad (the first one only is kept).
  void fail(const std::string& what) {
    if (m_bad) return;
    m_bad = true;
    m_bad_where = m_where + ", column " + std::to_string(m_at) + " (" + what + ")";
  }
  bool bad() const { return m_bad; }
  const std::string& badWhere() const { return m_bad_where; }

 private:
  const std::vector<std::string_view>& m_cells;
  std::string m_where;
  std::size_t m_at = 0;
  bool m_bad = false;
  std::string m_bad_where;
};

// The control cycle's columns of a format-2 row (after experiments.md's).
void readControlColumns(CellReader& in, const model::ArmModel& arm, RecordedCycle& r) {
  const int n = arm.angles(), c = arm.cables(), joints = arm.joints();
  const std::string_view state = in.text();
  if (!parseStateName(state, r.state)) in.fail("state \"" + std::string(state) + "\"");
  r.calls = std::string(in.text());
  if (r.calls.find_first_not_of("rRLTU!") != std::string::npos)
    in.fail("calls \"" + r.calls + "\": letters of rRLTU");
  const double cycle = in.number();
  r.cycle = cycle >= 0 ? static_cast<std::uint64_t>(cycle) : 0;
  r.ctl_desired_rad.resize(n);
  r.ctl_angles_rad.resize(n);
  for (int i = 0; i < joints; ++i) {
    r.ctl_desired_rad[2 * i] = in.number();
    r.ctl_angles_rad[2 * i] = in.number();
    r.ctl_desired_rad[2 * i + 1] = in.number();
    r.ctl_angles_rad[2 * i + 1] = in.number();
  }
  r.cmd_mm.resize(c);
  r.ctl_motor_m.resize(c);
  r.ctl_setpoint_m.resize(c);
  r.ctl_tension_N.resize(c);
  for (int j = 0; j < c; ++j) {
    r.cmd_mm[j] = in.number();
    r.ctl_motor_m[j] = in.number();
    r.ctl_setpoint_m[j] = in.number();
    r.ctl_tension_N[j] = in.number(true);
  }
  r.angles_rad = r.ctl_angles_rad;  // the exact values rather than the printed degrees
}

// One row: experiments.md's columns, then (exact: format 2) the control cycle's.
RecordedCycle readRow(CellReader& in, const model::ArmModel& arm, bool exact, int line_no) {
  const int n = arm.angles(), c = arm.cables(), joints = arm.joints();
  RecordedCycle r;
  r.line = line_no;
  r.desired_rad.resize(n);
  r.angles_rad.resize(n);
  r.motor_m.resize(c);
  r.eps_m.resize(c);
  r.tension_N.resize(c);
  r.roles.resize(static_cast<std::size_t>(c));
  r.t_s = in.number();
  for (int i = 0; i < joints; ++i) {
    r.desired_rad[2 * i] = in.number() * kDegToRad;
    r.angles_rad[2 * i] = in.number() * kDegToRad;
    r.desired_rad[2 * i + 1] = in.number() * kDegToRad;
    r.angles_rad[2 * i + 1] = in.number() * kDegToRad;
  }
  for (int j = 0; j < c; ++j) {
    r.motor_m[j] = in.number() / 1000;
    r.eps_m[j] = in.number() / 1000;
    const std::string_view role = in.text();
    if (role != "P" && role != "F") in.fail("role \"" + std::string(role) + "\", not P or F");
    r.roles[static_cast<std::size_t>(j)] = role == "F" ? control::CableRole::kFollower : control::CableRole::kPuller;
    r.tension_N[j] = in.number(true);
  }
  r.feed_m = in.number() / 1000;
  for (int d = 0; d < 3; ++d) r.tip_m[d] = in.number() / 1000;
  if (exact) readControlColumns(in, arm, r);
  return r;
}

// telemetry.csv into rec.rows. Returns whether it has the control cycle's columns (format 2). A
// last line cut short (by a kill) is dropped; any other bad line is refused with its place.
bool readTelemetry(Recording& rec, const std::string& dir, const model::ArmModel& arm) {
  const std::string csv = dir + "/" +
                          rec.header.value("files")
                              .toObject()
                              .value("telemetry")
                              .toString("telemetry.csv")
                              .toStdString();
  const Lines file = readLines(csv);
  if (file.lines.empty()) throw io::InputError(csv, "line 1", "empty: no telemetry header");
  const std::string base = telemetryHeader(arm), full = base + "," + recordingColumnsHeader(arm);
  bool exact = false;
  if (file.lines[0] == full)
    exact = true;
  else if (file.lines[0] != base)
    throw io::InputError(csv, "line 1",
                         "not the telemetry header of the arm \"" + arm.name + "\" (" +
                             std::to_string(arm.joints()) + " joints, " +
                             std::to_string(arm.cables()) +
                             " cables): recorded with another arm file?");
  const int n = arm.angles(), c = arm.cables();
  const std::size_t base_cells = static_cast<std::size_t>(1 + 2 * n + 4 * c + 4);
  const std::size_t cells_wanted =
      base_cells + (exact ? static_cast<std::size_t>(3 + 2 * n + 4 * c) : 0);
  std::vector<std::string_view> cells;
  rec.rows.reserve(file.lines.size());
  for (std::size_t k = 1; k < file.lines.size(); ++k) {
    const int line_no = static_cast<int>(k) + 1;
    const bool cut = k + 1 == file.lines.size() && !file.last_complete;
    const std::string where = "line " + std::to_string(line_no);
    splitCells(file.lines[k], cells);
    if (cells.size() != cells_wanted) {
      if (cut) break;  // the line a kill cut short: the only loss
      throw io::InputError(csv, where,
                           "has " + std::to_string(cells.size()) + " columns, the header " +
                               std::to_string(cells_wanted));
    }
    CellReader in(cells, where);
    RecordedCycle r = readRow(in, arm, exact, line_no);
    if (in.bad()) {
      if (cut) break;
      throw io::InputError(csv, in.badWhere(), "not a number");
    }
    rec.rows.push_back(std::move(r));
  }
  return exact;
}

// controller.jsonl: the controller's state at the start, its parameters at every change.
void readControllerLog(Recording& rec, const std::string& dir) {
  const QString ctl_name = rec.header.value("files").toObject().value("controller").toString();
  if (ctl_name.isEmpty()) return;
  const std::string path = dir + "/" + ctl_name.toStdString();
  const Lines ctl = readLines(path);
  for (std::size_t k = 0; k < ctl.lines.size(); ++k) {
    const bool cut = k + 1 == ctl.lines.size() && !ctl.last_complete;
    const std::string where = "line " + std::to_string(k + 1);
    if (ctl.lines[k].empty()) continue;
    QJsonParseError err{};
    const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(ctl.lines[k]), &err);
    if (!doc.isObject()) {
      if (cut) break;
      throw io::InputError(path, where, "not a JSON object (" + err.errorString().toStdString() + ")");
    }
    const QJsonObject o = doc.object();
    const QString kind = o.value("kind").toString();
    const double cycle = o.value("cycle").toDouble(-1);
    if (cycle < 0) throw io::InputError(path, where + ".cycle", "missing or negative");
    if (kind == "state") {
      const QJsonArray a = o.value("state").toArray();
      rec.state.resize(static_cast<std::size_t>(a.size()));
      for (qsizetype i = 0; i < a.size(); ++i)
        if (!jsonToDouble(a[i], rec.state[static_cast<std::size_t>(i)]))
          throw io::InputError(path, where + ".state[" + std::to_string(i) + "]", "not a number");
      rec.state_cycle = static_cast<std::uint64_t>(cycle);
      rec.has_controller = true;
    } else if (kind == "params") {
      RecordedParams p;
      p.cycle = static_cast<std::uint64_t>(cycle);
      p.params = controllerParamsFromJson(o.value("params").toObject(), path, where + ".params");
      rec.params.push_back(p);
    } else {
      throw io::InputError(path, where + ".kind",
                           "unknown (\"" + kind.toStdString() + "\"; known: state, params)");
    }
  }
}

}  // namespace

Recording loadCsvRecording(const std::string& dir, const QJsonObject& header, const model::ArmModel& arm) {
  Recording rec;
  rec.dir = dir;
  rec.header = header;
  const QJsonObject files = rec.header.value("files").toObject();
  rec.version = rec.header.value("version").toInt(1);
  rec.arm_file = rec.header.value("arm_file").toString().toStdString();
  rec.rate_hz = rec.header.value("rate_hz").toDouble(arm.controller.rate_hz);
  rec.source = dir + "/" + files.value("telemetry").toString("telemetry.csv").toStdString();
  if (readTelemetry(rec, dir, arm)) readControllerLog(rec, dir);
  return rec;
}

}  // namespace cdhm::record
