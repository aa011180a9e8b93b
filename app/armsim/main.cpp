// cdhm-armsim --can <plugin>:<interfaces> [--arm FILE] [--rate HZ] [--log FILE] [--truth FILE] [--fault SPEC]...
// The simulated arm as CAN nodes: 36 cable drives and the feed drive (EPOS2-like), six sensor
// boards, on the buses of the arm file placed on the given interfaces (the console's --can syntax).
// The physics advances one control period per SYNC of the console, so it runs in real time when the
// console does. Prints "cdhm-armsim: ready ..." once the interfaces are up, then one line per
// injected fault and per EMCY; stops cleanly on SIGINT/SIGTERM. Exit status 2 for bad input.

#include <sys/prctl.h>
#include <unistd.h>

#include <QCanBus>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QTimer>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "app/armsim/simulator_plant.h"
#include "core/can/can_bus.h"
#include "core/can/can_log.h"
#include "core/can/emulation/node_set.h"
#include "core/can/interface_spec.h"
#include "core/hw/realtime.h"
#include "core/can/virtual_bus_host.h"
#include "core/env/environment_file.h"
#include "core/io/arm_file.h"
#include "core/io/build_version.h"
#include "core/io/json_reader.h"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

int badInput(const std::string& message) {
  std::fprintf(stderr, "cdhm-armsim: %s\n", message.c_str());
  return 2;
}

// The nodes' clock: the steady clock, except that a stretch of more than 20 ms in which this
// process did not run (a loaded machine) counts as 20 ms. A drive's firmware is never starved; the
// emulator can be, and must not then see the console's heartbeat as lost (it is in a socket
// buffer).
std::int64_t nowUs() {
  static std::int64_t last_real = cdhm::can::steadyMicros(cdhm::can::SteadyClock::now());
  static std::int64_t emulated = last_real;
  const std::int64_t real = cdhm::can::steadyMicros(cdhm::can::SteadyClock::now());
  emulated += std::min<std::int64_t>(real - last_real, 20000);
  last_real = real;
  return emulated;
}

// What the command line asks for, checked.
struct Settings {
  cdhm::io::ArmFile file;
  cdhm::can::BusLayout layout;
  double rate_hz = 0;
  double timeout_s = 2.0;
  int transition_syncs = cdhm::can::emulation::EmulatedDrive::kDefaultTransitionSyncs;
  std::shared_ptr<const cdhm::env::Environment> environment;  // --environment: the solids it touches
};

void addOptions(QCommandLineParser& parser) {
  parser.setApplicationDescription(
      "The simulated arm as CANopen nodes (EPOS2-like drives, potentiometer boards) on CAN "
      "interfaces, "
      "paced by the console's SYNCs.");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addOption(
      {"can",
       "Plugin and interfaces, as the console's: socketcan[:can0,...], virtualcan:can0,can1.",
       "PLUGIN:IFACES"});
  parser.addOption(
      {"arm", "Arm file with its can section (default: the shipped SJTU arm).", "ARM.json"});
  parser.addOption(
      {"rate", "The console's SYNC rate (default: the arm file's controller.rate_hz).", "HZ"});
  parser.addOption(
      {"log", "Write every frame sent and received to FILE in candump format.", "FILE"});
  parser.addOption({"fault",
                    "Inject a fault (repeatable): "
                    "KIND,node=N[,at=SYNC][,count=N][,code=0x8611][,ms=20][,mode=dlc|range]; "
                    "KIND: silence, power-off, reboot, emcy, drop, delay, duplicate, corrupt.",
                    "SPEC"});
  parser.addOption({"connect-timeout", "Seconds to wait for the interfaces (default 2).", "S"});
  parser.addOption({"environment",
                    "The place the arm works in (docs/environments.md): the simulated links touch its solids.",
                    "ENV.json"});
  parser.addOption({"transition-syncs",
                    "SYNCs each enabling step and fault reset of an emulated EPOS2 takes, through its "
                    "transient states (default 5; 0: at once).",
                    "N"});
  parser.addOption({"truth",
                    "Write the simulated arm's truth to FILE, a CSV row per SYNC: true tensions and angles, "
                    "the drives' currents (tests check the console's figures against it).",
                    "FILE"});
  parser.addOption(
      {"exit-with-parent",
       "Stop when the process that started this one ends (tests: no orphan if the test crashes)."});
}

