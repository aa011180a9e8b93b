// The console on a CAN arm, end to end over Qt's virtualcan: cdhm-armsim as a separate process on a
// port of its own, the real MainWindow, Session and ArmConnection in this one, offscreen.
//  - Arm → Connect to CAN arm…: the dialog switches the running session from the simulated arm to
//    the CAN arm (startup state, nothing carried over), the boards' joint angles arrive and follow a
//    target, and Simulated arm switches back with the drives released cleanly (no EMCY).
//  - A CAN arm that does not answer: the reason in the dialog, the console back on the simulated arm.
//  - One that does not connect at launch (a bus nobody serves, an unhomed feed): the window on no
//    arm, the reason in the event log, the status bar and the Connect dialog ("Home the feed"
//    ticked where that is the reason, and Connect then homes it).
//  - `cdhm-console --can`: runs on cdhm-armsim; a bad spec is exit status 2 with a message naming
//    what and where, and so are connects that fail (an unknown plugin, a missing interface, no arm
//    on the bus) with --screenshot; without it the console stays up on no arm.
// Every test here uses virtualcan: ctest runs them under the integration tests' RESOURCE_LOCK.

#include <gtest/gtest.h>

#include <QAction>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QLabel>
#include <QProcess>
#include <QPushButton>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include <QFile>

#include "arm_connection.h"
#include "core/can/candump.h"
#include "main_window.h"
#include "tests/integration/armsim_process.h"
#include "widgets/cable_gauge_widget.h"
#include "widgets/connection_dialog.h"
#include "widgets/live_chart_widget.h"
#include "widgets/event_log_widget.h"
#include "widgets/joint_target_panel.h"
#include "widgets/operation_panel.h"
#include "tests/support/console_window.h"
#include "tests/support/qt_wait.h"
#include "tests/support/run_program.h"
#include "core/sim/simulated_arm_factory.h"

