#pragma once
// A recording as MCAP (docs/mcap.md): the topics a recording's control cycles, events and
// controller become, JSON-encoded with JSON schemas, in the container of core/io/mcap.h.
//   /arm/joints             cdhm.JointState       every cycle: desired, measured (rad), counts
//   /arm/cables             cdhm.CableState       every cycle: motor, ε, role, tension, setpoints
//                                                 (and the motors' origin and the setpoints' zero
//                                                 where they moved)
//   /arm/tip                foxglove.PoseInFrame  every cycle: the tip's pose in "base"
//   /arm/state              cdhm.ArmState         every cycle: state, controller calls and type
//   /arm/estimate           cdhm.Estimate         every cycle once the observer has latched: the
//                                                 estimated tensions, tip, external torques, contact
//   /arm/scene              foxglove.SceneUpdate  at most kSceneHz: links, disks, cables
//   /arm/events             foxglove.Log          the event log
//   /arm/controller_params  cdhm.ControllerParams at the first cycle and every change (exact)
//   /arm/controller_state   cdhm.ControllerState  once: the controller's state (exact)
//   /robot_description      std_msgs/msg/String   once: the arm as URDF (core/io/urdf.h)
//   /arm/camera             foxglove.CompressedImage the console's tip-camera snapshots (≤ 1/s)
// Metadata "cdhm.recording" holds header.json; "cdhm.recording.end" what the stop adds. The arm
// file is attached (arm.json). A cycle's quantities are written to 1e-10 (SI units: 0.1 nm, 0.1
// nrad; mcap_schemas.h), the controller's state and parameters exactly (the shortest decimals that
// read back as the same doubles); NaN and infinities as null. loadMcapRecording gives what the CSV
// gives to 1e-10.
// QtCore only.

#include <QJsonObject>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/io/mcap.h"
#include "core/model/arm_model.h"
#include "core/model/kinematics.h"
#include "core/runtime/cycle_record.h"
#include "core/record/mcap_schemas.h"
#include "core/record/recording.h"

namespace cdhm::record {

/// A recording directory's MCAP file.
inline constexpr const char* kMcapFileName = "recording.mcap";
/// The scene's rate at most (the 3D panel's; every cycle's pose is on /arm/tip).
inline constexpr double kSceneHz = 10.0;

/// foxglove.Log levels.
enum class LogLevel { kDebug = 1, kInfo = 2, kWarning = 3, kError = 4, kFatal = 5 };

class McapRecordingWriter {
 public:
  explicit McapRecordingWriter(const model::ArmModel& arm);
  ~McapRecordingWriter();

  /// Log times come from the wall clock at the first cycle (the console, `cdhm record`).
  static constexpr std::int64_t kWallClock = -1;
  /// Creates `path` with the header, schemas, channels, the arm file and the URDF. A cycle's log
  /// time is epoch_ns + t_s (ns): kWallClock takes the wall clock at the first cycle; `cdhm run`
  /// gives 0 (simulated time: a run's file is the same for a seed), `cdhm convert` the recording's
  /// start.
  bool open(const std::string& path, const QJsonObject& header, std::string& error,
            std::int64_t epoch_ns = kWallClock);
  /// One control cycle: joints, cables, tip, state, and the scene when due.
  void cycle(const runtime::CycleRecord& s);
  /// The controller's state after `cycle` (once, before or with that cycle).
  void controllerState(std::uint64_t cycle, std::span<const double> state);
  /// A tip-camera image (JPEG) at control time `t_s`: /arm/camera, foxglove.CompressedImage in
  /// frame "tip_camera" (the URDF's), its channel added with the first.
  void image(double t_s, const std::string& jpeg);
  /// An event at `unix_ns` (Unix time; 0: at the last cycle's log time).
  void event(const std::string& text, LogLevel level = LogLevel::kInfo, std::uint64_t unix_ns = 0);
  /// Closes the open chunk and flushes when it holds kChunkSeconds of cycles or kChunkBytes;
  /// `force`: now. A process killed after it loses nothing written before.
  bool flush(bool force = false);
  /// Adds `end` as metadata "cdhm.recording.end", then the summary and footer.
  bool close(const QJsonObject& end);
  bool isOpen() const { return m_writer.isOpen(); }
  std::string error() const { return m_writer.error(); }
  std::uint64_t bytesWritten() const { return m_writer.bytesWritten(); }