// Parses and checks the command line into `s`. Returns -1 to go on, else the exit status (0 after
// --help, 2 for bad input, said on stderr).
int readSettings(QCommandLineParser& parser, Settings& s) {
  using namespace cdhm;
  if (!parser.parse(QCoreApplication::arguments()))
    return badInput(parser.errorText().toStdString());
  if (parser.isSet("help")) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return 0;
  }
  if (parser.isSet("version")) {
    std::printf("cdhm-armsim %s\n", cdhm::io::buildVersion());
    return 0;
  }
  if (!parser.positionalArguments().isEmpty())
    return badInput("unexpected argument \"" + parser.positionalArguments().first().toStdString() +
                    "\"");
  if (!parser.isSet("can"))
    return badInput("missing --can PLUGIN:IFACES (e.g. --can virtualcan:can0,can1)");

  // The arm and its bus map.
  try {
    s.file = io::loadArmFileWithBusMap(parser.isSet("arm") ? parser.value("arm").toStdString()
                                                           : io::defaultArmFilePath());
  } catch (const io::InputError& e) {
    return badInput(e.what());
  }
  if (parser.isSet("environment")) {
    try {
      s.environment = std::make_shared<const env::Environment>(env::loadEnvironment(parser.value("environment").toStdString()));
    } catch (const io::InputError& e) {
      return badInput(e.what());
    }
  }
  if (!s.file.bus_map)
    return badInput(s.file.model.source + ": the arm file has no can section (the bus map)");
  std::string error;
  if (!can::parseBusLayout(parser.value("can").toStdString(), *s.file.bus_map, s.layout, error))
    return badInput("--can " + error);
  if (!QCanBus::instance()->plugins().contains(QString::fromStdString(s.layout.plugin)))
    return badInput("--can " + parser.value("can").toStdString() + ": no CAN plugin \"" +
                    s.layout.plugin + "\" (plugins here: " +
                    QCanBus::instance()->plugins().join(", ").toStdString() + ")");
  s.rate_hz = s.file.model.controller.rate_hz;
  if (parser.isSet("rate")) {
    bool ok = false;
    s.rate_hz = parser.value("rate").toDouble(&ok);
    if (!ok || !(s.rate_hz >= 1 && s.rate_hz <= 2000))
      return badInput("--rate must be a number in [1, 2000] Hz");
  }
  if (parser.isSet("connect-timeout")) {
    bool ok = false;
    s.timeout_s = parser.value("connect-timeout").toDouble(&ok);
    if (!ok || !(s.timeout_s > 0 && s.timeout_s <= 60))
      return badInput("--connect-timeout must be in (0, 60] s");
  }
  if (parser.isSet("transition-syncs")) {
    bool ok = false;
    s.transition_syncs = parser.value("transition-syncs").toInt(&ok);
    if (!ok || s.transition_syncs < 0 || s.transition_syncs > 1000)
      return badInput("--transition-syncs must be an integer in [0, 1000]");
  }
  return -1;
}

// The SYNC rate the physics assumes, checked once against the wall clock (SYNCs 1 to 201 of bus 0).
class SyncRateCheck {
 public:
  explicit SyncRateCheck(double rate_hz) : m_rate_hz(rate_hz) {}
  void seen(std::int64_t syncs, std::int64_t now_us) {
    if (m_checked) return;
    if (syncs == 1) m_first_us = now_us;
    if (syncs != 201 || m_first_us <= 0) return;
    m_checked = true;
    const double measured_hz = 200.0 / ((now_us - m_first_us) * 1e-6);
    if (std::abs(measured_hz / m_rate_hz - 1.0) > 0.25)
      std::printf(
          "cdhm-armsim: warning: SYNCs come at %.0f Hz but the physics assumes %.0f Hz "
          "(--rate): "
          "simulated time runs at %.2fx real time\n",
          measured_hz, m_rate_hz, measured_hz / m_rate_hz);
  }