namespace cdhm::console {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
using K = runtime::Command::Kind;

using test::waitFor;

// The interfaces part of a virtualcan spec ("virtualcan:IFACES").
QString interfacesOf(const std::string& spec) { return QString::fromStdString(spec).section(':', 1); }

// The console as main() builds it, on the simulated arm, with the Arm menu.
struct Console : test::ConsoleWindow {
  Console() : ConsoleWindow(test::shippedArm().model, sim::simulatedArmFactory(), test::shippedArm().bus_map) {
    start();
  }
  QString busStatus() const {
    QStringList texts;
    for (const QLabel* l : window.statusBar()->findChildren<QLabel*>()) texts << l->text();
    return texts.join(" | ");
  }
  /// Arm → Connect to CAN arm…, virtualcan on `interfaces`, Connect.
  widgets::ConnectionDialog* connectThroughTheDialog(const QString& interfaces, double timeout_s = 5) {
    window.findChild<QAction*>("connectCan")->trigger();
    widgets::ConnectionDialog* d = window.connectionDialog();
    EXPECT_TRUE(d->isVisible());
    d->setPlugin("virtualcan");
    d->setInterfaces(interfaces);
    d->setConnectTimeout(timeout_s);
    d->setHomeFeed(true);  // cdhm-armsim's feed counts from 0 at power-on
    QTest::mouseClick(d->button("connect"), Qt::LeftButton);  // returns once connected or refused
    return d;
  }
};

TEST(ConsoleOnCan, TheDialogSwitchesToArmsimFromTheStartupStateAndBackToTheSimulatedArm) {
  test::Armsim sim;
  ASSERT_TRUE(sim.start()) << sim.output().toStdString();
  Console c;
  // On the simulated arm first, running towards α1 = 4°: none of this may carry over.
  c.session.post(runtime::Command::of(K::kLatch));
  c.session.post(runtime::Command::of(K::kStart));
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kRunning; }, 10));
  c.window.targets()->setEdited(1, model::Axis::kAlpha, 4.0);
  c.window.targets()->apply();
  ASSERT_TRUE(waitFor([&] { return c.snap().angles_rad[0] > 1 * kDeg; }, 20)) << c.snap().angles_rad[0] / kDeg;
  ASSERT_NE(c.session.truth(), nullptr);

  widgets::ConnectionDialog* d = c.connectThroughTheDialog(interfacesOf(sim.spec()));
  ASSERT_TRUE(c.connection->onCan()) << d->statusText().toStdString() << "\n" << sim.output().toStdString();
  EXPECT_TRUE(d->statusText().contains("Connected to the CAN arm on " + QString::fromStdString(sim.spec())))
      << d->statusText().toStdString();
  EXPECT_TRUE(d->armText().contains("CAN arm")) << d->armText().toStdString();
  // cdhm-armsim's feed powered on unreferenced, and the dialog allowed homing: the log says so.
  EXPECT_TRUE(c.window.eventLog()->entries().join('\n').contains("homed: it went to its stop, now at 5.0 mm"))
      << c.window.eventLog()->entries().join('\n').toStdString();
  EXPECT_EQ(c.session.truth(), nullptr) << "a CAN arm has no simulator truth";
  EXPECT_TRUE(c.busStatus().contains("CAN arm — bus load can0 49.1 %, can1 48.6 %")) << c.busStatus().toStdString();
  EXPECT_TRUE(d->statusText().contains("can0 (buses can0, can1): 49.1 % at 100 Hz")) << d->statusText().toStdString();
  EXPECT_TRUE(c.window.findChild<QAction*>("useSimulatedArm")->isEnabled());

  // Snapshots of the CAN arm: from the startup state (connected, nothing latched, no target), with
  // the joint angles the sensor boards measure.
  const std::uint64_t first = c.snap().sequence;
  ASSERT_TRUE(waitFor([&] { return c.snap().sequence > first + 10 && c.snap().state == runtime::State::kConnected; }, 10))
      << runtime::stateName(c.snap().state);
  EXPECT_LT(c.snap().t_s, 5.0) << "a new loop, not the old one's time";
  EXPECT_EQ(c.snap().desired_rad.norm(), 0.0) << "the old target did not carry over";
  EXPECT_EQ(c.window.targets()->editedTargets().norm(), 0.0);
  EXPECT_LT(std::abs(c.snap().angles_rad[0]), 1 * kDeg) << "armsim's arm is straight, not the old one at 4°";
  for (int k = 0; k < c.snap().angles_rad.size(); ++k) EXPECT_TRUE(std::isfinite(c.snap().angles_rad[k]));
  // The drives' currents carry the cables' tension (docs/tension-from-current.md): Pretension works.
  EXPECT_TRUE(c.window.operation()->button("pretension")->isEnabled()) << "tension read from the drives' currents";
  ASSERT_TRUE(c.window.operation()->button("enable")->isEnabled());

  // The operator's path on the CAN arm: pretension, start, a target; the boards' angles follow it
  // to within 0.5° (budget in control cycles: 8 s of the loop).
  QTest::mouseClick(c.window.operation()->button("pretension"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kReady; }, 15)) << runtime::stateName(c.snap().state);
  EXPECT_TRUE(c.window.eventLog()->entries().join('\n').contains("pretension reached"))
      << c.window.eventLog()->entries().join('\n').toStdString();
  QTest::mouseClick(c.window.operation()->button("start"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kRunning; }, 10));
  const std::uint64_t started = c.snap().loop.cycles;
  c.window.targets()->setEdited(1, model::Axis::kAlpha, 3.0);
  c.window.targets()->apply();
  ASSERT_TRUE(waitFor([&] { return c.snap().angles_rad[0] > 2.5 * kDeg || c.snap().loop.cycles > started + 800; }, 60));
  EXPECT_GT(c.snap().angles_rad[0], 2.5 * kDeg) << "α1 = " << c.snap().angles_rad[0] / kDeg << "° after "
                                                 << c.snap().loop.cycles - started << " cycles";
  EXPECT_EQ(c.snap().state, runtime::State::kRunning) << c.snap().fault.text.data();

  // Simulated arm: the CAN arm released cleanly, the simulated arm from its startup state.
  QTest::mouseClick(d->button("simulatedArm"), Qt::LeftButton);
  EXPECT_FALSE(c.connection->onCan());
  EXPECT_NE(c.session.truth(), nullptr);
  EXPECT_TRUE(d->armText().contains("simulated arm")) << d->armText().toStdString();
  EXPECT_TRUE(c.busStatus().contains("n/a (simulated arm)")) << c.busStatus().toStdString();
  const std::uint64_t back = c.snap().sequence;
  ASSERT_TRUE(waitFor([&] { return c.snap().sequence > back + 10; }, 10));
  EXPECT_EQ(c.snap().state, runtime::State::kConnected);
  EXPECT_EQ(c.snap().desired_rad.norm(), 0.0);
  EXPECT_TRUE(c.window.operation()->button("pretension")->isEnabled());
  // The drives were disabled and told to stop watching the console's heartbeat before it stopped:
  // none faults, none is left enabled.
  EXPECT_FALSE(sim.waitFor("EMCY", 600)) << sim.output().toStdString();
  EXPECT_TRUE(sim.stop().contains("drives: 0 enabled, 0 in fault")) << sim.output().toStdString();
  const QString log = c.window.eventLog()->entries().join('\n');
  EXPECT_TRUE(log.contains("Connected to the CAN arm")) << log.toStdString();
  EXPECT_TRUE(log.contains("Disconnected from the CAN arm")) << log.toStdString();
}

