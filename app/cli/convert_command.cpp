// `cdhm convert RECORDING_DIR --mcap FILE [--arm ARM.json]`: an older recording (telemetry.csv,
// controller.jsonl, events.log) into an MCAP recording (docs/mcap.md), as the recorder writes one
// today.

#include <QDir>
#include <QFileInfo>

#include "cli_common.h"
#include "commands.h"
#include "core/record/mcap_recording.h"
#include "core/record/recording.h"
#include "core/record/recording_loader.h"

namespace cdhm::cli {

int convertCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Converts a CSV recording into an MCAP recording (docs/mcap.md).");
  parser.addPositionalArgument("RECORDING_DIR", "A recording directory with telemetry.csv.");
  parser.addOption({"mcap", "The MCAP file to write.", "FILE"});
  parser.addOption(
      {"arm", "Arm file (default: the one the recording's header names).", "ARM.json"});
  if (!parseArguments(parser, args, 1)) return kOk;
  if (parser.positionalArguments().isEmpty()) throw UsageError{"missing RECORDING_DIR"};
  if (!parser.isSet("mcap")) throw UsageError{"missing --mcap FILE"};
  checkOutputFile(parser.value("mcap"), "mcap");
  const std::string dir = QDir::cleanPath(parser.positionalArguments().front()).toStdString();
  if (!QFileInfo(QString::fromStdString(dir)).isDir())
    throw UsageError{"RECORDING_DIR: " + dir + " is not a directory"};
  const model::ArmModel arm = loadRecordingArm(parser, dir);
  const record::Recording rec = record::loadRecording(dir, arm);
  const std::string out = parser.value("mcap").toStdString();
  record::writeMcapRecording(rec, arm, out);
  printJson(
      QJsonObject{{"recording", QString::fromStdString(dir)},
                  {"mcap", QString::fromStdString(out)},
                  {"cycles", static_cast<double>(rec.rows.size())},
                  {"bytes", static_cast<double>(QFileInfo(QString::fromStdString(out)).size())}});
  return kOk;
}

}  // namespace cdhm::cli
