#pragma once
// Recording a run (issue: recording and replay): the telemetry CSV of experiments.md at the control
// rate, the events, and a JSON header (arm, gains, versions), written by a thread of its own from
// a bounded queue. The control thread never waits for the disk: a full queue drops samples (counted)
// and a write error stops the recording with an error, while the loop keeps its rate. Files are
// flushed to the operating system at least every 100 ms, so a crash or kill loses at most that.

#include <QJsonObject>
#include <QString>
#include <array>
#include <atomic>
#include <cstdint>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/model/arm_model.h"
#include "core/runtime/arm_snapshot.h"
#include "core/runtime/spsc_queue.h"

namespace cdhm::runtime {

/// One control cycle as recorded. Fixed size: copying it does not allocate.
struct RecordSample {
  static constexpr int kMaxAngles = 128, kMaxCables = 192;
  double t_s = 0;
  std::array<double, kMaxAngles> desired_rad{}, angles_rad{};
  std::array<double, kMaxCables> motor_m{}, eps_m{}, tension_N{};
  std::array<char, kMaxCables> role{};
  double feed_m = 0;
  std::array<double, 3> tip_m{};
  bool has_truth = true;
};

class Recorder {
 public:
  explicit Recorder(const model::ArmModel& model);
  ~Recorder();

  /// Creates `dir` and its files (telemetry.csv, events.log, header.json) and starts the writer
  /// thread. `extra` goes into the header (gains, calibration, the command line, …). Returns false
  /// with `error` naming the file and the reason; nothing is started then.
  bool start(const std::string& dir, const QJsonObject& extra, std::string& error);
  /// Writes what is queued, closes the files and joins the thread.
  void stop();
  bool recording() const { return m_running.load(); }

  /// Control thread: queue one cycle. False when the queue is full (the sample is dropped and
  /// counted). @note real-time safe: no allocation, no blocking.
  bool push(const RecordSample& sample);
  /// Any thread: an event line for events.log (allocates; not for the control thread).
  void event(const std::string& text);

  std::uint64_t rowsWritten() const { return m_rows.load(); }
  std::uint64_t dropped() const { return m_dropped.load(); }
  /// The write error that stopped the recording, or empty.
  std::string error() const;
  const std::string& directory() const { return m_dir; }

 private:
  void writerMain();
  void fail(const std::string& what);
  const model::ArmModel& m_arm;
  SpscQueue<RecordSample> m_queue{2048};
  std::thread m_thread;
  std::atomic<bool> m_running{false}, m_stop{false};
  std::atomic<std::uint64_t> m_rows{0}, m_dropped{0};
  std::ofstream m_csv, m_events;
  std::string m_dir;
  mutable std::mutex m_mutex;  // guards m_error and the pending events (not used by push)
  std::string m_error;
  std::vector<std::string> m_pending_events;
};

}  // namespace cdhm::runtime
