#include "core/io/path_file.h"

#include <QFile>
#include <QJsonDocument>
#include <QSaveFile>

namespace cdhm::io {
namespace {

constexpr const char* kFormat = "cdhm-path";
constexpr int kVersion = 1;

Eigen::Vector3d vector3(const JsonReader& r, const char* key) {
  const std::vector<double> v = r.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

std::optional<Eigen::Vector3d> tangent(const JsonReader& r, const char* key, std::optional<Eigen::Vector3d> fallback) {
  if (!r.has(key)) return fallback;
  if (r.array(key).isEmpty()) r.fail(key, "must be [x, y, z] or null");
  return vector3(r, key);
}

QJsonArray toJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

planning::PathSpec parsePathJson(const std::string& name, const QByteArray& bytes) {
  QJsonParseError err{};
  const QJsonDocument doc = QJsonDocument::fromJson(bytes, &err);
  if (err.error != QJsonParseError::NoError)
    throw InputError(name, "", "malformed JSON at offset " + std::to_string(err.offset) + ": " + err.errorString().toStdString());
  if (!doc.isObject()) throw InputError(name, "", "must be a JSON object");
  QJsonObject root = doc.object();
  // null tangents mean "natural end": read them before the reader sees them as missing arrays.
  const bool start_null = root.contains("start_tangent") && root["start_tangent"].isNull();
  const bool end_null = root.contains("end_tangent") && root["end_tangent"].isNull();
  if (start_null) root.remove("start_tangent");
  if (end_null) root.remove("end_tangent");
  const JsonReader r(name, root);
  if (r.string("format") != kFormat) r.fail("format", std::string("must be \"") + kFormat + "\"");
  if (r.integer("version") != kVersion) r.fail("version", "version " + std::to_string(r.integer("version")) + " is not known (this program reads 1)");
  if (r.has("notes")) r.string("notes");  // free text for people
  planning::PathSpec spec;
  const QJsonArray pts = r.array("waypoints_m");
  for (qsizetype k = 0; k < pts.size(); ++k) {
    const QJsonArray xyz = pts[k].toArray();
    if (!pts[k].isArray() || xyz.size() != 3 || !xyz[0].isDouble() || !xyz[1].isDouble() || !xyz[2].isDouble())
      throw InputError(name, "waypoints_m[" + std::to_string(k) + "]", "must be [x, y, z] in metres");
    spec.waypoints_m.emplace_back(xyz[0].toDouble(), xyz[1].toDouble(), xyz[2].toDouble());
  }
  if (r.has("markers"))
    for (const JsonReader& m : r.objects("markers")) {
      spec.markers.push_back({m.string("name"), m.integer("waypoint")});
      m.finish();
    }
  spec.start_tangent = start_null ? std::nullopt : tangent(r, "start_tangent", Eigen::Vector3d::UnitX());
  spec.end_tangent = end_null ? std::nullopt : tangent(r, "end_tangent", std::nullopt);
  r.finish();
  if (const auto problem = planning::findPathSpecProblem(spec)) {
    try {
      planning::throwPathSpecProblem(*problem);
    } catch (const planning::PathError& e) {
      throw InputError(name, e.where(), e.reason());
    }
  }
  return spec;
}

planning::PathSpec loadPathFile(const std::string& path) {
  QFile f(QString::fromStdString(path));
  if (!f.open(QIODevice::ReadOnly)) throw InputError(path, "", "cannot be read: " + f.errorString().toStdString());
  return parsePathJson(path, f.readAll());
}

void savePathFile(const std::string& path, const planning::PathSpec& spec) {
  QJsonArray pts, markers;
  for (const Eigen::Vector3d& w : spec.waypoints_m) pts.append(toJson(w));
  for (const planning::MarkerSpec& m : spec.markers)
    markers.append(QJsonObject{{"name", QString::fromStdString(m.name)}, {"waypoint", m.waypoint}});
  QJsonObject root{{"format", kFormat}, {"version", kVersion}, {"waypoints_m", pts}};
  if (!markers.isEmpty()) root["markers"] = markers;
  root["start_tangent"] = spec.start_tangent ? QJsonValue(toJson(*spec.start_tangent)) : QJsonValue();
  root["end_tangent"] = spec.end_tangent ? QJsonValue(toJson(*spec.end_tangent)) : QJsonValue();
  QSaveFile f(QString::fromStdString(path));
  if (!f.open(QIODevice::WriteOnly) || f.write(QJsonDocument(root).toJson(QJsonDocument::Indented)) < 0 || !f.commit())
    throw std::runtime_error(path + ": cannot be written: " + f.errorString().toStdString());
}

}  // namespace cdhm::io