// Qt's warnings while a test runs ("Cannot write frame as client is not connected!" from the
// virtualcan plugin, once per frame written to a gone bus).
std::atomic<int> g_write_warnings{0};
void countWriteWarnings(QtMsgType, const QMessageLogContext&, const QString& msg) {
  if (msg.contains("Cannot write frame")) ++g_write_warnings;
}

TEST(ConsoleOnCan, TheBusKilledTheBannerAsksForAReconnectNothingFloodsAndAReconnectWorks) {
  auto sim = std::make_unique<test::Armsim>();
  ASSERT_TRUE(sim->start()) << sim->output().toStdString();
  Console c;
  widgets::ConnectionDialog* d = c.connectThroughTheDialog(interfacesOf(sim->spec()));
  ASSERT_TRUE(c.connection->onCan()) << d->statusText().toStdString();
  ASSERT_TRUE(waitFor([&] { return c.window.operation()->button("enable")->isEnabled(); }, 10));
  QTest::mouseClick(c.window.operation()->button("enable"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kReady; }, 10));
  QTest::mouseClick(c.window.operation()->button("start"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kRunning; }, 10));

  // The bus goes: cdhm-armsim hosts the virtual bus, and it is killed.
  g_write_warnings = 0;
  const QtMessageHandler previous = qInstallMessageHandler(countWriteWarnings);
  sim.reset();
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kFault; }, 10));
  EXPECT_TRUE(c.snap().fault.reconnect);
  // Two seconds of the loop's time with the bus gone: the banner says what recovers, Acknowledge
  // cannot be pressed, the data is greyed with its age, and nothing is written to the gone bus.
  const double t0 = c.snap().t_s;
  ASSERT_TRUE(waitFor([&] { return c.snap().t_s > t0 + 2.0; }, 20));
  qInstallMessageHandler(previous);
  const QString banner = c.window.operation()->bannerText();
  EXPECT_TRUE(banner.contains("Reconnect the arm to continue")) << banner.toStdString();
  EXPECT_FALSE(banner.contains("acknowledge to continue")) << banner.toStdString();
  EXPECT_FALSE(c.window.operation()->button("acknowledge")->isEnabled());
  QTest::mouseClick(c.window.operation()->button("acknowledge"), Qt::LeftButton);
  QTest::qWait(100);
  EXPECT_EQ(c.snap().state, runtime::State::kFault) << "no acknowledge that would fault again at once";
  EXPECT_GE(c.snap().stale_since_s, 0.0);
  EXPECT_TRUE(c.window.chart()->staleText().contains("No live data since")) << c.window.chart()->staleText().toStdString();
  EXPECT_TRUE(c.window.gauges()->stale());
  EXPECT_TRUE(c.busStatus().contains("no live data for")) << c.busStatus().toStdString();
  EXPECT_LE(g_write_warnings.load(), 5) << "frames written to the gone bus (the plugin warns once per frame)";
  std::printf("[ bus gone ] %d write warnings in %.1f s of the loop; %s\n", g_write_warnings.load(), c.snap().t_s - t0,
              c.snap().fault.text.data());

  // Reconnect to a new arm through the dialog: the console runs again from the startup state.
  test::Armsim again;
  ASSERT_TRUE(again.start()) << again.output().toStdString();
  d = c.connectThroughTheDialog(interfacesOf(again.spec()));
  ASSERT_TRUE(c.connection->onCan()) << d->statusText().toStdString();
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kConnected && c.snap().sequence > 10; }, 10))
      << runtime::stateName(c.snap().state) << ": " << c.snap().fault.text.data();
  EXPECT_TRUE(c.window.operation()->bannerText().isEmpty());
  EXPECT_LT(c.snap().stale_since_s, 0.0);
  QTest::qWait(300);
  EXPECT_TRUE(c.window.chart()->staleText().isEmpty());
  EXPECT_FALSE(c.window.gauges()->stale());
}

