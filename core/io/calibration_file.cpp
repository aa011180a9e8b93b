#include "core/io/calibration_file.h"

#include <QDateTime>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <cmath>
#include <stdexcept>

#include "core/io/json_reader.h"

namespace cdhm::io {
namespace {

constexpr const char* kFormat = "cdhm-calibration";
constexpr int kVersion = 1;

const char* axisName(model::Axis a) { return a == model::Axis::kBeta ? "beta" : "alpha"; }

double nonNegative(const JsonReader& r, const char* key) {
  const double v = r.number(key);
  if (v < 0) r.fail(key, "must be >= 0, got " + std::to_string(v));
  return v;
}

int count(const JsonReader& r, const char* key, int min) {
  const int v = r.integer(key);
  if (v < min)
    r.fail(key, "must be an integer >= " + std::to_string(min) + ", got " + std::to_string(v));
  return v;
}

CalibrationSensor readSensor(const JsonReader& e, int joints) {
  CalibrationSensor s;
  s.joint = e.integer("joint");
  if (s.joint < 1 || (joints > 0 && s.joint > joints))
    e.fail("joint", joints > 0 ? "must be a joint of this arm (1.." + std::to_string(joints) +
                                     "), got " + std::to_string(s.joint)
                               : "must be >= 1, got " + std::to_string(s.joint));
  const std::string axis = e.string("axis");
  if (axis != "alpha" && axis != "beta")
    e.fail("axis", "must be \"alpha\" or \"beta\", got \"" + axis + "\"");
  s.axis = axis == "beta" ? model::Axis::kBeta : model::Axis::kAlpha;
  // Where it is wired: both or neither.
  if (e.has("board") || e.has("channel")) {
    s.board = e.integer("board");
    if (s.board < 1 || s.board > 127)
      e.fail("board", "must be a CAN node id 1..127, got " + std::to_string(s.board));
    s.channel = e.integer("channel");
    if (s.channel < 0 || s.channel >= static_cast<int>(model::kBoardChannels))
      e.fail("channel", "must be a board channel 0..3, got " + std::to_string(s.channel));
  }
  s.mapping.gain_counts_per_deg = e.number("gain_counts_per_deg");
  if (!(std::abs(s.mapping.gain_counts_per_deg) > 1e-6))
    e.fail("gain_counts_per_deg", "must be non-zero");
  s.mapping.offset_counts = e.number("offset_counts");
  s.residual_rms_deg = nonNegative(e, "residual_rms_deg");
  s.max_error_deg = nonNegative(e, "max_error_deg");
  s.resolution_deg_per_count = e.number("resolution_deg_per_count");
  if (std::abs(s.resolution_deg_per_count * std::abs(s.mapping.gain_counts_per_deg) - 1.0) > 1e-3)
    e.fail("resolution_deg_per_count",
           "must be 1 / |gain_counts_per_deg| = " +
               std::to_string(1.0 / std::abs(s.mapping.gain_counts_per_deg)));
  const std::vector<double> span = e.numbers("span_deg", 2);
  if (!(span[0] < span[1])) e.fail("span_deg", "must be [min, max] with min < max");
  s.span_min_deg = span[0];
  s.span_max_deg = span[1];
  s.points_used = count(e, "points_used", 2);
  s.points_rejected = count(e, "points_rejected", 0);
  for (const JsonReader& p : e.objects("rejected")) {
    CalibrationRejectedPoint rp;
    rp.reference_deg = p.number("reference_deg");
    rp.counts = p.number("counts");
    rp.reason = p.string("reason");
    p.finish();
    s.rejected.push_back(rp);
  }
  if (static_cast<int>(s.rejected.size()) != s.points_rejected)
    e.fail("rejected", "lists " + std::to_string(s.rejected.size()) +
                           " points, points_rejected says " + std::to_string(s.points_rejected));
  const QJsonArray flags = e.array("flags");
  for (qsizetype k = 0; k < flags.size(); ++k) {
    if (!flags[k].isString())
      throw InputError(e.file(), e.fieldPath("flags") + "[" + std::to_string(k) + "]",
                       "must be a string");
    s.flags.push_back(flags[k].toString().toStdString());
  }
  if (!e.has("usable")) e.fail("usable", "is missing");
  const bool usable = e.boolean("usable", false);
  if (usable != s.flags.empty())
    e.fail("usable", usable ? "is true but the sensor has flags: a flagged sensor is not usable"
                            : "is false but the sensor has no flags saying why");
  s.accept_poor = e.boolean("accept_poor", false);
  e.finish();
  return s;
}

}  // namespace

std::string sensorName(int joint, model::Axis axis) {
  return "joint " + std::to_string(joint) + " " + axisName(axis);
}

std::string sensorName(int index) {
  return sensorName(index / 2 + 1, index % 2 ? model::Axis::kBeta : model::Axis::kAlpha);
}

namespace {
// The whole file (`raw`, read from `path`).
CalibrationFile loadCalibration(const std::string& path, const QJsonObject& raw, int joints);
}  // namespace

CalibrationFile loadCalibrationFile(const std::string& path, int joints) {
  return loadCalibration(path, readJsonObjectFile(path), joints);
}

CalibrationFile loadCalibrationFromBytes(const std::string& name, std::string_view bytes,
                                         int joints) {
  const QByteArray json(bytes.data(), static_cast<qsizetype>(bytes.size()));
  return loadCalibration(name, parseJsonObject(name, json), joints);
}

namespace {
CalibrationFile loadCalibration(const std::string& path, const QJsonObject& raw, int joints) {
  const JsonReader root(path, raw);
  CalibrationFile f;
  f.source = path;
  if (root.string("format") != kFormat)
    root.fail("format", std::string("must be \"") + kFormat + "\"");
  if (root.integer("version") != kVersion)
    root.fail("version", "must be 1 (the only version this program reads)");
  f.date = root.string("date");
  if (!QDateTime::fromString(QString::fromStdString(f.date), Qt::ISODate).isValid())
    root.fail("date", "must be an ISO 8601 date and time such as 2024-05-01T12:00:00Z, got \"" +
                          f.date + "\"");
  f.arm = root.string("arm");
  if (f.arm.empty()) root.fail("arm", "must name the arm (the arm file's \"name\")");
  f.method = root.string("method");
  {
    const JsonReader c = root.object("criteria");
    const QJsonObject o = raw["criteria"].toObject();
    for (auto it = o.begin(); it != o.end(); ++it) {
      const std::string key = it.key().toStdString();
      f.criteria[key] = c.number(key.c_str());
    }
    c.finish();
  }
  const std::vector<JsonReader> entries = root.objects("sensors");
  if (entries.empty()) root.fail("sensors", "lists no sensor");
  std::map<int, size_t> seen;
  for (size_t k = 0; k < entries.size(); ++k) {
    CalibrationSensor s = readSensor(entries[k], joints);
    if (seen.count(s.index()))
      entries[k].fail("joint", sensorName(s.joint, s.axis) + " is listed twice (also sensors[" +
                                   std::to_string(seen[s.index()]) + "])");
    seen[s.index()] = k;
    f.sensors.push_back(std::move(s));
  }
  if (joints > 0) {
    for (int i = 0; i < 2 * joints; ++i)
      if (!seen.count(i))
        root.fail("sensors",
                  sensorName(i) + " is missing: a calibration lists every sensor of the arm");
  }
  root.finish();
  return f;
}
}  // namespace

QJsonObject calibrationToJson(const CalibrationFile& file) {
  QJsonObject criteria;
  for (const auto& [key, value] : file.criteria) criteria[QString::fromStdString(key)] = value;
  QJsonArray sensors;
  for (const CalibrationSensor& s : file.sensors) {
    QJsonObject o{{"joint", s.joint}, {"axis", axisName(s.axis)}};
    if (s.board >= 0) {
      o["board"] = s.board;
      o["channel"] = s.channel;
    }
    o["gain_counts_per_deg"] = s.mapping.gain_counts_per_deg;
    o["offset_counts"] = s.mapping.offset_counts;
    o["residual_rms_deg"] = s.residual_rms_deg;
    o["max_error_deg"] = s.max_error_deg;
    o["resolution_deg_per_count"] = s.resolution_deg_per_count;
    o["span_deg"] = QJsonArray{s.span_min_deg, s.span_max_deg};
    o["points_used"] = s.points_used;
    o["points_rejected"] = s.points_rejected;
    QJsonArray rejected;
    for (const CalibrationRejectedPoint& p : s.rejected)
      rejected.append(QJsonObject{{"reference_deg", p.reference_deg},
                                  {"counts", p.counts},
                                  {"reason", QString::fromStdString(p.reason)}});
    o["rejected"] = rejected;
    QJsonArray flags;
    for (const std::string& fl : s.flags) flags.append(QString::fromStdString(fl));
    o["usable"] = s.usable();
    o["flags"] = flags;
    if (s.accept_poor) o["accept_poor"] = true;
    sensors.append(o);
  }
  return QJsonObject{{"format", kFormat},
                     {"version", kVersion},
                     {"date", QString::fromStdString(file.date)},
                     {"arm", QString::fromStdString(file.arm)},
                     {"method", QString::fromStdString(file.method)},
                     {"criteria", criteria},
                     {"sensors", sensors}};
}

void saveCalibrationFile(const std::string& path, const CalibrationFile& file) {
  QFile f(QString::fromStdString(path));
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate))
    throw std::runtime_error(path + ": cannot be written: " + f.errorString().toStdString());
  const QByteArray bytes = QJsonDocument(calibrationToJson(file)).toJson(QJsonDocument::Indented);
  if (f.write(bytes) != bytes.size() || !f.flush())
    throw std::runtime_error(path + ": cannot be written: " + f.errorString().toStdString());
}

