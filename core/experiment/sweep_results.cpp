#include "core/experiment/sweep_results.h"

#include <QJsonArray>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>

namespace cdhm::experiment {
namespace {

QJsonValue orNull(const std::optional<double>& v) { return v ? QJsonValue(*v) : QJsonValue(QJsonValue::Null); }

// The slowest settling of any step, and how many never settled (summary.json's joints[].steps[]).
std::pair<std::optional<double>, int> settling(const QJsonObject& summary) {
  std::optional<double> worst;
  int unsettled = 0, steps = 0;
  for (const QJsonValue& j : summary["joints"].toArray())
    for (const QJsonValue& s : j.toObject()["steps"].toArray()) {
      ++steps;
      const QJsonValue t = s.toObject()["settling_time_s"];
      if (t.isDouble()) worst = std::max(worst.value_or(0.0), t.toDouble());
      else ++unsettled;
    }
  if (unsettled > 0 || steps == 0) worst.reset();
  return {worst, unsettled};
}

// A CSV field: numbers as %.10g (integers as integers), text quoted where it must be (RFC 4180).
std::string csvField(const QJsonValue& v) {
  if (v.isNull() || v.isUndefined()) return {};
  if (v.isBool()) return v.toBool() ? "1" : "0";
  if (v.isDouble()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v.toDouble());
    return buf;
  }
  const std::string text = v.isString() ? v.toString().toStdString() : "?";
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// 1 where the figure is within its bar, 0 where not, null where there is no figure.
QJsonValue bar(const QJsonValue& figure, double limit, bool at_least) {
  if (!figure.isDouble()) return QJsonValue(QJsonValue::Null);
  return at_least ? figure.toDouble() >= limit : figure.toDouble() <= limit;
}

const char* const kFigures[] = {"eps_worst_mm", "tension_min_N", "settling_max_s", "unsettled_steps",
                                "path_tip_rms_mm", "path_joint_center_max_mm", "observer_held_s"};

}  // namespace

QJsonObject runFigures(const ExperimentResult& r, const Experiment& e) {
  const double eps_d_mm = e.controller.eps_desired_m * 1e3;
  double eps_worst = 0;
  std::optional<double> tension_min;
  for (const record::TelemetryRow& row : r.rows) {
    if (row.eps_mm.size() > 0) eps_worst = std::max(eps_worst, (row.eps_mm.array() - eps_d_mm).abs().maxCoeff());
    if (row.tension_N.size() > 0) tension_min = std::min(tension_min.value_or(std::numeric_limits<double>::infinity()), row.tension_N.minCoeff());
  }
  const auto [settling_max, unsettled] = settling(r.summary);
  QJsonObject f{{"ok", true}, {"fault", ""}, {"eps_worst_mm", eps_worst}, {"tension_min_N", orNull(tension_min)},
                {"settling_max_s", orNull(settling_max)}, {"unsettled_steps", unsettled}};
  const QJsonObject path = r.summary["path"].toObject();
  f["path_tip_rms_mm"] = path.contains("tip_rms_error_mm") ? path["tip_rms_error_mm"] : QJsonValue(QJsonValue::Null);
  const QJsonValue truth = path["truth"].toObject()["joint_center_max_error_mm"];
  f["path_joint_center_max_mm"] = truth.isDouble() ? truth : QJsonValue(QJsonValue::Null);
  const QJsonValue held = r.summary["observer"].toObject()["held_at_s"];
  f["observer_held_s"] = held.isDouble() ? held : QJsonValue(QJsonValue::Null);
  return f;
}

QJsonObject faultFigures(const std::string& reason) {
  QJsonObject f{{"ok", false}, {"fault", QString::fromStdString(reason)}};
  for (const char* k : kFigures) f[k] = QJsonValue(QJsonValue::Null);
  return f;
}

QJsonObject runRecord(const Sweep& sweep, int run, const QJsonObject& figures) {
  QJsonObject values;
  const QStringList fields = sweep.fields();
  for (int i = 0; i < fields.size(); ++i) values[fields[i]] = sweep.values[static_cast<std::size_t>(run)][static_cast<std::size_t>(i)];
  return QJsonObject{{"run", run}, {"values", values}, {"figures", figures}};
}

std::string resultsCsv(const Sweep& sweep, std::vector<QJsonObject> records) {
  std::sort(records.begin(), records.end(),
            [](const QJsonObject& a, const QJsonObject& b) { return a["run"].toInt() < b["run"].toInt(); });
  const QStringList fields = sweep.fields();
  std::string csv = "run";
  for (const QString& f : fields) csv += "," + csvField(f);
  csv += ",ok,fault";
  for (const char* k : kFigures) csv += std::string(",") + k;
  csv += ",eps_bar,tension_bar,settling_bar,path_bar,bars\n";
  for (const QJsonObject& rec : records) {
    const QJsonObject values = rec["values"].toObject(), f = rec["figures"].toObject();
    if (values.size() != fields.size())
      throw std::invalid_argument("run " + std::to_string(rec["run"].toInt()) + ": its fields are not the sweep's");
    csv += std::to_string(rec["run"].toInt());
    for (const QString& name : fields) {
      if (!values.contains(name)) throw std::invalid_argument("run " + std::to_string(rec["run"].toInt()) + " has no " + name.toStdString());
      csv += "," + csvField(values[name]);
    }
    csv += "," + csvField(f["ok"]) + "," + csvField(f["fault"]);
    for (const char* k : kFigures) csv += "," + csvField(f[k]);
    // The path's bar: both of its figures within theirs (null without a path).
    const QJsonValue joints = bar(f["path_joint_center_max_mm"], sweep.bars.path_joint_center_max_mm, false),
                     tip = bar(f["path_tip_rms_mm"], sweep.bars.path_tip_rms_mm, false);
    const QJsonValue path = joints.isBool() && tip.isBool() ? QJsonValue(joints.toBool() && tip.toBool()) : QJsonValue(QJsonValue::Null);
    const QJsonValue bars[] = {bar(f["eps_worst_mm"], sweep.bars.eps_worst_mm, false),
                               bar(f["tension_min_N"], sweep.bars.tension_min_N, true),
                               bar(f["settling_max_s"], sweep.bars.settling_max_s, false), path};
    bool all = f["ok"].toBool();
    for (const QJsonValue& b : bars) {
      csv += "," + csvField(b);
      if (b.isBool() && !b.toBool()) all = false;
    }
    // A step that never settled fails the settling bar (its figure is empty).
    if (f["unsettled_steps"].toInt() > 0) all = false;
    csv += std::string(",") + (all ? "1" : "0") + "\n";
  }
  return csv;
}

}  // namespace cdhm::experiment
