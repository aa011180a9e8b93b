// `cdhm replay RECORDING_DIR --out DIR [--gains K=V,...] [--controller TYPE] [--arm ARM.json]`:
// runs a recording's sensor data through a fresh controller with the recorded parameters, or with
// these replaced, and writes the setpoints it would have sent next to the recorded ones
// (DIR/replay.csv) and their differences per cable (DIR/summary.json, also printed). Offline
// tuning: docs/recording.md.

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>

#include "cli_common.h"
#include "commands.h"
#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/record/recording.h"
#include "core/record/replay.h"
#include "core/record/recording_loader.h"

namespace cdhm::cli {

int replayCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Replays a recording's sensor data through the controller with other gains and compares the "
      "setpoints.");
  parser.addPositionalArgument("RECORDING_DIR",
                               "A recording directory (File > Record, --record, cdhm record).");
  parser.addOption(
      {"out", "Directory for replay.csv and summary.json (created if missing).", "DIR"});
  QStringList keys;
  for (const std::string& key : record::gainKeys()) keys << QString::fromStdString(key);
  parser.addOption({"gains",
                    "Parameters to replace, KEY=VALUE,...: " + keys.join(", ") +
                        " (k_theta and k_eps for short, 1/s).",
                    "LIST"});
  parser.addOption(
      {"controller",
       "Controller type to replay with: puller-follower, angle-only, puller-follower-ff.", "TYPE"});
  parser.addOption(
      {"arm", "Arm file (default: the one the recording's header names).", "ARM.json"});
  if (!parseArguments(parser, args, 1)) return kOk;
  if (parser.positionalArguments().isEmpty()) throw UsageError{"missing RECORDING_DIR"};
  if (!parser.isSet("out")) throw UsageError{"missing --out DIR"};
  record::ParamOverrides overrides;
  if (parser.isSet("gains")) {
    std::string error;
    if (!record::parseGains(parser.value("gains").toStdString(), overrides, error))
      throw UsageError{"--gains: " + error};
  }
  if (parser.isSet("controller")) {
    model::ControllerType type{};
    const std::string name = parser.value("controller").toStdString();
    if (!io::parseControllerType(name, type))
      throw UsageError{"--controller: unknown controller \"" + name +
                       "\" (known: puller-follower, angle-only, puller-follower-ff)"};
    overrides.type = type;
  }
  // The recording names its arm file; --arm gives another copy of it.
  const std::string dir = QDir::cleanPath(parser.positionalArguments().front()).toStdString();
  const model::ArmModel arm = loadRecordingArm(parser, dir);
  const record::Recording recording = record::loadRecording(dir, arm);
  const record::ReplayResult result = record::replayController(recording, arm, overrides);

  const QString out = parser.value("out");
  if (!QDir().mkpath(out)) throw UsageError{"--out: cannot create " + out.toStdString()};
  std::string error;
  if (!record::writeReplayCsv((out + "/replay.csv").toStdString(), recording, result, error))
    throw std::runtime_error(error);
  const QJsonObject summary = record::replaySummary(recording, arm, overrides, result);
  QFile f(out + "/summary.json");
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate) ||
      f.write(QJsonDocument(summary).toJson(QJsonDocument::Indented)) < 0)
    throw std::runtime_error((out + "/summary.json: cannot be written").toStdString());
  printJson(summary);
  return kOk;
}

}  // namespace cdhm::cli
