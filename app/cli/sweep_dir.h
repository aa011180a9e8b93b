#pragma once
// The directory of a sweep (docs/sweeps.md, "The directory"), what both engines of `cdhm sweep`
// (the local one, sweep_command.cpp; Slurm, sweep_slurm.cpp) do to it.

#include <QByteArray>
#include <QJsonObject>
#include <QString>
#include <string>
#include <vector>

#include "core/experiment/sweep.h"

namespace cdhm::cli {

/// DIR/runs/<run>, and whether that run is finished (its figures.json is there).
QString runDir(const QString& out, int run);
bool finished(const QString& out, int run);

/// Writes a file whole (QSaveFile) or throws naming it.
void writeWhole(const QString& path, const QByteArray& bytes);

/// DIR/sweep.json's content: the sweep file, its fields and runs, and a SHA-256 of the plan and the
/// base files (a changed sweep, experiment or arm file is not resumed into DIR).
QJsonObject identity(const experiment::Sweep& sweep);

/// Creates DIR and its sweep.json, or checks that DIR holds this sweep's runs (UsageError if not).
void prepareDirectory(const experiment::Sweep& sweep, const QString& out);

/// One run, in this process: written into DIR/runs/<run>.partial, renamed when whole. A fault of
/// the arm is the run's result (ok false); bad input throws io::InputError. A finished run is skipped.
void runOne(const experiment::Sweep& sweep, const QString& out, int run, bool keep_telemetry);

/// "3", "0-15", "1,4,9-12": the runs --only names, each within the sweep (UsageError if not); and
/// the same form back from a list of runs.
std::vector<int> parseRuns(const QString& text, int runs);
QString runRanges(const std::vector<int>& runs);

/// Writes DIR/results.csv from every finished run; returns the runs that are not finished.
std::vector<int> collect(const experiment::Sweep& sweep, const QString& out);

/// "3, 7, 9" (the first 20, then how many in all), for messages.
std::string listRuns(const std::vector<int>& runs);

/// "42 s", "3 min 05 s", "2 h 10 min".
std::string duration(double seconds);

}  // namespace cdhm::cli
