// `cdhm doctor [--arm FILE] [--can PLUGIN[:IFACES]]` (issue 33): app/doctor/system_check.h's
// findings for the chosen way of running. Exit 0 when everything the mode needs is there, 1
// otherwise; a bad arm file or --can is a finding, not a usage error.

#include <cstdio>

#include "app/doctor/system_check.h"
#include "cli_common.h"
#include "commands.h"

namespace cdhm::cli {

int doctorCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Checks what running the console or cdhm needs on this machine, and says for each what to do: the arm file, "
      "real-time priority and memory locking, the CAN interfaces (with --can), a display, the CPU governor. Exit "
      "status 0 when all that the mode needs is there, 1 otherwise.");
  parser.addOption({"arm", "Arm file (default: the shipped SJTU arm).", "ARM.json"});
  parser.addOption({"can", "Check for a CAN arm on PLUGIN[:IFACES], as the console's --can takes it.", "PLUGIN[:IFACES]"});
  if (!parseArguments(parser, args, 0)) return kOk;
  const doctor::Request request{parser.value("arm").toStdString(), parser.value("can").toStdString()};
  const doctor::Findings findings = doctor::checkSystem(request);
  std::fputs(doctor::findingsText(request, findings).c_str(), stdout);
  return findings.allNeededThere() ? kOk : kFailure;
}

}  // namespace cdhm::cli
