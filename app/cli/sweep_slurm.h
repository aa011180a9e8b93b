#pragma once
// `cdhm sweep --engine slurm`: the runs of a sweep as a Slurm job array (docs/sweeps.md, "On a
// cluster"). Slurm schedules; this writes the batch script, submits it with sbatch, reads squeue
// for --status and resubmits the failed tasks. Each task is `cdhm sweep SWEEP --out DIR --only RUNS`,
// so a cluster's runs are the local engine's, byte for byte.

#include <QString>
#include <QStringList>

#include "core/experiment/sweep.h"

namespace cdhm::cli {

struct SlurmOptions {
  int runs_per_task = 0;    ///< 0: as many as take about 5 minutes at the measured cost
  QStringList sbatch_args;  ///< passed to sbatch before the script (--partition=…, --account=…)
  bool keep_telemetry = false;
};

/// Runs the first unfinished run here to measure its time and memory, then submits the others as
/// one job array (DIR/slurm/). Refused while an earlier job of DIR still has tasks in the queue.
int submitSlurm(const experiment::Sweep& sweep, const QString& sweep_path, const QString& out, const SlurmOptions& options);

/// Throws UsageError where DIR's last Slurm job still has tasks in the queue (nothing to check,
/// and no squeue called, where DIR has no job).
void refuseWhileQueued(const QString& out);

/// What the sweep's last job array is doing (squeue) and what its tasks left (their exit files):
/// 0 when nothing failed, 1 when a task failed or vanished (each is listed with its log).
int slurmStatus(const QString& out);

/// Submits the failed tasks of the last job array again, with the same script and runs.
int slurmResubmit(const QString& out);

}  // namespace cdhm::cli
