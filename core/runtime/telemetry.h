#pragma once
// Telemetry at the control rate: one row a cycle (experiments.md's telemetry.csv), and the
// summary figures computed from rows (so that they can be recomputed from the CSV alone).

#include <QJsonObject>
#include <Eigen/Core>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/model/arm_model.h"
#include "core/runtime/experiment.h"

namespace cdhm::runtime {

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

/// The figures of summary.json's "joints", "cables" and "path" from the rows.
QJsonObject summarizeTelemetry(const Experiment& experiment, const model::ArmModel& arm,
                               const std::vector<TelemetryRow>& rows);

}  // namespace cdhm::runtime
