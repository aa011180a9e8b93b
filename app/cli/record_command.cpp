// `cdhm record --out DIR [--seconds S | --cycles N] [--arm ARM.json] [--formats csv,mcap]`: runs
// the simulated arm in real time on the control thread (a slow sine on joint 1) and records it as
// the console does (recorder.h): DIR/telemetry.csv, DIR/controller.jsonl, DIR/recording.mcap,
// DIR/events.log, DIR/header.json. For recording tests and data to
// replay. --cycles stops after that many control cycles however long the machine takes for them
// (a slow or instrumented build runs fewer a second).

#include <QJsonObject>
#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include "cli_common.h"
#include "commands.h"
#include "core/runtime/control_loop.h"
#include "core/record/recorder.h"
#include "core/sim/simulated_arm.h"

namespace cdhm::cli {

int recordCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription("Records the simulated arm running a slow sine on joint 1, in real time.");
  parser.addOption({"out", "Recording directory (created if missing).", "DIR"});
  parser.addOption({"seconds", "How long to record (default 10, at most 3600).", "S"});
  parser.addOption({"cycles", "Record at least this many control cycles instead, however long they take (at most 360000).", "N"});
  parser.addOption({"arm", "Arm file (default: the shipped SJTU arm).", "ARM.json"});
  parser.addOption({"formats", "What to write: csv, mcap or csv,mcap (default).", "LIST"});
  if (!parseArguments(parser, args, 0)) return kOk;
  if (!parser.isSet("out")) throw UsageError{"missing --out DIR"};
  double seconds = 10;
  if (parser.isSet("seconds")) {
    const auto v = parseNumberList(parser.value("seconds"), "seconds");
    if (v.size() != 1 || !(v[0] > 0 && v[0] <= 3600)) throw UsageError{"--seconds takes one number in (0, 3600]"};
    seconds = v[0];
  }
  long cycles = 0;  // 0: by --seconds
  if (parser.isSet("cycles")) {
    if (parser.isSet("seconds")) throw UsageError{"--cycles and --seconds exclude each other"};
    const auto v = parseNumberList(parser.value("cycles"), "cycles");
    if (v.size() != 1 || !(v[0] >= 1 && v[0] <= 360000) || v[0] != std::floor(v[0]))
      throw UsageError{"--cycles takes one whole number in [1, 360000]"};
    cycles = static_cast<long>(v[0]);
    seconds = 3600;
  }
  record::RecordingFormats formats;
  if (parser.isSet("formats")) {
    const QStringList list = parser.value("formats").split(',');
    formats = {list.contains("csv"), list.contains("mcap")};
    for (const QString& f : list)
      if (f != "csv" && f != "mcap") throw UsageError{"--formats: unknown format \"" + f.toStdString() + "\" (csv, mcap)"};
  }
  const model::ArmModel arm = loadSimulatedArm(parser);
  sim::SimulatedArm hw(arm);
  runtime::ControlCycle cycle(arm, hw);
  runtime::ControlLoop loop(arm, cycle, arm.controller.rate_hz);
  record::Recorder recorder(arm);
  std::string error;
  if (!cycle.connect(error)) throw std::runtime_error(error);
  if (!recorder.start(parser.value("out").toStdString(), QJsonObject{{"command", args.join(' ')}}, error, nullptr, formats))
    throw UsageError{"--out: " + error};
  loop.setSink(&recorder);
  using K = runtime::Command::Kind;
  loop.post(runtime::Command::of(K::kLatch));
  loop.post(runtime::Command::of(K::kStart));
  loop.start();
  const auto start = std::chrono::steady_clock::now();
  runtime::Command targets = runtime::Command::of(K::kSetTargets);
  for (;;) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (t >= seconds) break;
    if (cycles > 0) {
      loop.updateSnapshot();
      if (static_cast<long>(loop.snapshot().loop.cycles) >= cycles) break;
    }
    targets.targets_rad[0] = 2.0 * std::numbers::pi / 180 * std::sin(2 * std::numbers::pi * t / 4.0);
    loop.post(targets);
    runtime::Transition tr;
    while (loop.takeTransition(tr))
      recorder.event(std::string(runtime::stateName(tr.from)) + " -> " + runtime::stateName(tr.to) + " (" + tr.cause.data() + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  loop.detachSink();
  loop.stop();
  recorder.stop();
  printJson(QJsonObject{{"directory", parser.value("out")},
                        {"rows", static_cast<double>(recorder.rowsWritten())},
                        {"dropped", static_cast<double>(recorder.dropped())},
                        {"error", QString::fromStdString(recorder.error())}});
  return recorder.error().empty() ? kOk : kFailure;
}

}  // namespace cdhm::cli
