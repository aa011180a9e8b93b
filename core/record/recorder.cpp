#include "core/record/recorder.h"

#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <chrono>
#include <cstring>

#include "core/control/cable_controller.h"
#include "core/io/build_version.h"
#include "core/model/units.h"
#include "core/record/mcap_recording.h"
#include "core/record/recording.h"
#include "core/record/telemetry.h"

namespace cdhm::record {
namespace {
constexpr auto kFlushPeriod = std::chrono::milliseconds(100);

// Writes `h` to dir/header.json through a temporary file, so that a crash leaves the old or the new
// header, never half of one.
bool writeHeader(const std::string& dir, const QJsonObject& h) {
  const QString path = QString::fromStdString(dir + "/header.json"), tmp = path + ".tmp";
  QFile f(tmp);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) return false;
  const QByteArray bytes = QJsonDocument(h).toJson(QJsonDocument::Indented);
  if (f.write(bytes) != bytes.size() || !f.flush()) return false;
  f.close();
  QFile::remove(path);
  return QFile::rename(tmp, path);
}
}  // namespace

Recorder::Recorder(const model::ArmModel& model) : m_arm(model) {}

Recorder::~Recorder() { stop(); }

bool Recorder::start(const std::string& dir, const QJsonObject& extra, std::string& error,
                     hw::Arm* traffic, RecordingFormats formats) {
  if (m_running.load()) return true;
  if (!runtime::fitsCycleRecord(m_arm)) {
    error = "the arm has more joints or cables than a recording can hold";
    return false;
  }
  if (!QDir().mkpath(QString::fromStdString(dir))) {
    error = dir + ": cannot create the recording directory";
    return false;
  }
  if (!formats.csv && !formats.mcap) {
    error = "a recording needs CSV or MCAP (both were turned off)";
    return false;
  }
  m_dir = dir;
  m_formats = formats;
  m_events.open(dir + "/events.log", std::ios::out | std::ios::trunc);
  if (formats.csv) {
    m_csv.open(dir + "/telemetry.csv", std::ios::out | std::ios::trunc);
    m_controller.open(dir + "/controller.jsonl", std::ios::out | std::ios::trunc);
  }
  auto close_all = [this] {
    m_csv.close();
    m_events.close();
    m_controller.close();
    if (m_mcap) m_mcap->close({});
    m_mcap.reset();
  };
  if (!m_events || (formats.csv && (!m_csv || !m_controller))) {
    error = dir + ": cannot write the recording files (" + std::strerror(errno) + ")";
    close_all();
    return false;
  }
  // The header says what was recorded with what: enough to read the CSV and redo the run.
  QJsonObject files{{"events", "events.log"}};
  if (formats.csv) {
    files["telemetry"] = "telemetry.csv";
    files["controller"] = "controller.jsonl";
  }
  if (formats.mcap) files["mcap"] = kMcapFileName;
  if (traffic) files["can"] = "can.log";
  m_header = QJsonObject{{"format", "cdhm-recording"},
                         {"version", kRecordingFormatVersion},
                         {"started", QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs)},
                         {"arm_file", QString::fromStdString(m_arm.source)},
                         {"arm", QString::fromStdString(m_arm.name)},
                         {"program_version", io::buildVersion()},
                         {"rate_hz", m_arm.controller.rate_hz},
                         {"arm_controller", controllerParamsToJson(m_arm.controller)},
                         // The pretension servo's rate, as the arm's tension reading made it (replay).
                         {"pretension_rate_per_s",
                          control::pretensionRatePerS(traffic ? traffic->capabilities().tension_lag_s : 0.0)},
                         {"files", files},
                         {"extra", extra}};
  if (!writeHeader(dir, m_header)) {
    error = dir + "/header.json: cannot be written";
    close_all();
    return false;
  }
  // The CAN side: its I/O thread writes can.log from now on.
  m_can_totals = {};
  if (traffic && !traffic->startTrafficLog(dir + "/can.log", error)) {
    close_all();
    return false;
  }
  if (formats.mcap) {
    m_mcap = std::make_unique<McapRecordingWriter>(m_arm);
    if (!m_mcap->open(dir + "/" + kMcapFileName, m_header, error)) {
      if (traffic) traffic->stopTrafficLog();
      close_all();
      return false;
    }
  }
  m_can = traffic;
  if (formats.csv) {
    m_csv << telemetryHeader(m_arm) << ',' << recordingColumnsHeader(m_arm) << '\n';
    m_csv.flush();
  }
  {
    std::lock_guard lock(m_mutex);
    m_error.clear();
  }
  m_state.assign(control::CableController::stateSize(m_arm), 0.0);
  m_state_ready = false;
  m_state_taken = false;
  m_state_written = false;
  m_mcap_state_written = false;
  m_params_written = false;
  m_rows = 0;
  m_dropped = 0;
  m_stop = false;
  m_running = true;
  m_thread = std::thread([this] { writerMain(); });
  return true;
}

