#pragma once
// The subcommands of `cdhm`; each takes its arguments with the program name first and returns the
// exit status. They throw UsageError or io::InputError for bad input (exit 2).

#include <QStringList>

namespace cdhm::cli {
int kinematicsCommand(const QStringList& args);
int runCommand(const QStringList& args);
int simCheckCommand(const QStringList& args);
int recordCommand(const QStringList& args);
int calibrateCommand(const QStringList& args);
int replayCommand(const QStringList& args);
int exportUrdfCommand(const QStringList& args);
int convertCommand(const QStringList& args);
int doctorCommand(const QStringList& args);
int canMapCommand(const QStringList& args);
int sweepCommand(const QStringList& args);
}  // namespace cdhm::cli
