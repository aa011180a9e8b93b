#include "core/runtime/recorder.h"

#include <QDateTime>
#include <QDir>
#include <QJsonDocument>
#include <chrono>
#include <cstring>

#include "core/runtime/telemetry.h"

namespace cdhm::runtime {
namespace {
constexpr auto kFlushPeriod = std::chrono::milliseconds(100);
}

Recorder::Recorder(const model::ArmModel& model) : m_arm(model) {}

Recorder::~Recorder() { stop(); }

bool Recorder::start(const std::string& dir, const QJsonObject& extra, std::string& error) {
  if (m_running.load()) return true;
  if (m_arm.angles() > RecordSample::kMaxAngles || m_arm.cables() > RecordSample::kMaxCables) {
    error = "the arm has more joints or cables than a recording can hold";
    return false;
  }
  if (!QDir().mkpath(QString::fromStdString(dir))) {
    error = dir + ": cannot create the recording directory";
    return false;
  }
  m_dir = dir;
  m_csv.open(dir + "/telemetry.csv", std::ios::out | std::ios::trunc);
  m_events.open(dir + "/events.log", std::ios::out | std::ios::trunc);
  std::ofstream header(dir + "/header.json", std::ios::out | std::ios::trunc);
  if (!m_csv || !m_events || !header) {
    error = dir + ": cannot write the recording files (" + std::strerror(errno) + ")";
    m_csv.close();
    m_events.close();
    return false;
  }
  // The header says what was recorded with what: enough to read the CSV and redo the run.
  const QJsonObject h{{"format", "cdhm-recording"},
                      {"version", 1},
                      {"started", QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs)},
                      {"arm_file", QString::fromStdString(m_arm.source)},
                      {"arm", QString::fromStdString(m_arm.name)},
                      {"program_version", CDHM_PROGRAM_VERSION},
                      {"rate_hz", m_arm.controller.rate_hz},
                      {"files", QJsonObject{{"telemetry", "telemetry.csv"}, {"events", "events.log"}}},
                      {"extra", extra}};
  header << QJsonDocument(h).toJson(QJsonDocument::Indented).toStdString();
  header.close();
  if (!header) {
    error = dir + "/header.json: cannot be written";
    return false;
  }
  m_csv << telemetryHeader(m_arm) << '\n';
  m_csv.flush();
  {
    std::lock_guard lock(m_mutex);
    m_error.clear();
  }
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
}

bool Recorder::push(const RecordSample& sample) {
  if (!m_running.load(std::memory_order_acquire)) return false;
  if (m_queue.push(sample)) return true;
  m_dropped.fetch_add(1, std::memory_order_relaxed);
  return false;
}

void Recorder::event(const std::string& text) {
  std::lock_guard lock(m_mutex);
  m_pending_events.push_back(QDateTime::currentDateTime().toString(Qt::ISODateWithMs).toStdString() + "  " + text);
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

void Recorder::writerMain() {
  RecordSample s;
  TelemetryRow row;
  const int n = m_arm.angles(), c = m_arm.cables();
  row.desired_deg.resize(n);
  row.angle_deg.resize(n);
  row.motor_mm.resize(c);
  row.eps_mm.resize(c);
  row.tension_N.resize(c);
  row.role.resize(c);
  auto last_flush = std::chrono::steady_clock::now();
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  bool done = false;
  while (!done) {
    done = m_stop.load();
    bool wrote = false;
    while (m_running.load() && m_queue.pop(s)) {
      row.t_s = s.t_s;
      for (int k = 0; k < n; ++k) {
        row.desired_deg[k] = s.desired_rad[k] * kDeg;
        row.angle_deg[k] = s.angles_rad[k] * kDeg;
      }
      for (int j = 0; j < c; ++j) {
        row.motor_mm[j] = s.motor_m[j] * 1000;
        row.eps_mm[j] = s.eps_m[j] * 1000;
        row.tension_N[j] = s.tension_N[j];
        row.role[j] = s.role[j];
      }
      row.feed_mm = s.feed_m * 1000;
      for (int d = 0; d < 3; ++d) row.tip_mm[d] = s.tip_m[d] * 1000;
      m_csv << telemetryLine(row, s.has_truth) << '\n';
      if (!m_csv) {
        fail("telemetry.csv: write failed");
        break;
      }
      m_rows.fetch_add(1, std::memory_order_relaxed);
      wrote = true;
    }
    std::vector<std::string> events;
    {
      std::lock_guard lock(m_mutex);
      events.swap(m_pending_events);
    }
    for (const auto& e : events) m_events << e << '\n';
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush >= kFlushPeriod || done) {
      m_csv.flush();
      m_events.flush();
      if (m_running.load() && (!m_csv || !m_events)) fail("flush failed");
      last_flush = now;
    }
    if (!wrote && !done) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  m_csv.close();
  m_events.close();
  m_running = false;
}

}  // namespace cdhm::runtime
