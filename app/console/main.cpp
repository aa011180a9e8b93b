// cdhm-console: the operator console. Starts on the embedded simulated arm (--sim, the default),
// or on a CAN arm (--can PLUGIN[:IFACES], the syntax of `cdhm run --hardware`).
//
//   cdhm-console [--sim | --can PLUGIN[:IFACES] [--connect-timeout S] [--can-log FILE] [--home-feed]] [--arm FILE]
//                [--environment FILE] [--sim-hidden FILE] [--camera SOURCE] [--lang en|zh_CN] [--record DIR] [--demo]
//                [--monitor [ADDR:]PORT --monitor-token-file FILE [--monitor-cert FILE --monitor-key FILE]
//                 [--monitor-clients N]] [--screenshot FILE [--after-s S] [--preset NAME] [--path NAME]]

#include <QApplication>
#include <QCommandLineParser>
#include <QPixmap>
#include <QScreen>
#include <QSettings>
#include <QTimer>
#include <cstdio>
#include <numbers>
#include <optional>

#include "core/io/build_version.h"
#include "arm_connection.h"
#include "core/can/can_arm_factory.h"
#include "core/hw/realtime.h"
#include "core/env/environment_file.h"
#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/monitor/monitor.h"
#include "core/planning/path_presets.h"
#include "core/session/session.h"
#include "core/sim/simulated_arm_factory.h"
#include "demo.h"
#include "widgets/camera_feed.h"
#include "language.h"
#include "main_window.h"
#include "monitor_control.h"
#include "widgets/arm_view_widget.h"
#include "widgets/event_log_widget.h"
#include "widgets/joint_target_panel.h"
#include "widgets/trajectory_panel.h"