TEST(ConsoleOnCan, AnArmThatDoesNotAnswerLeavesTheConsoleOnTheSimulatedArmWithTheReason) {
  Console c;  // no cdhm-armsim on this port: the bus is there, no node answers
  const std::string base = "tcp://127.0.0.1:" + std::to_string(test::freePort());
  widgets::ConnectionDialog* d = c.connectThroughTheDialog(QString::fromStdString(base + "/can0," + base + "/can1"));
  EXPECT_FALSE(c.connection->onCan());
  const QString status = d->statusText();
  EXPECT_TRUE(status.contains("Not connected to virtualcan:" + QString::fromStdString(base))) << status.toStdString();
  EXPECT_TRUE(status.contains("no boot-up")) << status.toStdString();
  EXPECT_TRUE(status.contains("drive 1 (cable 1) on can0")) << status.toStdString();
  EXPECT_TRUE(status.contains("cdhm-armsim")) << "says what to do: " << status.toStdString();
  EXPECT_TRUE(c.window.eventLog()->entries().join('\n').contains("Back on the simulated arm"));
  EXPECT_NE(c.session.truth(), nullptr);
  const std::uint64_t seq = c.snap().sequence;
  ASSERT_TRUE(waitFor([&] { return c.snap().sequence > seq + 10; }, 10)) << "the simulated arm runs";
  EXPECT_EQ(c.snap().state, runtime::State::kConnected);

  // A channel virtualcan does not have (three interfaces for four buses: can0, can0, can1, can2).
  d = c.connectThroughTheDialog(QString::fromStdString(base + "/can0," + base + "/can1," + base + "/can2"));
  EXPECT_FALSE(c.connection->onCan());
  EXPECT_TRUE(d->statusText().contains("virtualcan:" + QString::fromStdString(base) + "/can2")) << d->statusText().toStdString();
  EXPECT_TRUE(d->statusText().contains("only the channels can0 and can1")) << d->statusText().toStdString();
}

TEST(ConsoleOnCan, TheWindowGoesOnHandlingEventsWhileAConnectWaitsForABusThatNeverAnswers) {
  Console c;  // the bus is there, no node answers: the connect waits for boot-ups, then gives up
  const std::string base = "tcp://127.0.0.1:" + std::to_string(test::freePort());
  const QString spec = QString::fromStdString("virtualcan:" + base + "/can0," + base + "/can1");
  // A timer of the GUI thread: each of its ticks is an event handled during the connect. One of
  // them asks for a second connect, which is refused while the first runs.
  int ticks = 0, ticks_while_connecting = 0;
  QString second;
  QTimer timer;
  QObject::connect(&timer, &QTimer::timeout, [&] {
    ++ticks;
    if (!c.session.connecting()) return;
    if (++ticks_while_connecting == 5) c.connection->connectCan(spec, 1.0, second);
  });
  timer.start(10);
  QString error;
  EXPECT_FALSE(c.connection->connectCan(spec, 1.0, error));
  timer.stop();
  // It waited for its timeout: the interfaces' (1 s), or the boot-ups' (1 s) where virtualcan
  // hosted the bus itself.
  EXPECT_TRUE(error.contains("no boot-up") || error.contains("not connected within 1.0 s")) << error.toStdString();
  EXPECT_FALSE(c.session.connecting());
  // The window's thread handled events all along that second, not only before and after.
  EXPECT_GE(ticks_while_connecting, 20) << "of " << ticks << " timer events";
  EXPECT_TRUE(second.contains("A connection is under way")) << second.toStdString();
  EXPECT_NE(c.session.truth(), nullptr) << "back on the simulated arm";
}

// ---- a CAN arm that does not connect at launch ---------------------------------------------------