void Recorder::stop() {
  m_stop = true;
  if (m_thread.joinable()) m_thread.join();
  m_running = false;
  if (m_dir.empty() || m_header.isEmpty()) return;
  // The CAN log ends with the recording; the header gets the totals.
  if (m_can) {
    m_can_totals = m_can->stopTrafficLog();
    m_can = nullptr;
    m_header["can"] = QJsonObject{{"file", "can.log"},
                                  {"frames", static_cast<double>(m_can_totals.lines)},
                                  {"tx_frames", static_cast<double>(m_can_totals.tx_frames)},
                                  {"rx_frames", static_cast<double>(m_can_totals.rx_frames)},
                                  {"write_failed", m_can_totals.failed}};
  }
  m_header["stopped"] = QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs);
  m_header["rows"] = static_cast<double>(m_rows.load());
  m_header["dropped"] = static_cast<double>(m_dropped.load());
  m_header["error"] = QString::fromStdString(error());
  writeHeader(m_dir, m_header);  // best effort: the start's header stays otherwise
  if (m_mcap) {
    // What the stop adds to the header, as the MCAP file's last metadata.
    QJsonObject end;
    for (const char* k : {"stopped", "rows", "dropped", "error", "can"})
      if (m_header.contains(k)) end[k] = m_header[k];
    m_mcap->close(end);
    m_mcap.reset();
  }
  m_header = {};
}

bool Recorder::push(const runtime::CycleRecord& sample) {
  if (!m_running.load(std::memory_order_acquire)) return false;
  if (m_queue.push(sample)) return true;
  m_dropped.fetch_add(1, std::memory_order_relaxed);
  return false;
}

void Recorder::setControllerState(std::uint64_t cycle, std::span<const double> state) {
  if (!m_running.load(std::memory_order_acquire) || m_state_taken.exchange(true)) return;
  if (state.size() != m_state.size()) return;
  std::copy(state.begin(), state.end(), m_state.begin());
  m_state_cycle = cycle;
  m_state_ready.store(true, std::memory_order_release);
}

void Recorder::event(const std::string& text) {
  std::lock_guard lock(m_mutex);
  m_pending_events.emplace_back(QDateTime::currentMSecsSinceEpoch(), text);
}

void Recorder::image(double t_s, std::string jpeg) {
  if (!m_running.load() || !m_formats.mcap) return;
  std::lock_guard lock(m_mutex);
  // They come at most once a second: more than 16 waiting means the writer is stuck; dropped.
  if (m_pending_images.size() < 16) m_pending_images.emplace_back(t_s, std::move(jpeg));
}

std::string Recorder::error() const {
  std::lock_guard lock(m_mutex);
  return m_error;
}

void Recorder::fail(const std::string& what) {
  {
    std::lock_guard lock(m_mutex);
    m_error = m_dir + ": " + what + " (" + std::strerror(errno) + "); recording stopped";
  }
  m_running = false;
}

void Recorder::writeControllerLines(const runtime::CycleRecord& s) {
  // The state first (it comes with the first sample), then the parameters at the first row and at
  // every change. Numbers as appendExact writes them: they read back as the same doubles.
  if (!m_state_written && m_state_ready.load(std::memory_order_acquire)) {
    std::string line =
        "{\"kind\":\"state\",\"cycle\":" + std::to_string(m_state_cycle) + ",\"state\":[";
    std::string number;
    for (std::size_t k = 0; k < m_state.size(); ++k) {
      number.clear();
      appendExact(number, m_state[k]);
      const std::string_view v = std::string_view(number).substr(1);
      if (k) line += ',';
      if (v == "nan" || v == "inf" || v == "-inf")
        line += "\"" + std::string(v) + "\"";
      else
        line += v;
    }
    line += "]}";
    m_controller << line << '\n';
    m_state_written = true;
  }
  if (!m_params_written || !(s.params == m_last_params)) {
    const QJsonObject o{{"kind", "params"},
                        {"cycle", static_cast<double>(s.cycle)},
                        {"params", controllerParamsToJson(s.params)}};
    m_controller << QJsonDocument(o).toJson(QJsonDocument::Compact).toStdString() << '\n';
    m_last_params = s.params;
    m_params_written = true;
  }
}

