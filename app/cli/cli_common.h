#pragma once
// Shared pieces of the `cdhm` subcommands: exit codes, argument parsing, JSON output.

#include <QCommandLineParser>
#include <QJsonObject>
#include <QStringList>
#include <string>

#include "core/model/arm_model.h"
#include "core/record/recording_loader.h"

namespace cdhm::cli {

/// Exit statuses of every subcommand (docs/cli.md).
enum ExitCode { kOk = 0, kFailure = 1, kBadInput = 2 };

/// Bad command-line input: printed as "cdhm <command>: <message>" with exit status 2.
struct UsageError {
  std::string message;
};

/// Parses `args` (program name first) with `parser`; throws UsageError on unknown options or
/// excess positional arguments, prints help and returns false for --help.
bool parseArguments(QCommandLineParser& parser, const QStringList& args, int max_positional);

/// Loads the arm given by --arm, or the default arm file.
model::ArmModel loadArm(const QCommandLineParser& parser);

/// loadArm for a command that simulates it: also throws io::InputError naming the file where no
/// physics step can simulate the arm (sim::simulationRefusal).
model::ArmModel loadSimulatedArm(const QCommandLineParser& parser);

/// The arm a recording (a directory or an MCAP file, `recording`) was made with: --arm, or the
/// arm file its header names; throws io::InputError naming the header when that is missing here.
model::ArmModel loadRecordingArm(const QCommandLineParser& parser, const std::string& recording);

/// Throws UsageError naming `option` when `path` cannot be created as a file (its directory
/// missing, a directory in its place), without creating anything.
void checkOutputFile(const QString& path, const char* option);

/// Parses a list of comma-separated numbers; throws UsageError naming `option` on a bad entry.
std::vector<double> parseNumberList(const QString& text, const char* option);

/// Throws UsageError naming `option` when the directory `dir` could not be created or written
/// (a file in its place or on its way, an unwritable parent), without creating anything.
void checkOutputDirectory(const QString& dir, const char* option);

/// Throws UsageError naming `option` when no CAN plugin `plugin` is installed (QCanBus::plugins()).
void checkCanPlugin(const std::string& plugin, const std::string& option);

/// Prints a JSON object on stdout, indented, with a trailing newline.
void printJson(const QJsonObject& object);

}  // namespace cdhm::cli