// The console as main() builds it for `cdhm-console --can SPEC`, before it connects.
struct LaunchedOnCan {
  explicit LaunchedOnCan(const CanTarget& t)
      : target(t),
        session(test::shippedArm().model, can::canArmFactory(*test::shippedArm().bus_map, t)),
        connection(session, test::shippedArm().bus_map, &target),
        window(session, &connection) {
    window.resize(1400, 900);
    window.show();
  }
  QString statusBarText() const {
    QStringList texts{window.statusBar()->currentMessage()};
    for (const QLabel* l : window.statusBar()->findChildren<QLabel*>()) texts << l->text();
    return texts.join(" | ");
  }
  const runtime::ArmSnapshot& snap() const { return session.snapshot(); }
  CanTarget target;
  session::Session session;
  ArmConnection connection;
  MainWindow window;
};

CanTarget targetFor(const std::string& spec, double timeout_s) {
  CanTarget t;
  std::string error;
  EXPECT_TRUE(parseCanTarget(test::shippedArm().model, *test::shippedArm().bus_map, spec, timeout_s, t, error)) << error;
  return t;
}

TEST(ConsoleOnCan, ABusNobodyServesAtLaunchLeavesTheWindowOnNoArmWithTheReasonAndTheDialog) {
  const std::string base = "tcp://127.0.0.1:" + std::to_string(test::freePort());
  LaunchedOnCan c(targetFor("virtualcan:" + base + "/can0," + base + "/can1", 1.0));
  QString why;
  EXPECT_FALSE(c.connection.connectAtLaunch(why));
  EXPECT_TRUE(why.contains("no boot-up") || why.contains("not connected within 1.0 s")) << why.toStdString();
  // On no arm: nothing runs, nothing to operate.
  EXPECT_FALSE(c.connection.connected());
  EXPECT_FALSE(c.connection.onCan());
  EXPECT_EQ(c.snap().state, runtime::State::kDisconnected);
  EXPECT_FALSE(c.window.findChild<QPushButton*>("enable")->isEnabled());
  // The reason in the event log and the status bar, and the Connect dialog open on what was asked.
  const QString log = c.window.eventLog()->entries().join('\n');
  EXPECT_TRUE(log.contains(why)) << log.toStdString();
  EXPECT_TRUE(log.contains("No arm: the CAN arm on virtualcan:")) << log.toStdString();
  EXPECT_TRUE(c.statusBarText().contains("No arm connected")) << c.statusBarText().toStdString();
  EXPECT_TRUE(c.statusBarText().contains("No arm: the CAN arm did not connect")) << c.statusBarText().toStdString();
  widgets::ConnectionDialog* d = c.window.connectionDialog();
  ASSERT_TRUE(d->isVisible());
  EXPECT_EQ(d->statusText(), why);
  EXPECT_TRUE(d->armText().contains("no arm")) << d->armText().toStdString();
  EXPECT_EQ(d->plugin(), "virtualcan");
  EXPECT_EQ(d->interfaces(), QString::fromStdString(base + "/can0," + base + "/can1"));
  EXPECT_DOUBLE_EQ(d->connectTimeout(), 1.0);
  EXPECT_FALSE(d->homeFeed()) << "the feed is not the reason";
  EXPECT_TRUE(d->button("simulatedArm")->isEnabled());
  // Connect again, still nobody there: still on no arm, not on the simulated arm.
  QTest::mouseClick(d->button("connect"), Qt::LeftButton);
  EXPECT_FALSE(c.connection.connected());
  EXPECT_EQ(c.session.truth(), nullptr);
  EXPECT_TRUE(d->statusText().contains("Not connected to virtualcan:")) << d->statusText().toStdString();
  // Simulated arm: it runs, and the status bar no longer says no arm.
  QTest::mouseClick(d->button("simulatedArm"), Qt::LeftButton);
  EXPECT_TRUE(c.connection.connected());
  EXPECT_NE(c.session.truth(), nullptr);
  const std::uint64_t seq = c.snap().sequence;
  EXPECT_TRUE(waitFor([&] { return c.snap().sequence > seq + 10; }, 10)) << "the simulated arm runs";
  EXPECT_FALSE(c.statusBarText().contains("No arm")) << c.statusBarText().toStdString();
}

