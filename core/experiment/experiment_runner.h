#pragma once
// Runs an experiment on the simulated arm in lockstep (simulated time, as fast as the CPU allows,
// deterministic for a seed): pretension, latch, then the experiment's desired trajectory.

#include <QJsonObject>
#include <functional>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include "core/model/arm_model.h"
#include "core/hw/arm.h"
#include "core/experiment/experiment.h"
#include "core/record/telemetry.h"

namespace cdhm::experiment {

/// The arm ended the run (a failed pretension, a fault, a stop, no connection): a result of the
/// run, where any other std::runtime_error (an unwritable directory) is a failure of the program.
struct RunFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ExperimentResult {
  QJsonObject summary;             ///< summary.json
  std::vector<record::TelemetryRow> rows;  ///< telemetry.csv, one per cycle
  Eigen::VectorXd initial_angles_rad;  ///< θ_0 latched after pretension
};

/// Makes the simulated arm an experiment runs on, for the experiment's environment (the solids its
/// links touch; null: none). The program hands in sim::simulatedArmFactory (app/cli, the tests):
/// nothing in core/ but core/sim names the simulated arm (architecture.md, layers).
using SimulatedArmFactory = std::function<hw::ArmFactory(std::shared_ptr<const env::Environment> environment)>;

/// Runs `experiment` on a simulated `arm` (its controller and sim sections replaced by the
/// experiment's) that `make_arm` makes. With a non-empty `out_dir`, writes out_dir/telemetry.csv
/// (streamed) and out_dir/summary.json. Throws std::runtime_error when the run cannot complete (a
/// fault, an unwritable directory).
ExperimentResult runExperiment(const Experiment& experiment, const model::ArmModel& arm,
                               const SimulatedArmFactory& make_arm, const std::string& out_dir,
                               const std::string& mcap_path = {});

/// How runExperimentOn paces the cycles.
struct RunSetup {
  /// Lockstep: cycle k at simulated time k·dt, as fast as the CPU allows. Real time: the console's
  /// pacer (pacer.h): cycle k starts at start + k·dt on the steady clock, under SCHED_FIFO where
  /// the process may; after a cycle that overran, the next runs in the first slot not yet begun
  /// (counted as overruns), so the experiment's clock stays the wall clock. summary.json's "loop"
  /// then also has "jitter_ms" (p50, p99, max of each cycle's start after its slot's).
  bool real_time = false;
  /// Adds to summary.json before it is written (e.g. the CAN bus figures).
  std::function<void(QJsonObject& summary)> annotate;
  /// Called once, when the experiment's own clock starts (the arm is Running).
  std::function<void()> on_start;
  /// Called after every cycle of the experiment (e.g. to sample the CAN arm's latency).
  std::function<void()> after_cycle;
  /// Also writes the run as an MCAP recording here (mcap_recording.h; log times from 0, the
  /// experiment's simulated or paced time, so a lockstep run's file is the same for a seed).
  std::string mcap_path;
};

/// {"p50", "p99", "max"} of `samples` times `scale` (nulls when there are none): the real-time
/// figures of summary.json.
QJsonObject percentiles(std::vector<double> samples, double scale = 1.0);

/// The same run on any Arm: `hw` is already built for `arm` (whose controller section is the
/// experiment's), not yet connected. On an arm that measures no tension (Arm::capabilities(): a
/// CAN arm whose file has no motors.current) the pretension step is skipped and the arm latched as found, which summary.json says under
/// "pretension.skipped". runExperiment() is this on a SimulatedArm in lockstep;
/// `cdhm run --hardware` calls it on a CanArm in real time.
ExperimentResult runExperimentOn(const Experiment& experiment, const model::ArmModel& arm, hw::Arm& hw,
                                 const RunSetup& setup, const std::string& out_dir);

}  // namespace cdhm::experiment
