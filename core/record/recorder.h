#pragma once
// Recording a run (issue: recording and replay): the telemetry CSV of experiments.md at the control
// rate with the control cycle's own exact columns, the controller's state and parameters, the
// events, a JSON header (arm, gains, versions) and, on a CAN arm, the CAN traffic in candump format
// (recording.h, docs/recording.md); and all of it as MCAP (recording.mcap, mcap_recording.h).
// Written by a thread of its own from a bounded queue (the CAN log by the CAN I/O thread). The
// control thread never waits for the disk: a full queue drops samples (counted) and a write error
// stops the recording with an error, while the loop keeps its rate. The text files are flushed to
// the operating system at least every 100 ms, the MCAP file at every chunk (every 0.5 s of
// cycles), so a crash or kill loses at most that.

#include <QJsonObject>
#include <QString>
#include <array>
#include <atomic>
#include <cstdint>
#include <fstream>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "core/hw/arm.h"
#include "core/model/arm_model.h"
#include "core/runtime/cycle_record.h"
#include "core/runtime/cycle_sink.h"
#include "core/runtime/spsc_queue.h"

namespace cdhm::record {

class McapRecordingWriter;

/// What a recording writes besides header.json and events.log.
struct RecordingFormats {
  bool csv = true;   ///< telemetry.csv and controller.jsonl
  bool mcap = true;  ///< recording.mcap (mcap_recording.h): the same cycles, events and controller
};

class Recorder : public runtime::CycleSink {
 public:
  explicit Recorder(const model::ArmModel& model);
  ~Recorder() override;

  /// Creates `dir` and its files (telemetry.csv, controller.jsonl, events.log, header.json) and
  /// starts the writer thread. `extra` goes into the header (gains, calibration, the command line,
  /// …). With `traffic` (a connected arm whose capabilities have traffic_log: a CAN arm), can.log
  /// gets every frame it sends and receives from now on (written by the arm's I/O thread).
  /// Returns false with `error` naming the file and the reason; nothing is started then.
  bool start(const std::string& dir, const QJsonObject& extra, std::string& error, hw::Arm* traffic = nullptr,
             RecordingFormats formats = {});
  /// Writes what is queued, closes the files (can.log too) and joins the thread; header.json then
  /// also says when it stopped, the rows, the drops and the CAN log's totals.
  void stop();
  bool recording() const { return m_running.load(); }

  /// Control thread: queue one cycle. False when the queue is full (the sample is dropped and
  /// counted). @note real-time safe: no allocation, no blocking.
  bool push(const runtime::CycleRecord& sample) override;
  /// Control thread, once, with the first sample: the controller's state after cycle `cycle`
  /// (CableController::saveState) for controller.jsonl. @note real-time safe (copies into a
  /// buffer sized by start()).
  void setControllerState(std::uint64_t cycle, std::span<const double> state) override;
  /// Any thread: an event line for events.log (allocates; not for the control thread).
  void event(const std::string& text);
  /// Any thread: a tip-camera image (JPEG) at control time `t_s` for the MCAP file's /arm/camera
  /// (dropped without MCAP or while not recording). Allocates; not for the control thread.
  void image(double t_s, std::string jpeg);

  std::uint64_t rowsWritten() const { return m_rows.load(); }
  std::uint64_t dropped() const { return m_dropped.load(); }
  /// The write error that stopped the recording, or empty.
  std::string error() const;
  const std::string& directory() const { return m_dir; }
  /// What the CAN log wrote, after stop() (all zero without a CAN arm).
  const hw::TrafficLogTotals& canLogTotals() const { return m_can_totals; }

 private:
  void writerMain();
  void fail(const std::string& what);
  void writeControllerLines(const runtime::CycleRecord& s);
  const model::ArmModel& m_arm;
  runtime::SpscQueue<runtime::CycleRecord> m_queue{2048};
  std::thread m_thread;
  std::atomic<bool> m_running{false}, m_stop{false};
  std::atomic<std::uint64_t> m_rows{0}, m_dropped{0};
  std::ofstream m_csv, m_events, m_controller;
  RecordingFormats m_formats;
  std::unique_ptr<McapRecordingWriter> m_mcap;  // writer thread (and start/stop)
  std::string m_dir;
  QJsonObject m_header;  // as written at the start; completed at the stop
  hw::Arm* m_can = nullptr;  // the arm whose traffic can.log gets
  hw::TrafficLogTotals m_can_totals;
  // The controller's state at the start: filled once by the control thread, then written.
  std::vector<double> m_state;
  std::uint64_t m_state_cycle = 0;
  std::atomic<bool> m_state_ready{false}, m_state_taken{false};
  bool m_state_written = false, m_mcap_state_written = false, m_params_written = false;
  model::ControllerParams m_last_params;  // writer thread
  mutable std::mutex m_mutex;  // guards m_error and the pending events (not used by push)
  std::string m_error;
  std::vector<std::pair<std::int64_t, std::string>> m_pending_events;  // Unix ms, line
  std::vector<std::pair<double, std::string>> m_pending_images;       // t_s, JPEG
};

}  // namespace cdhm::record