namespace {

// The options, for the console and for --help (which needs no display: it runs before the
// QApplication exists, on a QCoreApplication of its own).
void addOptions(QCommandLineParser& parser) {
  parser.setApplicationDescription(QApplication::translate("main", "Operator console for the cable-driven snake arm."));
  parser.addHelpOption();
  parser.addVersionOption();  // handled in main() before the application
  parser.addOption({"sim", QApplication::translate("main", "Run on the embedded simulated arm (default).")});
  parser.addOption({"arm", QApplication::translate("main", "Arm file (default: the shipped SJTU arm)."), "FILE"});
  parser.addOption({"can", QApplication::translate("main", "Run on a CAN arm instead: socketcan (the arm file's interfaces), socketcan:can0,can1,..., or virtualcan:can0,can1 against cdhm-armsim. An arm that does not connect leaves the window open on no arm, with the reason (also on stderr) and the Connect dialog; with --screenshot the console exits with status 2 instead."), "PLUGIN[:IFACES]"});
  parser.addOption({"connect-timeout", QApplication::translate("main", "With --can: seconds to wait for each interface (default 2)."), "S"});
  parser.addOption({"can-log", QApplication::translate("main", "With --can: write every CAN frame sent and received to FILE, in candump format."), "FILE"});
  parser.addOption({"home-feed", QApplication::translate("main", "With --can: home the feed at connect if it has not been homed since power-on (it retracts to its stop); without it such a connect is refused.")});
  parser.addOption({"environment", QApplication::translate("main", "The place the arm works in (docs/environments.md): drawn in the 3D view, clearance every cycle, the virtual fixture keeps the margin; the simulated arm touches its solids."), "FILE"});
  parser.addOption({"sim-hidden", QApplication::translate("main", "Solids in FILE (an environment file) that only the simulated arm touches: not drawn, not in the clearance, unknown to the observer, which must find them (docs/observer.md)."), "FILE"});
  parser.addOption({"camera", QApplication::translate("main", "The tip camera's image from SOURCE instead of the simulated one: a camera (its id, e.g. /dev/video0, its name, or default) or a video file or stream URL (docs/tip-camera.md)."), "SOURCE"});
  parser.addOption({"lang", QApplication::translate("main", "Language: en or zh_CN (default: the system's, or the last chosen)."), "LANG"});
  parser.addOption({"record", QApplication::translate("main", "Record the session to DIR (telemetry, events, header)."), "DIR"});
  parser.addOption({"monitor", QApplication::translate("main", "Serve the arm live and read-only over the Foxglove WebSocket protocol on PORT (loopback), or ADDR:PORT (* for every interface): docs/monitor.md. Needs --monitor-token-file."), "[ADDR:]PORT"});
  parser.addOption({"monitor-token-file", QApplication::translate("main", "The token the monitor's clients give as ?token= (the file's first line, at least 8 characters)."), "FILE"});
  parser.addOption({"monitor-cert", QApplication::translate("main", "With --monitor: TLS (wss://) with this PEM certificate (and --monitor-key)."), "FILE"});
  parser.addOption({"monitor-key", QApplication::translate("main", "With --monitor: the certificate's PEM private key."), "FILE"});
  parser.addOption({"monitor-clients", QApplication::translate("main", "With --monitor: at most N clients at once (default 20)."), "N"});
  parser.addOption({"demo", QApplication::translate("main", "Run the paper's experiments one after another with captions.")});
  parser.addOption({"screenshot", QApplication::translate("main", "Save the whole window to FILE after --after-s seconds and exit."), "FILE"});
  parser.addOption({"after-s", QApplication::translate("main", "Seconds to run before the screenshot (default 8)."), "S"});
  parser.addOption({"fill-screen", QApplication::translate("main", "Fill the screen with the window (under Xvfb, which has no window manager to maximise it).")});
  parser.addOption({"run", QApplication::translate("main", "Pretension (on CAN: enable) and start the arm at launch; then run --preset or trace --path.")});
  parser.addOption({"preset", QApplication::translate("main", "Preset to run once the arm runs (with --run or --screenshot): %1.").arg(cdhm::widgets::JointTargetPanel::presetNames().join(", ")), "NAME"});
  parser.addOption({"path", QApplication::translate("main", "Path preset (%1) or path file (*.json, *.csv) to load in the trajectory panel; with --run or --screenshot it is traced once the arm runs.").arg(QString::fromStdString(cdhm::planning::presetNames())), "NAME"});
}

bool asksForHelp(int argc, char* argv[]) {
  for (int i = 1; i < argc; ++i) {
    const QByteArray a(argv[i]);
    if (a == "-h" || a == "--help" || a == "-?" || a == "--help-all") return true;
  }
  return false;
}

// --version without a display (issue 33): answered before the application, which needs one.
bool printedVersion(int argc, char* argv[]) {
  for (int i = 1; i < argc; ++i)
    if (QByteArray(argv[i]) == "--version" || QByteArray(argv[i]) == "-v") {
      std::printf("cdhm-console %s\n", cdhm::io::buildVersion());
      return true;
    }
  return false;
}

int fail(const QString& message) {
  std::fprintf(stderr, "cdhm-console: %s\n", qPrintable(message));
  return 2;
}

// --path names a path file rather than a preset.
bool isPathFile(const QString& path) { return path.endsWith(".json") || path.endsWith(".csv"); }

// What the command line asks for, checked before any window exists.
struct Settings {
  bool on_can = false;  // --can wins over --sim (scripts/run.sh always passes --sim)
  double connect_timeout_s = 2.0, after_s = 8.0;
  QString preset, path_preset, can_spec;
  cdhm::io::ArmFile arm_file;
  cdhm::console::CanTarget can_target;  // on a CAN arm: its bus map placed on the interfaces
  cdhm::hw::ArmFactory factory = cdhm::sim::simulatedArmFactory();
  std::shared_ptr<const cdhm::env::Environment> environment, hidden;  // --environment, --sim-hidden
  std::unique_ptr<cdhm::widgets::CameraFeed> camera;  // --camera
  std::optional<cdhm::monitor::MonitorOptions> monitor;  // --monitor
};

// The --monitor options into `s.monitor`; false with the message.
bool readMonitorOptions(const QCommandLineParser& parser, Settings& s, QString& error) {
  const bool any = parser.isSet("monitor-token-file") || parser.isSet("monitor-cert") || parser.isSet("monitor-key") ||
                   parser.isSet("monitor-clients");
  if (!parser.isSet("monitor")) {
    if (any) error = "--monitor-token-file, --monitor-cert, --monitor-key and --monitor-clients need --monitor";
    return !any;
  }
  cdhm::monitor::MonitorOptions o;
  if (!cdhm::monitor::parseMonitorAddress(parser.value("monitor"), o, error)) return false;
  if (!parser.isSet("monitor-token-file")) return error = "--monitor needs --monitor-token-file FILE (the clients' token)", false;
  if (!cdhm::monitor::readTokenFile(parser.value("monitor-token-file"), o.token, error))
    return error = "--monitor-token-file: " + error, false;
  if (parser.isSet("monitor-cert") != parser.isSet("monitor-key"))
    return error = "--monitor-cert and --monitor-key go together (TLS needs both)", false;
  o.cert_file = parser.value("monitor-cert");
  o.key_file = parser.value("monitor-key");
  if (parser.isSet("monitor-clients")) {
    bool ok = false;
    o.max_clients = parser.value("monitor-clients").toInt(&ok);
    if (!ok || o.max_clients < 1 || o.max_clients > 100) return error = "--monitor-clients: expected a whole number in [1, 100]", false;
  }
  s.monitor = o;
  return true;
}


// Parses and checks the command line into `s`. Returns -1 to go on, else the exit status (0 after
// --help, 2 for bad input, said on stderr).
int readSettings(QCommandLineParser& parser, Settings& s) {
  // parse(), not process(): an unknown option or a missing value is bad input (exit status 2).
  if (!parser.parse(QApplication::arguments())) return fail(parser.errorText());
  if (parser.isSet("help")) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return 0;
  }
  if (!parser.positionalArguments().isEmpty()) return fail("unexpected argument \"" + parser.positionalArguments().first() + "\"");
  s.on_can = parser.isSet("can");
  if (!s.on_can && parser.isSet("connect-timeout")) return fail("--connect-timeout needs --can");
  if (!s.on_can && parser.isSet("can-log")) return fail("--can-log needs --can");
  if (!s.on_can && parser.isSet("home-feed")) return fail("--home-feed needs --can");
  if (s.on_can && parser.isSet("demo")) return fail("--demo runs on the simulated arm only (its pretension needs the cable tension, which CAN does not carry)");
  if (parser.isSet("connect-timeout")) {
    bool ok = false;
    s.connect_timeout_s = parser.value("connect-timeout").toDouble(&ok);
    if (!ok || !(s.connect_timeout_s > 0 && s.connect_timeout_s <= 60)) return fail("--connect-timeout: expected seconds in (0, 60]");
  }
  if (parser.isSet("after-s")) {
    bool ok = false;
    s.after_s = parser.value("after-s").toDouble(&ok);
    if (!ok || s.after_s < 0 || s.after_s > 600) return fail("--after-s: expected seconds in [0, 600]");
  }
  s.preset = parser.value("preset");
  s.path_preset = parser.value("path");
  if (!s.path_preset.isEmpty() && !isPathFile(s.path_preset) && !cdhm::planning::namedPreset(s.path_preset.toStdString()))
    return fail("--path: unknown path preset \"" + s.path_preset + "\" (known: " + QString::fromStdString(cdhm::planning::presetNames()) + "; or a path file, *.json or *.csv)");
  if (!s.preset.isEmpty() && !cdhm::widgets::JointTargetPanel::presetNames().contains(s.preset))
    return fail("--preset: unknown preset \"" + s.preset + "\" (known: " + cdhm::widgets::JointTargetPanel::presetNames().join(", ") + ")");
  try {
    s.arm_file = cdhm::io::loadArmFileWithBusMap(parser.isSet("arm") ? parser.value("arm").toStdString() : cdhm::io::defaultArmFilePath());
  } catch (const cdhm::io::InputError& e) {
    return fail(QString::fromStdString(e.what()));
  }
  if (!s.on_can) {
    if (const std::string why = cdhm::sim::simulationRefusal(s.arm_file.model); !why.empty())
      return fail(QString::fromStdString(s.arm_file.model.source + ": " + why));
  }
  if (parser.isSet("environment")) {
    try {
      s.environment = std::make_shared<const cdhm::env::Environment>(cdhm::env::loadEnvironment(parser.value("environment").toStdString()));
    } catch (const cdhm::io::InputError& e) {
      return fail("--environment: " + QString::fromStdString(e.what()));
    }
  }
  if (parser.isSet("sim-hidden")) {
    if (s.on_can) return fail("--sim-hidden is for the simulated arm (a CAN arm touches what is really there)");
    try {
      s.hidden = std::make_shared<const cdhm::env::Environment>(cdhm::env::loadEnvironment(parser.value("sim-hidden").toStdString()));
    } catch (const cdhm::io::InputError& e) {
      return fail("--sim-hidden: " + QString::fromStdString(e.what()));
    }
    for (const cdhm::env::Solid& h : s.hidden->solids)
      if (s.environment && s.environment->find(h.name) >= 0)
        return fail("--sim-hidden: \"" + QString::fromStdString(h.name) + "\" also names a solid of --environment " + QString::fromStdString(s.environment->source));
  }
  if (s.environment || s.hidden) s.factory = cdhm::sim::simulatedArmFactory(cdhm::env::physicsEnvironment(s.environment, s.hidden));
  if (QString error; !readMonitorOptions(parser, s, error)) return fail(error);
  if (parser.isSet("camera")) {
    QString error;
    if (!(s.camera = cdhm::widgets::CameraFeed::open(parser.value("camera"), error))) return fail(error);
  }
  s.can_spec = parser.value("can");
  if (s.on_can) {  // checked before anything opens
    if (!s.arm_file.bus_map)
      return fail("--can: " + QString::fromStdString(s.arm_file.model.source) + " has no can section (the buses, drives and boards)");
    std::string error;
    if (!cdhm::console::parseCanTarget(s.arm_file.model, *s.arm_file.bus_map, s.can_spec.toStdString(), s.connect_timeout_s, s.can_target, error))
      return fail("--can " + QString::fromStdString(error));
    s.can_target.log_path = parser.value("can-log").toStdString();
    s.can_target.home_feed = parser.isSet("home-feed");
    s.factory = cdhm::can::canArmFactory(*s.arm_file.bus_map, s.can_target);
  }
  return -1;
}

