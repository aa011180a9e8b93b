// The directory of a sweep (docs/sweeps.md, "The directory"): its identity, one run written whole,
// the runs --only names, results.csv from the finished runs. Shared by the local and Slurm engines.

#include "sweep_dir.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QSaveFile>
#include <QCryptographicHash>
#include <cstdio>

#include "cli_common.h"
#include "core/experiment/experiment.h"
#include "core/experiment/experiment_runner.h"
#include "core/experiment/sweep_results.h"
#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/sim/simulated_arm_factory.h"

namespace cdhm::cli {

using experiment::Sweep;

QString runDir(const QString& out, int run) { return out + "/runs/" + QString::number(run); }
bool finished(const QString& out, int run) { return QFileInfo::exists(runDir(out, run) + "/figures.json"); }

void writeWhole(const QString& path, const QByteArray& bytes) {
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit())
    throw std::runtime_error(path.toStdString() + ": cannot be written: " + f.errorString().toStdString());
}

// DIR/sweep.json: which sweep the runs in DIR belong to. The hash covers the plan (every run's
// values) and the base files, so a changed sweep, experiment or arm file is not resumed into DIR.
QJsonObject identity(const Sweep& s) {
  QCryptographicHash h(QCryptographicHash::Sha256);
  QJsonArray plan;
  for (const auto& run : s.values) {
    QJsonArray values;
    for (const QJsonValue& v : run) values.append(v);
    plan.append(values);
  }
  h.addData(QJsonDocument(QJsonObject{{"fields", QJsonArray::fromStringList(s.fields())}, {"plan", plan}}).toJson(QJsonDocument::Compact));
  h.addData(s.experiment_bytes);
  for (const auto& [name, file] : s.experiment_files) h.addData(file.bytes);
  h.addData(s.arm_bytes);
  return QJsonObject{{"format", "cdhm-sweep-dir"}, {"version", 1},
                     {"sweep", QFileInfo(QString::fromStdString(s.source)).absoluteFilePath()},
                     {"name", s.name}, {"runs", s.runs()}, {"fields", QJsonArray::fromStringList(s.fields())},
                     {"plan_sha256", QString::fromLatin1(h.result().toHex())}};
}

// Creates DIR and its sweep.json, or checks that DIR holds this sweep's runs.
void prepareDirectory(const Sweep& s, const QString& out) {
  const QJsonObject id = identity(s);
  const QString file = out + "/sweep.json";
  if (QFileInfo::exists(file)) {
    const QJsonObject there = io::readJsonObjectFile(file.toStdString());
    if (there["plan_sha256"] != id["plan_sha256"])
      throw UsageError{"--out " + out.toStdString() + " holds the runs of another sweep (" +
                       there["sweep"].toString().toStdString() + ", or this one before its files changed): "
                       "give another --out, or remove that directory"};
    return;
  }
  if (!QDir().mkpath(out + "/runs")) throw UsageError{"--out " + out.toStdString() + ": cannot be created"};
  writeWhole(file, QJsonDocument(id).toJson(QJsonDocument::Indented));
}

// One run, here: DIR/runs/<run>.partial, then renamed. A fault is the run's result (ok false).
void runOne(const Sweep& s, const QString& out, int run, bool keep_telemetry) {
  if (finished(out, run)) return;
  const QString whole = runDir(out, run), partial = whole + ".partial";
  QDir(partial).removeRecursively();
  if (!QDir().mkpath(partial)) throw std::runtime_error(partial.toStdString() + ": cannot be created");
  const model::ArmModel arm = io::loadArmFileFromBytes(s.arm_path, s.armBytes(run).toStdString()).model;
  if (const std::string why = sim::simulationRefusal(arm); !why.empty()) throw io::InputError(s.arm_path, "", why);
  const experiment::Experiment e = experiment::loadExperimentFromBytes(s.experimentPath(run), s.experimentBytes(run).toStdString(), arm);
  QJsonObject figures;
  try {
    figures = experiment::runFigures(experiment::runExperiment(e, arm, sim::simulatedArmFactory, partial.toStdString()), e);
  } catch (const experiment::RunFault& fault) {  // the arm's: a result (a full disk is not)
    figures = experiment::faultFigures(fault.what());
  }
  if (!keep_telemetry) QFile::remove(partial + "/telemetry.csv");
  writeWhole(partial + "/figures.json", QJsonDocument(experiment::runRecord(s, run, figures)).toJson(QJsonDocument::Indented));
  QDir(whole).removeRecursively();
  if (!QDir().rename(partial, whole)) throw std::runtime_error(whole.toStdString() + ": cannot be made from " + partial.toStdString());
}

// "3", "0-15", "1,4,9-12": the runs --only names, each within the sweep.
std::vector<int> parseRuns(const QString& text, int runs) {
  std::vector<int> out;
  for (const QString& part : text.split(',')) {
    const QStringList ends = part.split('-');
    bool ok_a = false, ok_b = false;
    const int a = ends.value(0).toInt(&ok_a), b = ends.size() == 2 ? ends[1].toInt(&ok_b) : a;
    if (ends.size() > 2 || !ok_a || (ends.size() == 2 && !ok_b) || a > b || a < 0 || b >= runs)
      throw UsageError{"--only: \"" + part.toStdString() + "\" is not a run or a range of runs within 0-" + std::to_string(runs - 1)};
    for (int r = a; r <= b; ++r) out.push_back(r);
  }
  return out;
}

QString runRanges(const std::vector<int>& runs) {
  QStringList parts;
  for (std::size_t i = 0; i < runs.size();) {
    std::size_t j = i;
    while (j + 1 < runs.size() && runs[j + 1] == runs[j] + 1) ++j;
    parts << (j == i ? QString::number(runs[i]) : QString::number(runs[i]) + "-" + QString::number(runs[j]));
    i = j + 1;
  }
  return parts.join(',');
}

// DIR/results.csv from every finished run; returns the runs that are not finished.
std::vector<int> collect(const Sweep& s, const QString& out) {
  std::vector<QJsonObject> records;
  std::vector<int> missing;
  for (int run = 0; run < s.runs(); ++run) {
    if (!finished(out, run)) {
      missing.push_back(run);
      continue;
    }
    records.push_back(io::readJsonObjectFile((runDir(out, run) + "/figures.json").toStdString()));
  }
  writeWhole(out + "/results.csv", QByteArray::fromStdString(experiment::resultsCsv(s, std::move(records))));
  return missing;
}

std::string listRuns(const std::vector<int>& runs) {
  std::string text;
  for (std::size_t i = 0; i < runs.size() && i < 20; ++i) text += (i ? ", " : "") + std::to_string(runs[i]);
  if (runs.size() > 20) text += ", … (" + std::to_string(runs.size()) + " in all)";
  return text;
}

std::string duration(double s) {
  char buf[48];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%.0f s", s);
  return buf;
}

}  // namespace cdhm::cli
