// The console's reactions to its own faults on a CAN arm, end to end over virtualcan against
// cdhm-armsim (a separate process on a port of its own), in real time at 100 Hz (issue 9, item 5):
//  - the GUI thread frozen for 500 ms (a queued call that sleeps on it; twice) while the console
//    runs the CAN arm: the control loop and the CAN I/O keep their rate. Asserted over each frozen
//    interval from the loop's own statistics (cycles against the slots of its clock, overruns),
//    from the console's side of the bus (the recording's can.log: every node's feedback after every
//    SYNC, i.e. nothing missed or late), from cdhm-armsim's candump log (the SYNCs and setpoints
//    that reached the arm), and for the whole run: state Running, no fault. The CAN arm's own
//    counters (missed, late) cover the whole run, connect included, and are printed;
//  - the console process killed (SIGKILL) while it runs the CAN arm: every drive faults on its
//    consumer heartbeat (EMCY 0x8130) and disables, no sooner than its consumer time (100 ms)
//    after the console's last heartbeat; timed from cdhm-armsim's candump log.
// Every test here uses virtualcan: ctest runs them under the integration tests' RESOURCE_LOCK.

#include <gtest/gtest.h>

#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QProcessEnvironment>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "arm_connection.h"
#include "core/can/cia402.h"
#include "core/can/can_arm.h"
#include "main_window.h"
#include "tests/integration/armsim_process.h"
#include "tests/support/qt_wait.h"
#include "tests/support/realtime_canary.h"
#include "tests/support/run_program.h"

namespace cdhm::console {
namespace {

using K = runtime::Command::Kind;

using test::waitFor;

std::int64_t wallMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// One line of a candump log (protocol.md): (seconds.micros) interface id#data.
const QRegularExpression kCandump(R"(^\((\d{10})\.(\d{6})\) (can0|can1) ([0-9A-F]{3})#((?:[0-9A-F]{2}){0,8})$)");

struct LogFrame {
  std::int64_t us;
  QString interface;
  int id;
  QByteArray data;
};

std::vector<LogFrame> readCandump(const QString& path) {
  std::vector<LogFrame> frames;
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly | QIODevice::Text)) << path.toStdString();
  while (!f.atEnd()) {
    const QString line = QString::fromUtf8(f.readLine()).trimmed();
    const QRegularExpressionMatch m = kCandump.match(line);
    EXPECT_TRUE(m.hasMatch()) << line.toStdString();
    if (!m.hasMatch()) continue;
    frames.push_back({m.captured(1).toLongLong() * 1000000 + m.captured(2).toLongLong(), m.captured(3),
                      m.captured(4).toInt(nullptr, 16), QByteArray::fromHex(m.captured(5).toLatin1())});
  }
  return frames;
}

