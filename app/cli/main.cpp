// cdhm: headless tools for the cable-driven hyper-redundant manipulator (docs/cli.md).

#include <QCoreApplication>
#include <clocale>
#include <cstdio>
#include <exception>
#include <functional>
#include <map>

#include "cli_common.h"
#include "commands.h"
#include "core/io/build_version.h"
#include "core/io/json_reader.h"

namespace {

struct Command {
  std::function<int(const QStringList&)> run;
  const char* summary;
};

const std::map<QString, Command>& commands() {
  static const std::map<QString, Command> table = {
      {"kinematics", {cdhm::cli::kinematicsCommand, "cable path lengths, tip and joint centres for given angles"}},
      {"sim-check", {cdhm::cli::simCheckCommand, "the simulated arm's static state after pretension (tensions, droop)"}},
      {"record", {cdhm::cli::recordCommand, "record the simulated arm in real time (telemetry, events, header)"}},
      {"run", {cdhm::cli::runCommand, "run an experiment file on the simulated arm (summary.json, telemetry.csv)"}},
      {"calibrate", {cdhm::cli::calibrateCommand, "fit the joint sensors' ADC mappings and write the calibration file"}},
      {"export-urdf", {cdhm::cli::exportUrdfCommand, "write the arm as URDF (RViz2, Foxglove, check_urdf)"}},
      {"can-map", {cdhm::cli::canMapCommand, "print an arm file's can section: its drives and boards over K buses"}},
      {"convert", {cdhm::cli::convertCommand, "convert a CSV recording into an MCAP recording (Foxglove, PlotJuggler)"}},
      {"replay", {cdhm::cli::replayCommand, "replay a recording through the controller with other gains (offline tuning)"}},
      {"sweep", {cdhm::cli::sweepCommand, "run an experiment many times with fields varied (grid, Latin hypercube), then results.csv"}},
      {"doctor", {cdhm::cli::doctorCommand, "check this machine for the console or a CAN arm: real time, interfaces, display"}},
  };
  return table;
}

void printUsage(FILE* out) {
  std::fputs("usage: cdhm <command> [options]   (cdhm <command> --help for its options; cdhm --version)\n\ncommands:\n", out);
  for (const auto& [name, cmd] : commands()) std::fprintf(out, "  %-12s %s\n", qPrintable(name), cmd.summary);
}

}  // namespace

int main(int argc, char* argv[]) {
  QCoreApplication app(argc, argv);
  // QCoreApplication sets the locale from the environment: numbers in CSV and JSON stay "1.25"
  // under a decimal-comma locale (results.csv, telemetry.csv are the same bytes on every host).
  std::setlocale(LC_NUMERIC, "C");
  QCoreApplication::setApplicationName("cdhm");
  QCoreApplication::setApplicationVersion(cdhm::io::buildVersion());
  QStringList args = QCoreApplication::arguments();
  if (args.size() == 2 && (args[1] == "--version" || args[1] == "-v" || args[1] == "version")) {
    std::printf("cdhm %s\n", cdhm::io::buildVersion());
    return cdhm::cli::kOk;
  }
  if (args.size() < 2 || args[1] == "--help" || args[1] == "-h") {
    printUsage(args.size() < 2 ? stderr : stdout);
    return args.size() < 2 ? cdhm::cli::kBadInput : cdhm::cli::kOk;
  }
  const QString name = args[1];
  const auto it = commands().find(name);
  if (it == commands().end()) {
    std::fprintf(stderr, "cdhm: unknown command \"%s\"\n", qPrintable(name));
    printUsage(stderr);
    return cdhm::cli::kBadInput;
  }
  args.removeAt(1);
  args[0] = "cdhm " + name;
  try {
    return it->second.run(args);
  } catch (const cdhm::cli::UsageError& e) {
    std::fprintf(stderr, "cdhm %s: %s\n", qPrintable(name), e.message.c_str());
    return cdhm::cli::kBadInput;
  } catch (const cdhm::io::InputError& e) {
    std::fprintf(stderr, "cdhm %s: %s\n", qPrintable(name), e.what());
    return cdhm::cli::kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdhm %s: error: %s\n", qPrintable(name), e.what());
    return cdhm::cli::kFailure;
  }
}