  static constexpr double kChunkSeconds = 0.5;
  static constexpr std::size_t kChunkBytes = 1 << 20;

 private:
  std::uint64_t logTime(double t_s) const;
  void writeScene(const runtime::CycleRecord& s, std::uint64_t t);
  void writeJoints(const runtime::CycleRecord& s, std::uint64_t t);
  void writeCables(const runtime::CycleRecord& s, std::uint64_t t);
  void writeTip(const runtime::CycleRecord& s, std::uint64_t t);
  void writeState(const runtime::CycleRecord& s, std::uint64_t t);
  void writeEstimate(const runtime::CycleRecord& s, std::uint64_t t);
  void writeParams(const runtime::CycleRecord& s, std::uint64_t t);
  /// `{"timestamp":…,"t_s":…,"cycle":…` of the message built in m_buf (cleared).
  mcap_json::Out& begin(mcap_json::Out& o, const runtime::CycleRecord& s, std::uint64_t t);
  const model::ArmModel& m_arm;
  io::mcap::Writer m_writer;
  std::uint16_t m_joints = 0, m_cables = 0, m_tip = 0, m_state = 0, m_estimate = 0, m_scene = 0, m_events = 0,
                m_params = 0, m_ctl_state = 0, m_robot = 0, m_camera = 0;
  bool m_epoch_set = false, m_params_written = false;
  std::int64_t m_epoch_ns = 0;
  std::uint64_t m_last_time = 0, m_chunk_first_time = 0;
  bool m_chunk_open = false;
  double m_last_scene_t = -1e300;
  model::ControllerParams m_last_params;
  model::ArmPose m_pose;
  Eigen::VectorXd m_origin, m_zero;  // the references /arm/cables last gave
  std::string m_buf;                 // the message being built (reused)
};

/// /arm/events' foxglove.Log of `text` at `t` (ns) into `out`.
void logMessage(std::string& out, std::uint64_t t, int level, const std::string& text);

/// /arm/tip's fields after its timestamp (foxglove.PoseInFrame in "base": the tip's position, the
/// last link's orientation from `pose`, and the feed), into an open object.
mcap_json::Out& tipFields(mcap_json::Out& o, const model::ArmPose& pose,
                          const Eigen::Vector3d& tip_m, double feed_m);

/// /arm/scene's foxglove.SceneUpdate of the arm at `pose` (its cables coloured by `eps_m`, `cables`
/// values) at log time `t` into `out`: the recording's and the live monitor's (core/monitor).
void sceneMessage(std::string& out, const model::ArmModel& arm, const model::ArmPose& pose,
                  const double* eps_m, int cables, std::uint64_t t);

/// `cdhm convert`: the recording `rec` (read from its CSV) as an MCAP file at `path`, with its
/// events.log, log times from its header's start. Throws io::InputError / std::runtime_error
/// naming the file.
void writeMcapRecording(const Recording& rec, const model::ArmModel& arm, const std::string& path);

/// Whether `path` is an MCAP file (its first bytes are the magic).
bool isMcapFile(const std::string& path);
/// header.json as the MCAP recording holds it (metadata "cdhm.recording"); throws io::InputError
/// naming the file.
QJsonObject readMcapRecordingHeader(const std::string& path);
/// The recording in MCAP file `path` for `arm`, as loadRecording gives it from CSV (rows,
/// controller state, parameters; RecordedCycle::line is the cycle's index from 1). A file cut
/// short gives its complete cycles. Throws io::InputError naming the file and what is wrong.
Recording loadMcapRecording(const std::string& path, const model::ArmModel& arm);
/// The same from a file already read (`path` for messages): the fuzz target's entry.
Recording mcapRecordingOf(const io::mcap::File& file, const std::string& path,
                          const model::ArmModel& arm);

}  // namespace cdhm::record
