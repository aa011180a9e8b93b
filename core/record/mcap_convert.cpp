// writeMcapRecording (mcap_recording.h): an older recording, read from its CSV, into MCAP.

#include <QDateTime>
#include <QFile>
#include <QTextStream>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "core/io/json_reader.h"
#include "core/record/mcap_recording.h"

namespace cdhm::record {
namespace {

// A recorded row back into the record the recorder queued (cycle_record.h). A format-1 recording
// has no controller columns: the controller's side is what it shows (setpoints unknown: NaN).
void toRecord(const RecordedCycle& r, const Recording& rec, std::size_t index,
              const model::ArmModel& arm, runtime::CycleRecord& out) {
  const int n = arm.angles(), c = arm.cables();
  const bool exact = r.ctl_setpoint_m.size() == c;
  out.angles = n;
  out.cables = c;
  out.t_s = r.t_s;
  out.has_truth = false;
  for (int k = 0; k < n; ++k) {
    out.desired_rad[k] = r.desired_rad[k];
    out.angles_rad[k] = r.angles_rad[k];
    out.ctl_desired_rad[k] = exact ? r.ctl_desired_rad[k] : r.desired_rad[k];
    out.sensor_counts[k] = 0;  // the CSV has no counts
  }
  for (int j = 0; j < c; ++j) {
    out.motor_m[j] = r.motor_m[j];
    out.eps_m[j] = r.eps_m[j];
    out.tension_N[j] = r.tension_N[j];
    out.has_truth |= !std::isnan(r.tension_N[j]);
    out.role[j] = r.roles[static_cast<std::size_t>(j)] == control::CableRole::kFollower ? 'F' : 'P';
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.ctl_motor_m[j] = exact ? r.ctl_motor_m[j] : nan;
    out.setpoint_m[j] = exact ? r.ctl_setpoint_m[j] : nan;
    out.cmd_m[j] = exact ? r.cmd_mm[j] / 1000 : nan;
  }
  out.feed_m = r.feed_m;
  for (int d = 0; d < 3; ++d) out.tip_m[d] = r.tip_m[d];
  out.cycle = exact ? r.cycle : index + 1;
  out.state = r.state;  // a format-1 row has none: the reader's default
  std::memset(out.calls.data(), 0, out.calls.size());
  std::strncpy(out.calls.data(), r.calls.c_str(), out.calls.size() - 1);
  const model::ControllerParams* p = rec.paramsAt(out.cycle);
  out.params = p ? *p : arm.controller;
}

}  // namespace

void writeMcapRecording(const Recording& rec, const model::ArmModel& arm, const std::string& path) {
  if (rec.rows.empty()) throw io::InputError(rec.dir, "", "no cycle recorded: nothing to convert");
  // Log times from the recording's start (its header), the first row at that time.
  const QDateTime started =
      QDateTime::fromString(rec.header.value("started").toString(), Qt::ISODateWithMs);
  const std::int64_t start_ns = started.isValid() ? started.toMSecsSinceEpoch() * 1000000 : 0;
  const std::int64_t epoch_ns = start_ns - std::llround(rec.rows.front().t_s * 1e9);
  QJsonObject header = rec.header;
  header["converted_from"] = QString::fromStdString(rec.dir);
  McapRecordingWriter w(arm);
  std::string error;
  if (!w.open(path, header, error, std::max<std::int64_t>(0, epoch_ns)))
    throw std::runtime_error(error);
  auto record = std::make_unique<runtime::CycleRecord>();
  for (std::size_t k = 0; k < rec.rows.size(); ++k) {
    toRecord(rec.rows[k], rec, k, arm, *record);
    w.cycle(*record);
    if (rec.has_controller && record->cycle == rec.state_cycle)
      w.controllerState(rec.state_cycle, rec.state);
  }
  // The events, at their times ("2026-12-23T20:17:03.123  text").
  QFile events(QString::fromStdString(
      rec.dir + "/" +
      rec.header.value("files").toObject().value("events").toString("events.log").toStdString()));
  if (events.open(QIODevice::ReadOnly | QIODevice::Text)) {
    QTextStream in(&events);
    while (!in.atEnd()) {
      const QString line = in.readLine();
      const int gap = line.indexOf("  ");
      const QDateTime t = QDateTime::fromString(line.left(gap), Qt::ISODateWithMs);
      const std::uint64_t ns =
          t.isValid() ? static_cast<std::uint64_t>(t.toMSecsSinceEpoch()) * 1000000u : 0;
      w.event((gap > 0 && t.isValid() ? line.mid(gap + 2) : line).toStdString(), LogLevel::kInfo,
              ns);
    }
  }
  QJsonObject end;
  for (const char* k : {"stopped", "rows", "dropped", "error", "can"})
    if (rec.header.contains(k)) end[k] = rec.header[k];
  if (!w.close(end)) throw std::runtime_error(w.error());
}

}  // namespace cdhm::record