 private:
  double m_rate_hz;
  std::int64_t m_first_us = -1;
  bool m_checked = false;
};

// virtualcan: the bus hosted here, on a relay without Nagle's delays (virtual_bus_host.h), unless
// another process hosts it already.
void hostVirtualBus(const cdhm::can::BusLayout& layout, cdhm::can::VirtualBusHost& host) {
  if (layout.plugin != "virtualcan") return;
  std::string error;
  const quint16 port = cdhm::can::virtualCanPort(layout.interfaces.front().name);
  if (!host.listen(port, error))
    std::printf("cdhm-armsim: warning: not hosting the virtual bus (%s): another process hosts it\n",
                error.c_str());
}

// The --fault options, in order; false with the first one's error.
bool addFaults(const QStringList& specs, cdhm::can::emulation::NodeSet& nodes, std::string& error) {
  for (const QString& spec : specs) {
    cdhm::can::emulation::FaultSpec fault;
    if (!cdhm::can::emulation::parseFaultSpec(spec.toStdString(), fault, error) || !nodes.addFault(fault, error))
      return false;
  }
  return true;
}

// --truth FILE: the simulated arm's truth, a CSV row per SYNC (SimulatorPlant::writeTruthTo).
using TruthFile = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;
bool openTruth(const QCommandLineParser& parser, cdhm::armsim::SimulatorPlant& plant, TruthFile& truth, std::string& error) {
  if (!parser.isSet("truth")) return true;
  truth.reset(std::fopen(parser.value("truth").toLocal8Bit().constData(), "w"));
  if (!truth) {
    error = "--truth " + parser.value("truth").toStdString() + ": cannot write: " + std::strerror(errno);
    return false;
  }
  plant.writeTruthTo(truth.get());
  return true;
}

// The line tests and scripts wait for.
void printReady(cdhm::can::emulation::NodeSet& nodes, const cdhm::can::BusLayout& layout, double rate_hz,
                const std::string& scheduling) {
  std::string where;
  for (const cdhm::can::InterfaceSpec& i : layout.interfaces) where += (where.empty() ? "" : ", ") + i.name;
  std::printf("cdhm-armsim: ready: %d drives and %d boards on %s:%s at %.0f Hz (%s)\n", nodes.driveCount(),
              nodes.boardCount(), layout.plugin.c_str(), where.c_str(), rate_hz, scheduling.c_str());
  std::fflush(stdout);
}