// --run (and --screenshot): pretension (an arm that measures no tension, a CAN arm without
// motors.current, is latched as found: pretensioned beforehand) and start; then the preset, or the path moved to its first pose
// and traced, once the arm runs (after the pretension), not at a guessed time.
void startAtLaunch(cdhm::session::Session& session, cdhm::console::MainWindow& window, const QString& preset,
                   const QString& path_preset) {
  using K = cdhm::runtime::Command::Kind;
  session.post(cdhm::runtime::Command::of(session.capabilities().measures_tension ? K::kPretension : K::kLatch));
  session.post(cdhm::runtime::Command::of(K::kStart));
  if (!preset.isEmpty())
    QObject::connect(&session, &cdhm::session::Session::snapshotUpdated, &window, [&window, preset, started = false](const cdhm::runtime::ArmSnapshot& s) mutable {
      if (started || s.state != cdhm::runtime::State::kRunning) return;
      started = true;
      window.targets()->startPreset(preset);
    });
  if (!path_preset.isEmpty())
    QObject::connect(&session, &cdhm::session::Session::snapshotUpdated, &window, [&session, &window, stage = 0](const cdhm::runtime::ArmSnapshot& s) mutable {
      if (s.state != cdhm::runtime::State::kRunning) return;
      cdhm::widgets::TrajectoryPanel* panel = window.trajectoryPanel();
      if (stage == 0) {
        session.setTargets(panel->firstPose());
        stage = 1;
      } else if (stage == 1 && (s.angles_rad - panel->firstPose()).cwiseAbs().maxCoeff() < 0.2 * std::numbers::pi / 180) {
        session.post(cdhm::runtime::Command::of(K::kPathStart));
        stage = 2;
      }
    });
}

