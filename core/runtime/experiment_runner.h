#pragma once
// Runs an experiment on the simulated arm in lockstep (simulated time, as fast as the CPU allows,
// deterministic for a seed): pretension, latch, then the experiment's desired trajectory.

#include <QJsonObject>
#include <string>
#include <vector>

#include "core/model/arm_model.h"
#include "core/runtime/experiment.h"
#include "core/runtime/telemetry.h"

namespace cdhm::runtime {

struct ExperimentResult {
  QJsonObject summary;             ///< summary.json
  std::vector<TelemetryRow> rows;  ///< telemetry.csv, one per cycle
  Eigen::VectorXd initial_angles_rad;  ///< θ_0 latched after pretension
};

/// Runs `experiment` on a simulated `arm` (its controller and sim sections replaced by the
/// experiment's). With a non-empty `out_dir`, writes out_dir/telemetry.csv (streamed) and
/// out_dir/summary.json. Throws std::runtime_error when the run cannot complete (a fault, an
/// unwritable directory).
ExperimentResult runExperiment(const Experiment& experiment, const model::ArmModel& arm, const std::string& out_dir);

}  // namespace cdhm::runtime
