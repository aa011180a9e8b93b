#pragma once
// What a sweep keeps of each run (DIR/runs/<run>/figures.json) and DIR/results.csv
// (shared/design/experiments.md, "Sweeps"). Nothing wall-clock goes in either, so that any engine
// and any number of jobs give the same bytes.

#include <QJsonObject>
#include <string>
#include <vector>

#include "core/experiment/experiment.h"
#include "core/experiment/experiment_runner.h"
#include "core/experiment/sweep.h"

namespace cdhm::experiment {

/// The figures of a finished run: `ok` true; eps_worst_mm (the largest |ε_j − ε_d| over every cycle
/// and cable), tension_min_N (the least true tension; null on an arm that measures none),
/// settling_max_s (the slowest step's settling time; null when a step never settled or there are
/// none) and unsettled_steps, path_tip_rms_mm and path_joint_center_max_mm (null without a path),
/// observer_held_s (when the observer held the arm; null when it did not).
QJsonObject runFigures(const ExperimentResult& result, const Experiment& experiment);

/// The figures of a run that ended in a fault (runExperiment threw): `ok` false and the reason.
QJsonObject faultFigures(const std::string& reason);

/// DIR/runs/<run>/figures.json's content: the run, its values by field, its figures.
QJsonObject runRecord(const Sweep& sweep, int run, const QJsonObject& figures);

/// results.csv: a header, then one row per record in `records` (runRecord objects, sorted here by
/// run): run, each field, then ok, fault, the figures and each bar (1 held, 0 not, empty where there
/// is no figure; path_bar: the joint centres and the tip RMS both within theirs), `bars` (ok, and
/// every bar that applies held). Throws std::invalid_argument for a record whose
/// fields are not the sweep's.
std::string resultsCsv(const Sweep& sweep, std::vector<QJsonObject> records);

}  // namespace cdhm::experiment