void Recorder::writerMain() {
  runtime::CycleRecord s;
  TelemetryRow row;
  const int n = m_arm.angles(), c = m_arm.cables();
  std::string line;
  auto last_flush = std::chrono::steady_clock::now();
  bool done = false;
  while (!done) {
    done = m_stop.load();
    bool wrote = false;
    while (m_running.load() && m_queue.pop(s)) {
      if (m_mcap) {
        m_mcap->cycle(s);
        if (!m_mcap_state_written && m_state_ready.load(std::memory_order_acquire)) {
          m_mcap->controllerState(m_state_cycle, m_state);  // at the log time of the cycle just written
          m_mcap_state_written = true;
        }
        if (!m_mcap->error().empty()) {
          fail(std::string(kMcapFileName) + ": write failed");
          break;
        }
      }
      if (!m_formats.csv) {
        m_rows.fetch_add(1, std::memory_order_relaxed);
        wrote = true;
        continue;
      }
      toTelemetryRow(s, row);
      // experiments.md's columns, then the control cycle's (recording.h).
      line = telemetryLine(row, s.has_truth);
      line += ',';
      line += runtime::stateName(s.state);
      line += ',';
      line += s.calls.data();
      line += ',';
      line += std::to_string(s.cycle);
      for (int i = 0; i < n / 2; ++i) {
        appendExact(line, s.ctl_desired_rad[2 * i]);
        appendExact(line, s.angles_rad[2 * i]);
        appendExact(line, s.ctl_desired_rad[2 * i + 1]);
        appendExact(line, s.angles_rad[2 * i + 1]);
      }
      const bool pretension = std::strchr(s.calls.data(), 'T') != nullptr;
      char buf[32];
      for (int j = 0; j < c; ++j) {
        std::snprintf(buf, sizeof buf, ",%.10g", s.cmd_m[j] * 1000);
        line += buf;
        appendExact(line, s.ctl_motor_m[j]);
        appendExact(line, s.setpoint_m[j]);
        if (pretension)
          appendExact(line, s.tension_N[j]);
        else
          line += ',';
      }
      m_csv << line << '\n';
      writeControllerLines(s);
      if (!m_csv || !m_controller) {
        fail(!m_csv ? "telemetry.csv: write failed" : "controller.jsonl: write failed");
        break;
      }
      m_rows.fetch_add(1, std::memory_order_relaxed);
      wrote = true;
    }
    std::vector<std::pair<std::int64_t, std::string>> events;
    std::vector<std::pair<double, std::string>> images;
    {
      std::lock_guard lock(m_mutex);
      events.swap(m_pending_events);
      images.swap(m_pending_images);
    }
    if (m_mcap)
      for (const auto& [t_s, jpeg] : images) m_mcap->image(t_s, jpeg);
    for (const auto& [ms, text] : events) {
      m_events << QDateTime::fromMSecsSinceEpoch(ms).toString(Qt::ISODateWithMs).toStdString() << "  " << text << '\n';
      if (m_mcap) m_mcap->event(text, LogLevel::kInfo, static_cast<std::uint64_t>(ms) * 1000000u);
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush >= kFlushPeriod || done) {
      m_csv.flush();
      m_events.flush();
      m_controller.flush();
      if (m_running.load() && (!m_events || (m_formats.csv && (!m_csv || !m_controller)))) fail("flush failed");
      if (m_running.load() && m_can && m_can->trafficLogFailed())
        fail("can.log: write failed");
      last_flush = now;
    }
    if (!wrote && !done) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (m_mcap) m_mcap->flush(true);
  m_csv.close();
  m_events.close();
  m_controller.close();
  m_running = false;
}

}  // namespace cdhm::record
