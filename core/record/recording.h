#pragma once
// A recording (docs/recording.md) as Recorder writes it and replay reads it, and the format
// helpers its CSV and MCAP readers share (csv_recording.h, mcap_recording.h; recording_loader.h
// picks one). A recording directory:
//   header.json       what was recorded with what (arm file, rate, files, versions; at the end the
//                     rows, the drops and the CAN totals)
//   telemetry.csv     experiments.md's columns, then the control cycle's own (recording format 2):
//                     state, calls, cycle, and per joint and cable the controller's exact inputs
//                     and outputs (ctl_*: shortest decimals that read back as the same doubles)
//   controller.jsonl  the controller's whole state after the first recorded cycle, and its
//                     parameters at the first cycle and at every change
//   events.log        the event log's lines
//   can.log           on a CAN arm: every frame in and out, candump format
// QtCore only.

#include <QJsonObject>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/control/cable_controller.h"
#include "core/model/arm_model.h"
#include "core/runtime/arm_snapshot.h"
#include "core/runtime/control_cycle.h"

namespace cdhm::record {

/// The format version Recorder writes (1: experiments.md's columns only).
inline constexpr int kRecordingFormatVersion = 2;

/// The columns of a recording's telemetry.csv after experiments.md's: state, calls, cycle; per
/// joint i ctl_alpha_des_rad_i, ctl_alpha_rad_i, ctl_beta_des_rad_i, ctl_beta_rad_i; per cable j
/// cmd_mm_j, ctl_motor_m_j, ctl_setpoint_m_j, ctl_tension_N_j. No leading comma.
std::string recordingColumnsHeader(const model::ArmModel& arm);

/// Appends ",v" with the shortest decimal that reads back as the same double ("nan", "inf",
/// "-inf" otherwise). @note allocation only when `s` must grow.
void appendExact(std::string& s, double v);
/// Reads what appendExact wrote (also any decimal number); false for anything else.
bool parseExact(std::string_view text, double& out);

/// The state named as stateName() names it; false for another name.
bool parseStateName(std::string_view name, runtime::State& out);

/// The controller parameters in their internal units (rad, m, s), exactly.
QJsonObject controllerParamsToJson(const model::ControllerParams& params);
/// Reads controllerParamsToJson's object; throws io::InputError naming `file` and `field`.
model::ControllerParams controllerParamsFromJson(const QJsonObject& object, const std::string& file,
                                                 const std::string& field);

/// One recorded control cycle: a CycleRecord (cycle_record.h) as read back from telemetry.csv,
/// sized to the arm rather than to the largest arm (a recording holds many of them).
struct RecordedCycle {
  int line = 0;  ///< line of telemetry.csv (for messages)
  double t_s = 0;
  runtime::State state = runtime::State::kDisconnected;
  std::string calls;  ///< ControlCycle::controllerCalls() of the cycle
  std::uint64_t cycle =
      0;  ///< the control loop's cycle number (consecutive unless rows were dropped)
  // What the panels show (experiments.md's columns, in SI units).
  Eigen::VectorXd desired_rad, angles_rad, motor_m, eps_m, tension_N;
  std::vector<control::CableRole> roles;
  double feed_m = 0;
  Eigen::Vector3d tip_m = Eigen::Vector3d::Zero();
  // The controller's side, exact (format 2 only; empty in a format-1 recording).
  Eigen::VectorXd ctl_desired_rad, ctl_angles_rad;  ///< what the controller was given
  Eigen::VectorXd ctl_motor_m;                      ///< the reading's absolute motor positions
  Eigen::VectorXd ctl_setpoint_m;                   ///< the setpoints the cycle sent
  Eigen::VectorXd ctl_tension_N;  ///< the tensions a pretension cycle used (NaN otherwise)
  Eigen::VectorXd cmd_mm;         ///< the setpoints relative to the initial status (mm, as printed)
};

/// The parameters in force from a cycle on.
struct RecordedParams {
  std::uint64_t cycle = 0;
  model::ControllerParams params;
};

struct Recording {
  std::string dir;
  QJsonObject header;
  int version = 1;
  std::string arm_file;  ///< as the header names it
  /// What the cycles were read from: telemetry.csv (exact), or an MCAP file (quantities to 1e-10,
  /// mcap_recording.h: a replay is then not bit for bit).
  std::string source;
  bool exact = true;
  double rate_hz = 0;
  std::vector<RecordedCycle> rows;
  // controller.jsonl (format 2): the state after cycle `state_cycle`, and the parameter changes.
  bool has_controller = false;
  std::uint64_t state_cycle = 0;
  std::vector<double> state;
  std::vector<RecordedParams> params;
  /// The parameters in force at `cycle` (the last change at or before it).
  const model::ControllerParams* paramsAt(std::uint64_t cycle) const;
};

/// A recorded cycle as a snapshot for the panels (`out` sized for the arm).
void snapshotOf(const RecordedCycle& row, runtime::ArmSnapshot& out);

}  // namespace cdhm::record
