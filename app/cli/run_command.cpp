// `cdhm run EXPERIMENT.json --out DIR [--arm ARM.json] [--mcap FILE] [--hardware PLUGIN[:IFACES]
// [--can-log FILE] [--home-feed] [--drive-mode position|interpolated]]`: an experiment on the
// simulated arm in lockstep, or with --hardware on a CAN arm in real time (the real arm on
// socketcan, or cdhm-armsim on virtualcan); writes DIR/summary.json and DIR/telemetry.csv (and
// with --mcap the run as an MCAP recording) and prints the summary (docs/cli.md).

#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "core/can/can_bus.h"
#include "core/can/interface_spec.h"
#include "core/hw/realtime.h"
#include "core/env/environment_file.h"
#include "core/io/arm_file.h"
#include "core/can/can_arm.h"
#include "core/experiment/experiment.h"
#include "core/experiment/experiment_runner.h"
#include "core/sim/simulated_arm_factory.h"

namespace cdhm::cli {
namespace {

// What a steered run did that its operator reads first: the stops of the feed, the clamping, and
// where the steered path went.
void noteSteering(const QJsonObject& summary, const std::string& out_dir) {
  if (!summary.contains("steer")) return;
  const QJsonObject s = summary["steer"].toObject();
  for (const auto& v : s["stops"].toArray())
    std::fprintf(stderr, "cdhm run: t = %.2f s: the feed stopped: %s\n", v.toObject()["t_s"].toDouble(),
                 v.toObject()["reason"].toString().toUtf8().constData());
  if (s["clamped"].toInt() > 0)
    std::fprintf(stderr, "cdhm run: the curvature was clamped %d time(s) to %.0f deg/m\n", s["clamped"].toInt(),
                 s["curvature_limit_deg_per_m"].toDouble());
  std::fprintf(stderr, "cdhm run: the steered path (%.3f m) is in %s/steered-path.json\n", s["length_m"].toDouble(),
               out_dir.c_str());
}


// The bus figures of a hardware run, for summary.json.
QJsonObject canSummary(const can::CanArm& arm, const can::BusLayout& layout,
                       const can::BusMap& map) {
  QJsonArray interfaces;
  const auto& loads = arm.busLoads();
  for (std::size_t i = 0; i < layout.interfaces.size(); ++i) {
    QJsonArray buses;
    for (int b : layout.interfaces[i].buses)
      buses.append(QString::fromStdString(map.buses[static_cast<std::size_t>(b)].name));
    const can::BusCounters c =
        const_cast<can::CanArm&>(arm).transport().counters(static_cast<int>(i));
    interfaces.append(QJsonObject{{"name", QString::fromStdString(layout.interfaces[i].log_name)},
                                  {"buses", buses},
                                  {"load_percent", 100.0 * loads[i].load_fraction},
                                  {"max_rate_hz", loads[i].max_rate_hz},
                                  {"tx_frames", static_cast<double>(c.tx_frames)},
                                  {"rx_frames", static_cast<double>(c.rx_frames)},
                                  {"tx_errors", static_cast<double>(c.tx_errors)}});
  }
  const can::CanArmCounters& k = arm.counters();
  return QJsonObject{{"plugin", QString::fromStdString(layout.plugin)},
                     {"interfaces", interfaces},
                     {"syncs", static_cast<double>(k.cycles)},
                     {"feedback_missed", static_cast<double>(k.missed)},
                     {"frames_rejected", static_cast<double>(k.rejected)},
                     {"frames_duplicated", static_cast<double>(k.duplicates)},
                     {"frames_late", static_cast<double>(k.late)},
                     {"frames_unexpected", static_cast<double>(k.unexpected)},
                     {"setpoints_limited", static_cast<double>(k.limited)}};
}

// `--hardware`: the experiment in real time on the CAN arm of the arm file's bus map, placed on the
// given interfaces.
int runOnHardware(const QCommandLineParser& parser, const std::string& experiment_path, const std::string& out_dir) {
  can::quietCanPluginLogging();
  const io::ArmFile file = io::loadArmFileWithBusMap(
      parser.isSet("arm") ? parser.value("arm").toStdString() : io::defaultArmFilePath());
  if (!file.bus_map)
    throw UsageError{"--hardware: " + file.model.source +
                     " has no can section (the buses, drives and boards)"};
  can::BusMap map = *file.bus_map;
  if (parser.isSet("drive-mode")) {
    const QString mode = parser.value("drive-mode");
    if (mode == "position") map.drive_mode = can::DriveMode::kPosition;
    else if (mode == "interpolated") map.drive_mode = can::DriveMode::kInterpolated;
    else throw UsageError{"--drive-mode must be position or interpolated, got \"" + mode.toStdString() + "\""};
  }
  double timeout_s = 2.0;
  if (parser.isSet("connect-timeout")) {
    bool ok = false;
    timeout_s = parser.value("connect-timeout").toDouble(&ok);
    if (!ok || !(timeout_s > 0 && timeout_s <= 60))
      throw UsageError{"--connect-timeout must be in (0, 60] s"};
  }
  const experiment::Experiment e = experiment::loadExperiment(experiment_path, file.model);
  model::ArmModel arm = file.model;
  arm.controller = e.controller;
  arm.sim = e.sim;
  can::CanArmTarget target;
  std::string error;
  if (!can::parseCanArmTarget(map, parser.value("hardware").toStdString(), e.controller.rate_hz, timeout_s,
                                  target, error))
    throw UsageError{"--hardware " + error};
  checkCanPlugin(target.layout.plugin, "--hardware " + parser.value("hardware").toStdString());
  target.log_path = parser.value("can-log").toStdString();
  target.home_feed = parser.isSet("home-feed");
  const can::BusLayout& layout = target.layout;
  const std::string& report = target.bus_load_report;
  if (std::string why; !hw::lockMemory(&why)) std::fprintf(stderr, "cdhm run: %s\n", why.c_str());
  const std::unique_ptr<can::CanArm> can_arm = can::makeCanArm(arm, map, target);
  can::CanArm& hw = *can_arm;
  std::fprintf(stderr, "cdhm run: CAN bus load: %s\n", report.c_str());
  std::fprintf(stderr,
               "cdhm run: connecting %zu drives and %zu boards on %s, then running \"%s\" for %g s "
               "in real time\n",
               map.drives.size(), map.boards.size(), layout.plugin.c_str(), e.name.c_str(),
               e.duration_s);
  experiment::RunSetup setup;
  setup.real_time = true;
  // Each cycle's time from its last feedback frame to its last setpoint written (CanArm's).
  std::vector<double> latency_us;
  latency_us.reserve(static_cast<std::size_t>(e.duration_s * arm.controller.rate_hz) + 16);
  setup.after_cycle = [&] {
    if (hw.lastFeedbackToSetpointUs() >= 0) latency_us.push_back(hw.lastFeedbackToSetpointUs());
  };
  setup.annotate = [&](QJsonObject& summary) {
    QJsonObject c = canSummary(hw, layout, map);
    c["feedback_to_setpoint_us"] = experiment::percentiles(latency_us);
    c["drive_mode"] = map.drive_mode == can::DriveMode::kInterpolated ? "interpolated" : "position";
    c["feed_homed"] = hw.feedHomed();
    summary["can"] = c;
  };
  setup.on_start = [&hw, &arm] {
    if (hw.feedHomed())
      std::fprintf(stderr, "cdhm run: the feed was homed: it is at %.1f mm\n", 1000.0 * arm.feed.homePositionM());
    std::fputs("cdhm run: connected; running\n", stderr);
    std::fflush(stderr);
  };
  if (e.pretension && !hw.capabilities().measures_tension)
    std::fprintf(stderr,
                 "cdhm run: %s has no motors.current, so the drives' currents say nothing of the cables and "
                 "the pretension step is skipped: the arm is latched as found and must be pretensioned beforehand\n",
                 arm.source.c_str());
  else if (e.pretension)
    std::fprintf(stderr, "cdhm run: pretension to %.0f N, each cable's tension read from its drive's current\n",
                 arm.cable.pretension_N);
  setup.mcap_path = parser.value("mcap").toStdString();
  const experiment::ExperimentResult r = experiment::runExperimentOn(e, arm, hw, setup, out_dir);
  hw.disconnect();  // drives disabled, nodes pre-operational, interfaces closed
  std::uint64_t tx = 0, rx = 0;
  for (int b = 0; b < hw.transport().busCount(); ++b) {
    tx += hw.transport().counters(b).tx_frames;
    rx += hw.transport().counters(b).rx_frames;
  }
  std::fprintf(stderr, "cdhm run: CAN: %llu frames sent, %llu received%s\n",
               static_cast<unsigned long long>(tx), static_cast<unsigned long long>(rx),
               target.log_path.empty() ? "" : ", every one in the CAN log");
  noteSteering(r.summary, out_dir);
  printJson(r.summary);
  return kOk;
}

}  // namespace

int runCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Runs an experiment file on the simulated arm in lockstep (simulated time, deterministic for "
      "a "
      "seed), or with --hardware on a CAN arm in real time, writes DIR/summary.json and "
      "DIR/telemetry.csv, and prints the summary.");
  parser.addPositionalArgument("EXPERIMENT.json", "The experiment file (docs/cli.md).");
  parser.addOption({"out", "Output directory (created if missing).", "DIR"});
  parser.addOption({"arm", "Arm file (default: the shipped SJTU arm).", "ARM.json"});
  parser.addOption({"mcap", "Also write the run as an MCAP recording (docs/mcap.md).", "FILE"});
  parser.addOption({"environment",
                    "The place the arm works in (docs/environments.md), instead of the experiment's "
                    "\"environment\": the simulated arm touches its solids, clearance is measured every cycle, "
                    "the virtual fixture keeps the margin.",
                    "ENV.json"});
  parser.addOption({"hardware",
                    "Run on a CAN arm in real time: socketcan (the arm file's interfaces), "
                    "socketcan:can0,can1,..., "
                    "or virtualcan:can0,can1 against cdhm-armsim.",
                    "PLUGIN[:IFACES]"});
  parser.addOption({"can-log",
                    "With --hardware: every CAN frame sent and received, in candump format.",
                    "FILE"});
  parser.addOption(
      {"connect-timeout", "With --hardware: seconds to wait for the interfaces (default 2).", "S"});
  parser.addOption({"drive-mode",
                    "With --hardware: the drives' mode, position (EPOS2 Position Mode) or interpolated "
                    "(Interpolated Position Mode), instead of the arm file's can.drive_mode.",
                    "MODE"});
  parser.addOption({"home-feed",
                    "With --hardware: home the feed first if it has not been homed since power-on "
                    "(it retracts to its stop); without it such a run is refused."});
  if (!parseArguments(parser, args, 1)) return kOk;
  if (parser.positionalArguments().isEmpty()) throw UsageError{"missing EXPERIMENT.json"};
  if (!parser.isSet("out")) throw UsageError{"missing --out DIR"};
  if (!parser.isSet("hardware") && (parser.isSet("can-log") || parser.isSet("connect-timeout") ||
                                    parser.isSet("home-feed") || parser.isSet("drive-mode")))
    throw UsageError{"--can-log, --connect-timeout, --home-feed and --drive-mode need --hardware"};
  const std::string experiment_path = parser.positionalArguments().first().toStdString();
  const std::string out_dir = parser.value("out").toStdString();
  checkOutputDirectory(parser.value("out"), "out");
  // --mcap DIR/run.mcap: the file may go into the output directory the run creates.
  if (parser.isSet("mcap") && QFileInfo(parser.value("mcap")).absolutePath() != QFileInfo(parser.value("out")).absoluteFilePath())
    checkOutputFile(parser.value("mcap"), "mcap");

  if (!parser.isSet("hardware")) {
    const model::ArmModel arm = loadSimulatedArm(parser);
    experiment::Experiment e = experiment::loadExperiment(experiment_path, arm);
    if (parser.isSet("environment"))
      e.environment = std::make_shared<const env::Environment>(env::loadEnvironment(parser.value("environment").toStdString()));
    const experiment::ExperimentResult r = experiment::runExperiment(e, arm, sim::simulatedArmFactory, out_dir, parser.value("mcap").toStdString());
    noteSteering(r.summary, out_dir);
    printJson(r.summary);
    return kOk;
  }

  return runOnHardware(parser, experiment_path, out_dir);
}

}  // namespace cdhm::cli
