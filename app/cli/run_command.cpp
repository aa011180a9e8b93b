// `cdhm run EXPERIMENT.json --out DIR [--arm ARM.json]`: an experiment on the simulated arm in
// lockstep; writes DIR/summary.json and DIR/telemetry.csv and prints the summary (docs/cli.md).

#include <QJsonDocument>
#include <cstdio>

#include "cli_common.h"
#include "commands.h"
#include "core/runtime/experiment.h"
#include "core/runtime/experiment_runner.h"

namespace cdhm::cli {

int runCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Runs an experiment file on the simulated arm in lockstep (simulated time, deterministic for a "
      "seed), writes DIR/summary.json and DIR/telemetry.csv, and prints the summary.");
  parser.addPositionalArgument("EXPERIMENT.json", "The experiment file (docs/cli.md).");
  parser.addOption({"out", "Output directory (created if missing).", "DIR"});
  parser.addOption({"arm", "Arm file (default: the shipped SJTU arm).", "ARM.json"});
  parser.addOption({"hardware", "Run on a CAN arm in real time (not available yet).", "PLUGIN:IFACES"});
  if (!parseArguments(parser, args, 1)) return kOk;
  if (parser.positionalArguments().isEmpty()) throw UsageError{"missing EXPERIMENT.json"};
  if (!parser.isSet("out")) throw UsageError{"missing --out DIR"};
  if (parser.isSet("hardware"))
    throw UsageError{"--hardware: running on a CAN arm is not available in this build yet"};
  const model::ArmModel arm = loadArm(parser);
  const runtime::Experiment e = runtime::loadExperiment(parser.positionalArguments().first().toStdString(), arm);
  const runtime::ExperimentResult r = runtime::runExperiment(e, arm, parser.value("out").toStdString());
  const QByteArray bytes = QJsonDocument(r.summary).toJson(QJsonDocument::Indented);
  std::fwrite(bytes.constData(), 1, static_cast<size_t>(bytes.size()), stdout);
  return kOk;
}

}  // namespace cdhm::cli
