#include "core/record/telemetry.h"

#include <QFile>
#include <QTextStream>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/model/units.h"
#include "core/io/json_reader.h"

namespace cdhm::record {
namespace {

void appendNumber(std::string& s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ",%.10g", v);
  s += buf;
}

}  // namespace

std::string telemetryHeader(const model::ArmModel& arm) {
  std::string h = "t_s";
  for (int i = 1; i <= arm.joints(); ++i) {
    const std::string n = std::to_string(i);
    h += ",alpha_des_deg_" + n + ",alpha_deg_" + n + ",beta_des_deg_" + n + ",beta_deg_" + n;
  }
  for (int j = 1; j <= arm.cables(); ++j) {
    const std::string n = std::to_string(j);
    h += ",motor_mm_" + n + ",eps_mm_" + n + ",role_" + n + ",tension_N_" + n;
  }
  h += ",feed_mm,tip_x_mm,tip_y_mm,tip_z_mm";
  return h;
}

std::string telemetryLine(const TelemetryRow& r, bool has_truth) {
  std::string s;
  s.reserve(4096);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", r.t_s);
  s += buf;
  for (Eigen::Index i = 0; i < r.desired_deg.size() / 2; ++i) {
    appendNumber(s, r.desired_deg[2 * i]);
    appendNumber(s, r.angle_deg[2 * i]);
    appendNumber(s, r.desired_deg[2 * i + 1]);
    appendNumber(s, r.angle_deg[2 * i + 1]);
  }
  for (Eigen::Index j = 0; j < r.motor_mm.size(); ++j) {
    appendNumber(s, r.motor_mm[j]);
    appendNumber(s, r.eps_mm[j]);
    s += ',';
    s += r.role[j];
    if (has_truth) appendNumber(s, r.tension_N[j]);
    else s += ',';
  }
  appendNumber(s, r.feed_mm);
  for (int k = 0; k < 3; ++k) appendNumber(s, r.tip_mm[k]);
  return s;
}

std::vector<TelemetryRow> readTelemetryCsv(const std::string& path, const model::ArmModel& arm) {
  QFile f(QString::fromStdString(path));
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) throw io::InputError(path, "", "cannot be read");
  QTextStream in(&f);
  const std::string header = in.readLine().toStdString(), base = telemetryHeader(arm);
  // experiments.md's columns, possibly followed by more (a recording's: recording.h), not read here.
  if (header != base && header.rfind(base + ",", 0) != 0)
    throw io::InputError(path, "line 1", "not the telemetry header of this arm");
  const qsizetype extra = QString::fromStdString(header).count(',') - QString::fromStdString(base).count(',');
  const int n = arm.angles(), c = arm.cables();
  std::vector<TelemetryRow> rows;
  int line_no = 1;
  while (!in.atEnd()) {
    const QStringList cells = in.readLine().split(',');
    ++line_no;
    const auto where = "line " + std::to_string(line_no);
    if (cells.size() != 1 + 2 * n + 4 * c + 4 + extra) throw io::InputError(path, where, "wrong number of columns");
    auto num = [&](int k) {
      bool ok = false;
      const double v = cells[k].toDouble(&ok);
      if (!ok) throw io::InputError(path, where + ", column " + std::to_string(k + 1), "not a number");
      return v;
    };
    TelemetryRow r;
    r.desired_deg.resize(n);
    r.angle_deg.resize(n);
    r.motor_mm.resize(c);
    r.eps_mm.resize(c);
    r.tension_N.resize(c);
    r.role.resize(c);
    int k = 0;
    r.t_s = num(k++);
    for (int i = 0; i < n / 2; ++i) {
      r.desired_deg[2 * i] = num(k++);
      r.angle_deg[2 * i] = num(k++);
      r.desired_deg[2 * i + 1] = num(k++);
      r.angle_deg[2 * i + 1] = num(k++);
    }
    for (int j = 0; j < c; ++j) {
      r.motor_mm[j] = num(k++);
      r.eps_mm[j] = num(k++);
      r.role[j] = cells[k++].isEmpty() ? '?' : cells[k - 1].at(0).toLatin1();
      r.tension_N[j] = cells[k].isEmpty() ? std::nan("") : num(k);
      ++k;
    }
    r.feed_mm = num(k++);
    for (int d = 0; d < 3; ++d) r.tip_mm[d] = num(k++);
    rows.push_back(std::move(r));
  }
  return rows;
}

void toTelemetryRow(const runtime::CycleRecord& r, TelemetryRow& row) {
  const int n = r.angles, m = r.cables;
  if (row.desired_deg.size() != n) {
    row.desired_deg.resize(n);
    row.angle_deg.resize(n);
  }
  if (row.motor_mm.size() != m) {
    row.motor_mm.resize(m);
    row.eps_mm.resize(m);
    row.tension_N.resize(m);
    row.role.resize(m);
  }
  row.t_s = r.t_s;
  for (int k = 0; k < n; ++k) {
    row.desired_deg[k] = r.desired_rad[k] * kRadToDeg;
    row.angle_deg[k] = r.angles_rad[k] * kRadToDeg;
  }
  for (int j = 0; j < m; ++j) {
    row.motor_mm[j] = r.motor_m[j] * 1000.0;
    row.eps_mm[j] = r.eps_m[j] * 1000.0;
    row.tension_N[j] = r.tension_N[j];
    row.role[j] = r.role[j];
  }
  row.feed_mm = r.feed_m * 1000.0;
  for (int d = 0; d < 3; ++d) row.tip_mm[d] = r.tip_m[d] * 1000.0;
}

}  // namespace cdhm::record