TEST(ConsoleOnCan, AnUnhomedFeedAtLaunchOpensTheDialogWithHomeTheFeedTickedAndConnectHomesIt) {
  test::Armsim sim;  // its feed counts from 0 at power-on: not homed
  ASSERT_TRUE(sim.start()) << sim.output().toStdString();
  LaunchedOnCan c(targetFor(sim.spec(), 5.0));  // without --home-feed
  QString why;
  EXPECT_FALSE(c.connection.connectAtLaunch(why));
  EXPECT_TRUE(why.contains("has not been homed since power-on")) << why.toStdString();
  EXPECT_TRUE(ArmConnection::needsFeedHoming(why));
  widgets::ConnectionDialog* d = c.window.connectionDialog();
  ASSERT_TRUE(d->isVisible());
  EXPECT_TRUE(d->homeFeed()) << "ready: the reason is the feed";
  EXPECT_TRUE(d->statusText().contains(why)) << d->statusText().toStdString();
  EXPECT_TRUE(d->statusText().contains("\"Home the feed\" is ticked")) << d->statusText().toStdString();
  // Connect: the feed is homed and the console runs on the CAN arm.
  QTest::mouseClick(d->button("connect"), Qt::LeftButton);
  EXPECT_TRUE(c.connection.connected()) << d->statusText().toStdString();
  EXPECT_TRUE(c.connection.onCan());
  EXPECT_TRUE(c.window.eventLog()->entries().join('\n').contains("homed: it went to its stop"));
  EXPECT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kConnected; }, 10));
  EXPECT_FALSE(c.statusBarText().contains("No arm")) << c.statusBarText().toStdString();
  QString error;
  EXPECT_TRUE(c.connection.useSimulatedArm(error)) << error.toStdString();  // drives released
}

// ---- cdhm-console --can, as a process -------------------------------------------------------------

struct Proc {
  int code = -1;
  QString err;
};

// The console offscreen, with settings of its own (tests/support/run_program.h).
Proc runConsole(const QStringList& args, int timeout_ms = 60000) {
  test::RunOptions options;
  options.timeout_ms = timeout_ms;
  options.env << "QT_QPA_PLATFORM=offscreen";
  const test::ProgramResult r = test::runProgram("cdhm-console", args, options);
  EXPECT_FALSE(r.timed_out) << r.describe("cdhm-console " + args.join(' '));
  return {r.code, QString::fromUtf8(r.err)};
}

TEST(ConsoleCommandLine, RunsOnArmsimWithCan) {
  test::Armsim sim;
  ASSERT_TRUE(sim.start()) << sim.output().toStdString();
  QTemporaryDir dir;
  const QString png = dir.path() + "/console.png";
  // The screenshot mode ends the run by itself: enable (no pretension over CAN), start, 3 s.
  const QString can_log = dir.path() + "/can.log";
  const Proc p = runConsole({"--can", QString::fromStdString(sim.spec()), "--home-feed", "--can-log", can_log, "--screenshot", png, "--after-s", "3"});
  ASSERT_EQ(p.code, 0) << p.err.toStdString() << sim.output().toStdString();
  // --can-log: every frame of the session, each line in candump's format (canplayer reads it).
  QFile log(can_log);
  ASSERT_TRUE(log.open(QIODevice::ReadOnly | QIODevice::Text));
  int lines = 0;
  while (!log.atEnd()) {
    const std::string line = QString::fromUtf8(log.readLine()).chopped(1).toStdString();
    ASSERT_FALSE(can::checkCandumpFormat(line).has_value()) << line;
    ++lines;
  }
  EXPECT_GT(lines, 37 * 300) << "3 s of 37 setpoints a cycle at 100 Hz, and the rest";
  EXPECT_TRUE(p.err.contains("connected to the CAN arm")) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("49.1 % at 100 Hz")) << p.err.toStdString();
  EXPECT_GT(QFileInfo(png).size(), 0);
  EXPECT_FALSE(sim.waitFor("EMCY", 600)) << "the console left the drives cleanly: " << sim.output().toStdString();
  EXPECT_TRUE(sim.stop().contains("drives: 0 enabled, 0 in fault")) << sim.output().toStdString();
}

