// `cdhm export-urdf`: the arm as URDF (core/io/urdf.h) for RViz2, Foxglove and check_urdf.

#include <QFile>
#include <QSaveFile>
#include <cstdio>

#include "cli_common.h"
#include "commands.h"
#include "core/io/json_reader.h"
#include "core/io/urdf.h"

namespace cdhm::cli {

int exportUrdfCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Writes the arm as URDF: the feed as a prismatic joint, each universal joint as two revolute "
      "joints at its connection block, the links' tubes, masses and inertias from the arm file, the "
      "tip and the tip camera as fixed frames.");
  parser.addOption({"arm", "Arm file (default: the shipped SJTU arm).", "ARM.json"});
  parser.addOption({"out", "Write to FILE (default: standard output).", "FILE"});
  if (!parseArguments(parser, args, 0)) return kOk;
  const model::ArmModel arm = loadArm(parser);
  const std::string urdf = io::armUrdf(arm);
  if (!parser.isSet("out")) {
    std::fwrite(urdf.data(), 1, urdf.size(), stdout);
    return kOk;
  }
  // Whole or not at all: a file that cannot be written is left as it was.
  QSaveFile file(parser.value("out"));
  if (!file.open(QIODevice::WriteOnly) || file.write(urdf.data(), qint64(urdf.size())) != qint64(urdf.size()) || !file.commit())
    throw io::InputError(parser.value("out").toStdString(), "", "cannot be written: " + file.errorString().toStdString());
  return kOk;
}

}  // namespace cdhm::cli