void applyCalibrationFile(const CalibrationFile& file, model::SensorParams& sensors) {
  // Check everything first: a refused file changes nothing.
  for (size_t k = 0; k < file.sensors.size(); ++k) {
    const CalibrationSensor& s = file.sensors[k];
    const std::string field = "sensors[" + std::to_string(k) + "]";
    if (s.index() >= static_cast<int>(sensors.calibration.size()))
      throw InputError(file.source, field + ".joint",
                       sensorName(s.joint, s.axis) + " is not a sensor of this arm (" +
                           std::to_string(sensors.calibration.size()) + " sensors)");
    if (!s.usable() && !s.accept_poor) {
      std::string why;
      for (const std::string& fl : s.flags) why += (why.empty() ? "" : "; ") + fl;
      throw InputError(
          file.source, field,
          sensorName(s.joint, s.axis) + " is flagged (" + why +
              ") and is not used: recalibrate it, or set \"accept_poor\": true on it to "
              "use it anyway");
    }
  }
  for (const CalibrationSensor& s : file.sensors)
    sensors.calibration[static_cast<size_t>(s.index())] = s.mapping;
}

void checkCalibrationAgainstBusMap(const CalibrationFile& file, const model::BusMap& map) {
  for (size_t k = 0; k < file.sensors.size(); ++k) {
    const CalibrationSensor& s = file.sensors[k];
    if (s.board < 0) continue;
    int board = -1, channel = -1;
    for (const model::BoardSpec& b : map.boards)
      for (size_t c = 0; c < b.angle.size(); ++c)
        if (b.angle[c] == s.index()) {
          board = b.node;
          channel = static_cast<int>(c);
        }
    if (board != s.board || channel != s.channel)
      throw InputError(
          file.source, "sensors[" + std::to_string(k) + "].board",
          sensorName(s.joint, s.axis) + " was calibrated on board " + std::to_string(s.board) +
              " channel " + std::to_string(s.channel) + ", the arm file reads it on " +
              (board < 0
                   ? std::string("no board")
                   : "board " + std::to_string(board) + " channel " + std::to_string(channel)) +
              ": recalibrate after rewiring");
  }
}

}  // namespace cdhm::io