TEST(ConsoleOnCanFaults, TheGuiThreadFrozenFor500msTheLoopAndTheBusKeepTheirRate) {
  test::Armsim sim;
  QTemporaryDir dir;
  const QString log = dir.path() + "/armsim.log";
  ASSERT_TRUE(sim.start({"--log", log})) << sim.output().toStdString();
  // The console as main() builds it for `cdhm-console --can`, with a handle on the CAN arm for its
  // counters (read once the loop has stopped).
  const io::ArmFile& f = test::shippedArm();
  CanTarget target;
  std::string error;
  ASSERT_TRUE(parseCanTarget(f.model, *f.bus_map, sim.spec(), 5.0, target, error)) << error;
  target.home_feed = true;
  const hw::ArmFactory can_factory = can::canArmFactory(*f.bus_map, target);
  can::CanArm* can_arm = nullptr;
  // Destroyed before cdhm-armsim stops (a clean release, the recording closed).
  struct Gui {
    session::Session session;
    ArmConnection connection;
    MainWindow window;
    Gui(const io::ArmFile& f, const hw::ArmFactory& make, const CanTarget& target)
        : session(f.model, make), connection(session, f.bus_map, &target), window(session, &connection) {}
  };
  auto gui = std::make_unique<Gui>(
      f,
      [&](const model::ArmModel& m) {
        std::unique_ptr<hw::Arm> arm = can_factory(m);
        can_arm = dynamic_cast<can::CanArm*>(arm.get());
        return arm;
      },
      target);
  session::Session& session = gui->session;
  MainWindow& window = gui->window;
  window.resize(1400, 900);
  window.show();
  ASSERT_NE(can_arm, nullptr);
  ASSERT_TRUE(session.start(error)) << error << "\n" << sim.output().toStdString();
  session.post(runtime::Command::of(K::kLatch));
  session.post(runtime::Command::of(K::kStart));
  ASSERT_TRUE(waitFor([&] { return session.snapshot().state == runtime::State::kRunning; }, 10))
      << runtime::stateName(session.snapshot().state) << ": " << session.snapshot().fault.text.data();
  // Recording, as File → Record does: can.log has every frame the console's transport sent and
  // received, stamped by its I/O thread (the console's side of the bus).
  const QString rec = dir.path() + "/rec";
  ASSERT_TRUE(session.startRecording(rec.toStdString(), error)) << error;
  QTest::qWait(1000);  // running, every panel refreshing

  // The freeze, twice (so that the loaded machine's 1 % has a cycle to apply to): the GUI thread
  // sleeps 500 ms inside a queued call (as a slow slot would), then runs 300 ms.
  const double period_s = 1.0 / f.model.controller.rate_hz;
  struct Window {
    std::int64_t from_us = 0, to_us = 0;  // wall clock, while the GUI thread slept
    double span_s = 0;                    // loop time between the last snapshot before and the first after
    long n_slots = 0, cycles = 0, overruns = 0;
    runtime::State state = runtime::State::kDisconnected;  // the loop's, after the freeze
    std::string fault;
  };
  std::vector<Window> windows(2);
  runtime::ArmSnapshot before(f.model), after(f.model);
  test::RealtimeCanary canary;  // the machine's own wake-up latency meanwhile (realtime_canary.h)
  for (Window& w : windows) {
    QMetaObject::invokeMethod(
        &window,
        [&] {
          before = session.snapshot();  // the newest the GUI pulled (≤ one refresh old)
          w.from_us = wallMicros();
          std::this_thread::sleep_for(std::chrono::milliseconds(500));
          w.to_us = wallMicros();
        },
        Qt::QueuedConnection);
    ASSERT_TRUE(waitFor([&] { return w.to_us > 0; }, 5));
    const std::uint64_t seen = session.snapshot().sequence;  // the first snapshot pulled after it
    ASSERT_TRUE(waitFor([&] { return session.snapshot().sequence > seen; }, 2));
    after = session.snapshot();
    w.span_s = after.t_s - before.t_s;
    w.n_slots = std::lround(w.span_s / period_s);
    w.cycles = static_cast<long>(after.loop.cycles - before.loop.cycles);
    w.overruns = static_cast<long>(after.loop.overruns - before.loop.overruns);
    EXPECT_GE(w.to_us - w.from_us, 500000);
    // The last snapshot before started at most now, the first after at most a period before the end.
    EXPECT_GE(w.span_s, (w.to_us - w.from_us) * 1e-6 - period_s) << "the interval holds the freeze";
    w.state = after.state;
    w.fault = after.fault.active() ? after.fault.text.data() : "";
    QTest::qWait(300);
  }
  const test::RealtimeCanary::Figures machine = canary.stop();
  std::printf("[ freeze ] control thread under SCHED_FIFO: %s; a thread doing nothing at a higher priority woke "
              "%.0f µs late at p99, %.1f ms at worst\n",
              after.loop.realtime_priority ? "yes" : "no", machine.p99_late_s * 1e6, machine.max_late_s * 1e3);
  // The bars below are the console's, judged where the machine itself keeps a cycle: a VM that takes
  // the CPU away for more than a period stalls the canary too, and then no code here is the cause.
  if (machine.realtime && machine.max_late_s > period_s) {
    session.stop();
    gui.reset();
    GTEST_SKIP() << "this machine stalled a real-time thread doing nothing for " << machine.max_late_s * 1e3
                 << " ms (more than a " << period_s * 1e3 << " ms cycle): the freeze bars cannot be judged here";
  }
  for (const Window& w : windows) {
    EXPECT_EQ(w.state, runtime::State::kRunning) << w.fault;
    EXPECT_TRUE(w.fault.empty()) << w.fault;
  }
  session.stop();  // the loop stops: the CAN arm's counters may be read here
  const can::CanArmCounters counters = can_arm->counters();
  const std::uint64_t syncs = can_arm->syncCount();
  EXPECT_FALSE(can_arm->fault().active()) << can_arm->fault().text.data();
  gui.reset();  // the recording closed, the CAN arm released cleanly (drives disabled)
  EXPECT_FALSE(sim.waitFor("EMCY", 300)) << sim.output().toStdString();
  sim.stop();  // flushes its log

  // The loop over the intervals that hold the freezes: one cycle per slot of its own clock; a
  // skipped slot is an overrun, and on a loaded machine 1 % of the cycles may be (the CAN tests'
  // bar).
  long total_slots = 0, cycles = 0, overruns = 0;
  for (const Window& w : windows) {
    total_slots += w.n_slots;
    cycles += w.cycles;
    overruns += w.overruns;
    std::printf("[ freeze ] GUI frozen %.1f ms; loop %.3f s: %ld slots, %ld cycles, %ld overruns\n", (w.to_us - w.from_us) / 1000.0,
                w.span_s, w.n_slots, w.cycles, w.overruns);
  }
  EXPECT_GE(static_cast<double>(cycles), 0.99 * static_cast<double>(total_slots)) << cycles << " cycles in " << total_slots << " slots";
  EXPECT_LE(static_cast<double>(overruns), 0.01 * static_cast<double>(cycles));

  // The console's side of the bus while frozen (the recording's can.log): after every SYNC it sent
  // on can0, the feedback of every drive and board of the arm before its next SYNC. A frame missing
  // there was missed or late for its cycle: at most 1 % of the cycles (the CAN tests' bar).
  std::set<int> feedback_ids;
  for (const can::DriveSpec& d : f.bus_map->drives) feedback_ids.insert(0x180 + d.node);
  for (const can::BoardSpec& b : f.bus_map->boards) feedback_ids.insert(0x180 + b.node);
  const std::vector<LogFrame> console_log = readCandump(rec + "/can.log");
  long frozen_cycles = 0, frozen_missing = 0;
  for (const Window& w : windows) {
    std::vector<std::int64_t> sync_us;
    for (const LogFrame& fr : console_log)
      if (fr.interface == "can0" && fr.id == 0x080 && fr.data.isEmpty() && fr.us >= w.from_us && fr.us <= w.to_us)
        sync_us.push_back(fr.us);
    for (std::size_t k = 0; k + 1 < sync_us.size(); ++k) {
      std::set<int> seen;
      for (const LogFrame& fr : console_log)
        if (fr.us > sync_us[k] && fr.us <= sync_us[k + 1] && feedback_ids.count(fr.id)) seen.insert(fr.id);
      ++frozen_cycles;
      frozen_missing += static_cast<long>(feedback_ids.size() - seen.size());
    }
  }
  std::printf("[ freeze ] console side while frozen: %ld cycles, %ld feedback frames missing or late (of %zu a cycle); "
              "whole run: %llu SYNCs, %llu missed, %llu late (the CAN arm's counters)\n",
              frozen_cycles, frozen_missing, feedback_ids.size(), static_cast<unsigned long long>(syncs),
              static_cast<unsigned long long>(counters.missed), static_cast<unsigned long long>(counters.late));
  EXPECT_GE(frozen_cycles, static_cast<long>(windows.size()) * 45) << "about 49 SYNC intervals in each 500 ms";
  EXPECT_LE(static_cast<double>(frozen_missing), 0.01 * static_cast<double>(frozen_cycles));

  // What reached the arm while the GUI was frozen (cdhm-armsim's log, its receive times): a SYNC
  // per slot (±1 at each interval's ends) and every drive's setpoint with each.
  const std::vector<LogFrame> arm_log = readCandump(log);
  const int drives = static_cast<int>(f.bus_map->drives.size());
  for (const Window& w : windows) {
    int frozen_syncs = 0, frozen_setpoints = 0;
    for (const LogFrame& fr : arm_log) {
      if (fr.us < w.from_us || fr.us > w.to_us) continue;
      frozen_syncs += fr.interface == "can0" && fr.id == 0x080 && fr.data.isEmpty();
      frozen_setpoints += fr.id > 0x200 && fr.id < 0x280 && fr.data.size() == 4;
    }
    const long frozen_slots = std::lround((w.to_us - w.from_us) * 1e-6 / period_s);
    std::printf("[ freeze ] at the arm while frozen: %d SYNCs on can0 (%ld slots), %d setpoints (%d drives)\n", frozen_syncs,
                frozen_slots, frozen_setpoints, drives);
    EXPECT_GE(frozen_syncs, frozen_slots - 1);
    EXPECT_LE(frozen_syncs, frozen_slots + 1);
    EXPECT_GE(frozen_setpoints, drives * (frozen_syncs - 1));
  }
}