TEST(ConsoleCommandLine, CanErrorsAreExitStatus2NamingWhatAndWhere) {
  // Connects that fail: with --screenshot (nobody to see the window) exit status 2 and the reason
  // (without it the window stays open on no arm: ACanArmThatDoesNotConnectLeavesTheWindowOpen…).
  QTemporaryDir dir;
  const QStringList shot = {"--screenshot", dir.path() + "/console.png"};
  // An unknown plugin (found at connect).
  Proc p = runConsole(QStringList{"--can", "nosuchcan:can0,can1"} + shot);
  EXPECT_EQ(p.code, 2) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("--can nosuchcan:can0,can1")) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("nosuchcan:can0: No such plugin")) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("socketcan and virtualcan")) << "says which there are: " << p.err.toStdString();
  // A spec that does not fit the arm file: nothing is opened.
  p = runConsole({"--can", "virtualcan:can0,can1,can2,can3,can4"});
  EXPECT_EQ(p.code, 2) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("5 interfaces for the arm file's 4 buses")) << p.err.toStdString();
  // A missing interface (virtualcan has two channels), on a port of its own.
  const std::string base = "tcp://127.0.0.1:" + std::to_string(test::freePort());
  p = runConsole(QStringList{"--can", QString::fromStdString("virtualcan:" + base + "/can0," + base + "/can1," + base + "/can2")} + shot);
  EXPECT_EQ(p.code, 2) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains(QString::fromStdString("virtualcan:" + base + "/can2"))) << p.err.toStdString();
  // No arm on the bus: the nodes that did not answer, and what to do.
  p = runConsole(QStringList{"--can", QString::fromStdString("virtualcan:" + base + "/can0," + base + "/can1"), "--connect-timeout", "3"} + shot);
  EXPECT_EQ(p.code, 2) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("no boot-up")) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("drive 1 (cable 1) on can0")) << p.err.toStdString();
  // Nothing answers at the bus's address within the connect timeout (TEST-NET-1: never routed;
  // where the network says so at once, that is the message instead).
  p = runConsole(QStringList{"--can", "virtualcan:tcp://192.0.2.1:35468/can0,tcp://192.0.2.1:35468/can1", "--connect-timeout", "1"} + shot);
  EXPECT_EQ(p.code, 2) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("virtualcan:tcp://192.0.2.1:35468/can0: ")) << p.err.toStdString();
  // Options that need --can, or that --can excludes.
  p = runConsole({"--connect-timeout", "3"});
  EXPECT_EQ(p.code, 2) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("--connect-timeout needs --can")) << p.err.toStdString();
  p = runConsole({"--can-log", "can.log"});
  EXPECT_EQ(p.code, 2) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("--can-log needs --can")) << p.err.toStdString();
  p = runConsole({"--can", "virtualcan:can0,can1", "--demo"});
  EXPECT_EQ(p.code, 2) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("--demo runs on the simulated arm only")) << p.err.toStdString();
  p = runConsole({"--can", "virtualcan:can0,can1", "--connect-timeout", "0"});
  EXPECT_EQ(p.code, 2) << p.err.toStdString();
  EXPECT_TRUE(p.err.contains("--connect-timeout")) << p.err.toStdString();
}

TEST(ConsoleCommandLine, ACanArmThatDoesNotConnectLeavesTheWindowOpenOnNoArm) {
  // Started as from a desktop launcher: no --screenshot. The reason on stderr, and the console
  // stays up (its window open on no arm) until the operator closes it.
  const std::string base = "tcp://127.0.0.1:" + std::to_string(test::freePort());
  QTemporaryDir home;
  QProcess p;
  p.setProcessEnvironment(test::programEnvironment(home.path()));
  p.start(test::binPath("cdhm-console"),
          {"--can", QString::fromStdString("virtualcan:" + base + "/can0," + base + "/can1"), "--connect-timeout", "1"});
  ASSERT_TRUE(p.waitForStarted(10000));
  QByteArray err;
  ASSERT_TRUE(waitFor([&] {
    err += p.readAllStandardError();
    return err.contains("the window stays open on no arm") || p.state() == QProcess::NotRunning;
  }, 60)) << err.toStdString();
  EXPECT_TRUE(err.contains("--can virtualcan:" + QByteArray::fromStdString(base) + "/can0")) << err.toStdString();
  EXPECT_TRUE(err.contains("no boot-up") || err.contains("not connected within 1.0 s")) << err.toStdString();
  QTest::qWait(1500);
  EXPECT_EQ(p.state(), QProcess::Running) << "the console is still up: " << err.toStdString();
  p.terminate();
  EXPECT_TRUE(p.waitForFinished(20000));
}

}  // namespace
}  // namespace cdhm::console