// Connects the arm main() built. A CAN arm that does not connect: the reason on stderr and in the
// window, which stays open on no arm with the Connect dialog (an operator who started the console
// from a launcher sees it; `connected` false); a screenshot has nobody to see it: exit status 2.
// Returns -1 to go on, else the exit status.
int connectArm(cdhm::session::Session& session, cdhm::console::ArmConnection& connection, const Settings& s,
               bool screenshot, bool& connected) {
  connected = true;
  if (!s.on_can) {
    std::string error;
    return session.startServingEvents(error) ? -1 : fail(QString::fromStdString(error));
  }
  if (QString why; !(connected = connection.connectAtLaunch(why))) {
    if (screenshot) return fail("--can " + s.can_spec + ": " + why);
    std::fprintf(stderr, "cdhm-console: --can %s: %s\n", qPrintable(s.can_spec), qPrintable(why));
    std::fputs("cdhm-console: not connected: the window stays open on no arm, with the Connect dialog\n", stderr);
    return -1;
  }
  std::fputs("cdhm-console: connected to the CAN arm\n", stderr);
  return -1;
}

}  // namespace

int main(int argc, char* argv[]) {
  if (printedVersion(argc, argv)) return 0;
  if (asksForHelp(argc, argv)) {
    QCoreApplication core(argc, argv);
    QCoreApplication::setApplicationName("cdhm-console");
    QCommandLineParser parser;
    addOptions(parser);
    std::fputs(qPrintable(parser.helpText()), stdout);
    return 0;
  }
  cdhm::widgets::setDefaultGlFormat();  // GL 3.3 core for the 3D view, before the application
  QApplication app(argc, argv);
  QApplication::setOrganizationName("cdhm");
  QApplication::setApplicationName("cdhm-console");

  QCommandLineParser parser;
  addOptions(parser);
  Settings opt;
  if (const int status = readSettings(parser, opt); status >= 0) return status;
  const bool on_can = opt.on_can;
  const QString& preset = opt.preset;
  const QString& path_preset = opt.path_preset;
  const QString& can_spec = opt.can_spec;
  const cdhm::io::ArmFile& arm_file = opt.arm_file;
  const cdhm::model::ArmModel& arm = arm_file.model;
  cdhm::console::CanTarget& can_target = opt.can_target;
  const double after_s = opt.after_s;
  // The language before any window exists: --lang, else the last one chosen, else the system's.
  cdhm::console::Language language;
  QSettings settings;
  const QString lang = parser.isSet("lang") ? parser.value("lang")
                                            : settings.value("ui/language", cdhm::console::Language::fromSystemLocale()).toString();
  if (!language.set(lang)) {
    if (parser.isSet("lang")) return fail("--lang: unknown language \"" + lang + "\" (known: " + cdhm::console::Language::available().join(", ") + ")");
    language.set("en");
  }
  if (!language.source().isEmpty() && !language.source().startsWith(':'))
    std::fprintf(stderr, "cdhm-console: %s from %s\n", qPrintable(language.current()), qPrintable(language.source()));
  cdhm::session::Session session(arm, opt.factory);
  session.setEnvironment(opt.environment);
  cdhm::console::ArmConnection connection(session, arm_file.bus_map, on_can ? &can_target : nullptr);
  connection.setHiddenObstacles(opt.hidden);
  cdhm::console::MainWindow window(session, &connection);
  window.setCurrentLanguage(language.current());
  if (opt.camera) window.setCameraFeed(std::move(opt.camera));
  QObject::connect(&window, &cdhm::console::MainWindow::languageRequested, &language, [&language, &window](const QString& l) {
    if (language.set(l)) QSettings().setValue("ui/language", l);
    window.setCurrentLanguage(language.current());
  });
  std::string error;
  const bool screenshot = parser.isSet("screenshot");
  if (screenshot || parser.isSet("fill-screen"))
    window.setGeometry(QGuiApplication::primaryScreen()->availableGeometry());  // no window manager under Xvfb
  window.show();
  // The keyboard goes to the console from the start (Esc is E-STOP), also where no window
  // manager gives the new window the focus (Xvfb, a kiosk session).
  window.activateWindow();
  // The control and CAN threads never wait for a page from the disk (realtime.h).
  if (std::string why; !cdhm::hw::lockMemory(&why)) std::fprintf(stderr, "cdhm-console: %s\n", why.c_str());
  if (on_can) std::fprintf(stderr, "cdhm-console: connecting to the CAN arm on %s (bus load: %s)\n", qPrintable(can_spec), can_target.bus_load_report.c_str());
  // The window is up: it goes on drawing and takes E-STOP while the arm connects.
  bool connected = true;
  if (const int status = connectArm(session, connection, opt, screenshot, connected); status >= 0) return status;
  if (parser.isSet("record") && !connected)
    std::fputs("cdhm-console: --record: not started (no arm); File → Record starts it later\n", stderr);
  else if (parser.isSet("record") && !session.startRecording(parser.value("record").toStdString(), error))
    return fail("--record: " + QString::fromStdString(error));
  // The live monitor: --monitor, else File → Live monitor…'s "Start at launch".
  cdhm::console::MonitorControl monitor(session, window);
  if (QString monitor_error; opt.monitor ? !monitor.start(*opt.monitor, monitor_error) : !monitor.startFromSettings(monitor_error))
    return fail(monitor_error);
  cdhm::console::Demo demo(session, window);
  QObject::connect(&demo, &cdhm::console::Demo::message, window.eventLog(), &cdhm::widgets::EventLogWidget::addEvent);
  QObject::connect(&connection, &cdhm::console::ArmConnection::aboutToSwitch, &demo, &cdhm::console::Demo::stop);
  if (!path_preset.isEmpty()) {
    window.showTrajectoryPanel();
    if (!(isPathFile(path_preset) ? window.trajectoryPanel()->loadFile(path_preset) : window.trajectoryPanel()->selectPreset(path_preset)))
      return fail("--path " + path_preset + ": " + window.trajectoryPanel()->statusText());
  }
  if (parser.isSet("demo")) {
    demo.start();
  } else if ((screenshot || parser.isSet("run")) && connected) {
    startAtLaunch(session, window, preset, path_preset);
  }
  if (screenshot) {
    const QString file = parser.value("screenshot");
    QTimer::singleShot(int(after_s * 1000), &window, [&] {
      const bool ok = window.screenshot().save(file, "PNG");
      if (!ok) std::fprintf(stderr, "cdhm-console: %s: cannot be written\n", qPrintable(file));
      QApplication::exit(ok ? 0 : 1);
    });
  }
  const int rc = QApplication::exec();
  session.stop();
  return rc;
}