// ---- cdhm-console --can killed ------------------------------------------------------------------

TEST(ConsoleOnCanFaults, TheConsoleKilledTheDrivesStopOnTheLostHeartbeatWithEmcy8130) {
  test::Armsim sim;
  QTemporaryDir dir;
  const QString log = dir.path() + "/armsim.log", rec = dir.path() + "/rec";
  ASSERT_TRUE(sim.start({"--log", log})) << sim.output().toStdString();
  // The console's scripted start (the screenshot mode: enable, latch as found, start), recording
  // its events; the screenshot is 600 s away: it never comes.
  QProcess console;
  console.setProcessEnvironment(test::programEnvironment(dir.path()));
  console.setProcessChannelMode(QProcess::MergedChannels);
  console.start(test::binPath("cdhm-console"), {"--can", QString::fromStdString(sim.spec()), "--home-feed", "--record", rec, "--screenshot",
                                               dir.path() + "/never.png", "--after-s", "600"});
  ASSERT_TRUE(console.waitForStarted(10000));
  // Running, as its event log says (the recording's events.log, flushed every 100 ms).
  QString said;
  auto running = [&] {
    said += QString::fromUtf8(console.readAll());
    QFile events(rec + "/events.log");
    return events.open(QIODevice::ReadOnly) && events.readAll().contains("Ready → Running");
  };
  ASSERT_TRUE(waitFor(running, 30)) << said.toStdString() << sim.output().toStdString();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // running half a second
  ASSERT_EQ(console.state(), QProcess::Running) << said.toStdString();
  const std::int64_t killed_us = wallMicros();
  console.kill();  // SIGKILL: no clean disconnect, its heartbeat just stops
  ASSERT_TRUE(console.waitForFinished(5000));
  EXPECT_EQ(console.exitStatus(), QProcess::CrashExit);
  ASSERT_TRUE(sim.waitFor("node 37 sent EMCY 0x8130", 5000)) << sim.output().toStdString();
  const QString out = sim.stop();

  // Every drive reported it, once, and none is enabled any more.
  std::set<int> reported;
  const QRegularExpression emcy_line(R"(node (\d+) sent EMCY 0x8130 \(heartbeat)");
  for (auto it = emcy_line.globalMatch(out); it.hasNext();) reported.insert(it.next().captured(1).toInt());
  const std::size_t drives = test::shippedArm().bus_map->drives.size();
  EXPECT_EQ(reported.size(), drives) << out.toStdString();
  EXPECT_TRUE(out.contains("drives: 0 enabled, " + QString::number(drives) + " in fault")) << out.toStdString();

  // From cdhm-armsim's log: every drive was enabled (its last feedback before the kill), and its
  // EMCY 0x8130 came no sooner than its 100 ms consumer time after the console's last heartbeat on
  // its interface.
  std::map<QString, std::int64_t> last_heartbeat_us;
  std::map<int, std::uint16_t> last_statusword;  // drive node id → statusword of its last TPDO1
  std::map<int, std::pair<QString, std::int64_t>> emcy_us;
  std::set<int> drive_ids;
  for (const can::DriveSpec& d : test::shippedArm().bus_map->drives) drive_ids.insert(d.node);
  for (const LogFrame& fr : readCandump(log)) {
    if (fr.id == 0x77F && fr.us <= killed_us + 100000) last_heartbeat_us[fr.interface] = fr.us;
    const int node = fr.id & 0x7F;
    if ((fr.id & 0x780) == 0x180 && drive_ids.count(node) && fr.data.size() == 8 && fr.us <= killed_us)
      last_statusword[node] = static_cast<std::uint16_t>(static_cast<std::uint8_t>(fr.data[0]) | static_cast<std::uint8_t>(fr.data[1]) << 8);
    if ((fr.id & 0x780) == 0x080 && drive_ids.count(node) && fr.data.size() >= 2 &&
        static_cast<std::uint8_t>(fr.data[0]) == 0x30 && static_cast<std::uint8_t>(fr.data[1]) == 0x81)
      emcy_us.emplace(node, std::pair{fr.interface, fr.us});
  }
  ASSERT_EQ(last_statusword.size(), drives);
  for (const auto& [node, sw] : last_statusword)
    EXPECT_EQ(can::driveState(sw), can::DriveState::kOperationEnabled) << "drive " << node << " statusword 0x" << std::hex << sw;
  ASSERT_EQ(emcy_us.size(), drives);
  std::int64_t first = INT64_MAX, last = 0;
  for (const auto& [node, at] : emcy_us) {
    ASSERT_TRUE(last_heartbeat_us.count(at.first)) << at.first.toStdString();
    const std::int64_t after = at.second - last_heartbeat_us[at.first];
    first = std::min(first, after);
    last = std::max(last, after);
    EXPECT_GE(after, 100000) << "drive " << node << " faulted before its 100 ms consumer time";
    EXPECT_LT(after, 3000000) << "drive " << node;
  }
  std::printf("[ killed ] %zu drives: EMCY 0x8130 %.1f–%.1f ms after the console's last heartbeat (consumer time 100 ms)\n",
              emcy_us.size(), first / 1000.0, last / 1000.0);
}

}  // namespace
}  // namespace cdhm::console
