#pragma once
// Telemetry at the control rate: one row a cycle (experiments.md's telemetry.csv), written and
// read back. The summary figures computed from rows are the experiments' (core/experiment/summary.h).

#include <Eigen/Core>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/model/arm_model.h"
#include "core/runtime/cycle_record.h"

namespace cdhm::record {

/// One control cycle, in the CSV's units (deg, mm, N).
struct TelemetryRow {
  double t_s = 0;
  Eigen::VectorXd desired_deg, angle_deg;  ///< [α1, β1, …]
  Eigen::VectorXd motor_mm, eps_mm, tension_N;
  std::vector<char> role;                  ///< 'P' or 'F'
  double feed_mm = 0;
  Eigen::Vector3d tip_mm = Eigen::Vector3d::Zero();
};

/// The CSV header for an arm: t_s, then per joint alpha_des_deg_i, alpha_deg_i, beta_des_deg_i,
/// beta_deg_i, then per cable motor_mm_j, eps_mm_j, role_j, tension_N_j, then feed_mm, tip_*_mm.
std::string telemetryHeader(const model::ArmModel& arm);
/// One CSV line (no newline). `tension` empty on hardware: pass has_truth = false.
std::string telemetryLine(const TelemetryRow& row, bool has_truth);
/// Parses a telemetry CSV written by the above (a recording's too: its further columns are skipped;
/// recording.h reads them); throws io::InputError naming the line.
std::vector<TelemetryRow> readTelemetryCsv(const std::string& path, const model::ArmModel& arm);

/// The telemetry columns of `record` in experiments.md's units (degrees, millimetres) into `row`,
/// which is resized only when its size differs (a row reused every cycle does not allocate).
void toTelemetryRow(const runtime::CycleRecord& record, TelemetryRow& row);

}  // namespace cdhm::record