void reportStopped(cdhm::can::emulation::NodeSet& nodes, const cdhm::can::CandumpLog& log) {
  int enabled = 0, in_fault = 0;
  for (int i = 0; i < nodes.driveCount(); ++i) {
    enabled += nodes.drive(i).motorEnabled();
    in_fault += nodes.drive(i).driveState() == cdhm::can::DriveState::kFault;
  }
  std::printf(
      "cdhm-armsim: stopped after %lld SYNCs; drives: %d enabled, %d in fault; %llu frames "
      "logged\n",
      static_cast<long long>(nodes.syncCount(0)), enabled, in_fault,
      static_cast<unsigned long long>(log.lines()));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char* argv[]) {
  using namespace cdhm;
  QCoreApplication app(argc, argv);
  QCoreApplication::setApplicationName("cdhm-armsim");
  QCoreApplication::setApplicationVersion(io::buildVersion());
  can::quietCanPluginLogging();
  QCommandLineParser parser;
  addOptions(parser);
  Settings settings;
  if (const int status = readSettings(parser, settings); status >= 0) return status;
  const model::ArmModel& arm = settings.file.model;
  const can::BusMap& map = *settings.file.bus_map;
  const can::BusLayout& layout = settings.layout;
  const double rate_hz = settings.rate_hz, timeout_s = settings.timeout_s;
  std::string error;

  // The plant behind the nodes, and the faults to inject.
  armsim::SimulatorPlant plant(arm, map, settings.environment.get());
  can::emulation::NodeSet nodes(map, layout.interface_of_bus, plant, 1.0 / rate_hz);
  for (int i = 0; i < nodes.driveCount(); ++i) nodes.drive(i).setTransitionSyncs(settings.transition_syncs);
  if (!addFaults(parser.values("fault"), nodes, error)) return badInput("--fault " + error);
  can::CandumpLog log;
  if (parser.isSet("log") && !log.open(parser.value("log").toStdString(), error))
    return badInput("--log " + error);
  TruthFile truth(nullptr, &std::fclose);
  if (!openTruth(parser, plant, truth, error)) return badInput(error);

  // This thread answers every SYNC and relays the virtual bus: real-time priority, like the
  // console's CAN I/O thread (realtime.h), where the process may have it.
  std::string rt_why;
  const bool realtime = hw::setRealtimePriority(hw::kBusThreadPriority, &rt_why);
  std::string lock_why;
  const bool locked = hw::lockMemory(&lock_why);
  can::VirtualBusHost host;
  hostVirtualBus(layout, host);
  // The interfaces, on this thread.
  can::CanBusSet buses({layout.plugin, layout.interfaces, timeout_s, {}});
  if (!buses.open(error)) {
    std::fprintf(stderr, "cdhm-armsim: %s\n", error.c_str());
    return 1;
  }
  if (log.isOpen()) buses.setLog(&log);

  std::vector<can::emulation::BusFrame> out;
  out.reserve(256);
  auto sendAndReport = [&] {
    for (const can::emulation::BusFrame& f : out) buses.write(f.bus, f.frame);
    out.clear();
    for (const std::string& e : nodes.takeEvents()) std::printf("cdhm-armsim: %s\n", e.c_str());
    std::fflush(stdout);
  };
  SyncRateCheck rate_check(rate_hz);
  buses.setFrameHandler([&](int bus, const can::Frame& f, std::int64_t) {
    const std::int64_t now = nowUs();
    nodes.receive(bus, f, now, out);
    sendAndReport();
    if (bus == 0 && f.id == 0x080 && f.dlc == 0) rate_check.seen(nodes.syncCount(0), now);
  });
  buses.setEventHandler([](const can::BusEvent& e) {
    std::printf("cdhm-armsim: bus: %s\n", e.text.data());
    std::fflush(stdout);
  });
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (parser.isSet("exit-with-parent")) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() == 1) g_stop.store(true);  // the parent is already gone
  }
  QTimer tick;
  tick.setTimerType(Qt::PreciseTimer);
  bool in_tick = false;
  QObject::connect(&tick, &QTimer::timeout, [&] {
    if (g_stop.load()) {
      app.quit();
      return;
    }
    if (in_tick) return;
    in_tick = true;
    // Frames that waited in the sockets while this process was not scheduled come first (through
    // the relay and on to the devices: a few rounds): a heartbeat in a buffer is not a lost one.
    for (int round = 0; round < 3; ++round)
      QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents);
    nodes.tick(nowUs(), out);
    sendAndReport();
    in_tick = false;
  });
  tick.start(2);

  nodes.powerOnAll(nowUs(), out);
  sendAndReport();
  printReady(nodes, layout, rate_hz,
             (realtime ? "real-time priority" : "ordinary scheduler: " + rt_why) +
                 (locked ? ", memory locked" : ", " + lock_why));
  app.exec();
  buses.close();
  log.flush();
  reportStopped(nodes, log);
  return 0;
}
