// End to end over virtualcan: cdhm-armsim as a separate process, the console's CanArm in this one.
//  - An experiment through CanArm in real time behaves like the lockstep run of the same file with
//    the same controller (the controller is being re-tuned: the test compares the two runs, not
//    absolute bars).
//  - The console's CAN log of that run: every line in strict candump format, as many lines as the
//    transport counted frames.
//  - `cdhm run --hardware`: the same summary.json and telemetry.csv as the lockstep run; its
//    refusals; the console killed mid-run (the drives stop on the lost heartbeat with EMCY 0x8130).
//  - Bus-off and write errors through the real transport, on fake devices with emulated nodes.

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTextStream>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "core/can/candump.h"
#include "core/can/emulation/node_set.h"
#include "core/experiment/experiment.h"
#include "core/experiment/experiment_runner.h"
#include "core/sim/simulated_arm_factory.h"
#include "tests/integration/armsim_process.h"
#include "tests/support/fake_can_device.h"
#include "tests/support/ideal_plant.h"
#include "tests/support/run_program.h"

namespace cdhm::test {
namespace {

// The strict candump format of protocol.md: (10.6 digits) iface 3-hex-id#hex-pairs.
const QRegularExpression kCandump(
    R"(^\((\d{10})\.(\d{6})\) (can0|can1) ([0-9A-F]{3})#((?:[0-9A-F]{2}){0,8})$)");

struct Stats {
  double mean = 0, sd = 0;
};
Stats statsOf(const std::vector<record::TelemetryRow>& rows, int axis, double from_s) {
  std::vector<double> v;
  for (const auto& r : rows)
    if (r.t_s >= from_s) v.push_back(r.angle_deg[axis]);
  Stats s;
  if (v.empty()) return s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(v.size()));
  return s;
}

// SYNCs each enabling step of cdhm-armsim's drives takes (their transient states, issue 18).
constexpr int kTransitionSyncs = 5;

// The paper's six-joint sequence through CanArm on cdhm-armsim, its drives in `mode`, against the
// lockstep run of the same file.
void sixJointSequenceOverCanLikeTheLockstepRun(can::DriveMode mode) {
  const io::ArmFile& f = shippedArm();
  // The paper's six-joint sequence, whole (16 s in real time). The arm is latched as found in both
  // runs: a pretension read from the drives' currents ends a little apart from the simulated
  // arm's (CdhmRunHardware.PretensionsFromTheDrivesCurrents... compares the two).
  experiment::Experiment e = experiment::loadExperiment(
      test::resourcePath("experiments/six-joint-sequence.json"), f.model);
  e.pretension = false;
  const experiment::ExperimentResult lockstep = experiment::runExperiment(e, f.model, sim::simulatedArmFactory, "");

  Armsim sim;
  ASSERT_TRUE(sim.start({"--transition-syncs", QString::number(kTransitionSyncs)})) << sim.output().toStdString();
  QTemporaryDir dir;
  const std::string log = (dir.path() + "/console.log").toStdString();
  model::ArmModel arm = f.model;
  arm.controller = e.controller;
  arm.sim = e.sim;
  Console console(sim.spec(), log, e.controller.rate_hz, mode);
  experiment::RunSetup setup;
  setup.real_time = true;
  const experiment::ExperimentResult can =
      experiment::runExperimentOn(e, arm, *console.can_arm, setup, "");

  // The same run, cycle for cycle (a late cycle may skip a slot).
  // (On a loaded machine the real-time loop may fall behind and skip slots: the rows then skip
  // them.)
  const double overruns = can.summary["loop"].toObject()["overruns"].toDouble();
  EXPECT_NEAR(can.rows.back().t_s, lockstep.rows.back().t_s, 0.0101);
  EXPECT_GE(static_cast<double>(can.rows.size()), static_cast<double>(lockstep.rows.size()) / 2)
      << overruns << " overruns";
  // A feedback frame late for its cycle is counted, not a fault (protocol.md); on a loaded
  // machine a few are: at most 1 % of the feedbacks expected here. `missed` counts node-cycles
  // (a node without feedback in a cycle), so the bound is 1 % of cycles × nodes: one late cycle
  // of the whole bus (43 nodes) is 43, which a single 10-20 ms stall of the virtualised machine
  // causes (seen in CI: 86 of 1601 cycles × 43 nodes on a quiet machine).
  const double feedbacks_expected =
      static_cast<double>(can.rows.size()) * static_cast<double>(console.can_arm->nodes().size());
  EXPECT_LE(static_cast<double>(console.can_arm->counters().missed), 0.01 * feedbacks_expected)
      << "of " << feedbacks_expected << " node-cycles";
  EXPECT_FALSE(console.can_arm->fault().active()) << console.can_arm->fault().text.data();
  // The bars of the lockstep run (tests/core/experiment/experiment_bars_test.cpp), reached over CAN:
  // every stepped joint at 10° ± 0.1° at the end, the others at 0 ± 0.1°, every cable within the
  // paper's ±2 mm.
  const QJsonArray joints = can.summary["joints"].toArray();
  ASSERT_EQ(joints.size(), lockstep.summary["joints"].toArray().size());
  for (const QJsonValue& j : joints) {
    const QJsonObject o = j.toObject();
    EXPECT_NEAR(o["final_alpha_deg"].toDouble(), o["target_alpha_deg"].toDouble(), 0.1) << "joint " << o["joint"].toInt();
    EXPECT_NEAR(o["final_beta_deg"].toDouble(), o["target_beta_deg"].toDouble(), 0.1) << "joint " << o["joint"].toInt();
  }
  for (const QJsonValue& c : can.summary["cables"].toArray()) {
    EXPECT_GE(c.toObject()["eps_min_mm"].toDouble(), -2.0) << "cable " << c.toObject()["cable"].toInt();
    EXPECT_LE(c.toObject()["eps_max_mm"].toDouble(), 2.0) << "cable " << c.toObject()["cable"].toInt();
  }
  // And like the lockstep run over the last second: every axis's mean angle within 0.1°.
  for (int a = 0; a < arm.angles(); ++a) {
    const Stats l = statsOf(lockstep.rows, a, e.duration_s - 1.0), c = statsOf(can.rows, a, e.duration_s - 1.0);
    EXPECT_NEAR(c.mean, l.mean, 0.1) << "joint " << a / 2 + 1 << (a % 2 ? " beta" : " alpha") << ": lockstep "
                                     << l.mean << " ± " << l.sd << ", CAN " << c.mean << " ± " << c.sd;
  }

  // The console's CAN log of the run: every line strict candump, one per frame counted.
  console.can_arm->disconnect();
  std::uint64_t counted = 0;
  for (int b = 0; b < console.qt->busCount(); ++b)
    counted += console.qt->counters(b).tx_frames + console.qt->counters(b).rx_frames;
  QFile file(QString::fromStdString(log));
  ASSERT_TRUE(file.open(QIODevice::ReadOnly | QIODevice::Text));
  QTextStream in(&file);
  std::uint64_t lines = 0, syncs = 0, setpoints = 0;
  long long previous_us = 0;
  while (!in.atEnd()) {
    const QString line = in.readLine();
    ++lines;
    const QRegularExpressionMatch m = kCandump.match(line);
    ASSERT_TRUE(m.hasMatch()) << "line " << lines << ": " << line.toStdString();
    ASSERT_FALSE(can::checkCandumpFormat(line.toStdString()).has_value()) << line.toStdString();
    const long long us = m.captured(1).toLongLong() * 1000000 + m.captured(2).toLongLong();
    EXPECT_GE(us + 2000, previous_us)
        << "line " << lines << " goes back in time";  // two threads stamp
    previous_us = std::max(previous_us, us);
    syncs += m.captured(4) == "080" && m.captured(5).isEmpty();
    setpoints +=
        m.captured(4).toInt(nullptr, 16) > 0x200 && m.captured(4).toInt(nullptr, 16) < 0x280;
  }
  EXPECT_EQ(lines, counted) << "the log has a line for every frame the transport counted";
  EXPECT_EQ(lines, console.qt->logLines());
  EXPECT_EQ(syncs, 2 * console.can_arm->syncCount());
  // 37 setpoints (RPDO1) with each SYNC of connect() (the 3 enable steps take kTransitionSyncs
  // each, the drives' transient states, and the feed's homing some 50 more), and in every cycle
  // since: the first reading's, the latch's and one a row. Each one counted by CanArm.
  EXPECT_EQ(setpoints, console.can_arm->counters().setpoints);
  EXPECT_EQ(setpoints % 37, 0u);
  // (In Interpolated Position Mode nothing is preloaded while enabling: the lead's points instead.)
  const std::uint64_t in_connect = mode == can::DriveMode::kPosition ? 3 * kTransitionSyncs : can::kIpmLeadPoints;
  EXPECT_GE(setpoints, 37 * (in_connect + 2 + can.rows.size()));
  EXPECT_LE(setpoints, 37 * (console.can_arm->syncCount() + 2));
  sim.stop();
}

TEST(CanIntegration, AnExperimentThroughCanArmBehavesLikeTheLockstepRun) {
  sixJointSequenceOverCanLikeTheLockstepRun(can::DriveMode::kPosition);
}

// The same with the drives in Interpolated Position Mode (issue 18): within the same bars, the
// setpoints reaching the motors kIpmLeadPoints cycles later through the drives' buffers.
TEST(CanIntegration, TheSixJointSequenceInInterpolatedPositionModeMeetsTheSameBars) {
  sixJointSequenceOverCanLikeTheLockstepRun(can::DriveMode::kInterpolated);
}

// ---- cdhm run --hardware
// ---------------------------------------------------------------------------

struct Proc {
  int code = -1;
  QString out, err;
};

Proc runCdhm(const QStringList& args, int timeout_ms = 60000) {
  RunOptions options;
  options.timeout_ms = timeout_ms;
  const ProgramResult r = runProgram("cdhm", args, options);
  EXPECT_FALSE(r.timed_out) << r.describe("cdhm " + args.join(' '));
  return {r.code, QString::fromUtf8(r.out), QString::fromUtf8(r.err)};
}

QString writeExperiment(const QTemporaryDir& dir, const char* name, const QByteArray& json) {
  const QString path = dir.path() + "/" + name;
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(json);
  return path;
}

QJsonObject readJson(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
  return QJsonDocument::fromJson(f.readAll()).object();
}

QString firstLine(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly | QIODevice::Text)) << path.toStdString();
  return QString::fromUtf8(f.readLine()).trimmed();
}

TEST(CdhmRunHardware, WritesTheSameSummaryAndTelemetryAsTheLockstepRun) {
  QTemporaryDir dir;
  const QString exp = writeExperiment(dir, "step.json", R"({"name": "step", "duration_s": 1.0,
      "targets": [{"t_s": 0.3, "joint": 1, "alpha_deg": 3}]})");
  const Proc lockstep = runCdhm({"run", exp, "--out", dir.path() + "/lockstep"});
  ASSERT_EQ(lockstep.code, 0) << lockstep.err.toStdString();
  Armsim sim;
  ASSERT_TRUE(sim.start()) << sim.output().toStdString();
  const Proc hw =
      runCdhm({"run", exp, "--out", dir.path() + "/hw", "--hardware",
               QString::fromStdString(sim.spec()), "--can-log", dir.path() + "/can.log", "--home-feed"});
  ASSERT_EQ(hw.code, 0) << hw.err.toStdString() << hw.out.toStdString();
  EXPECT_TRUE(hw.err.contains("CAN bus load: can0 (buses can0, can1): 49.1 % at 100 Hz"))
      << hw.err.toStdString();
  EXPECT_FALSE(hw.err.contains("the pretension step is skipped")) << hw.err.toStdString();
  const QJsonObject a = readJson(dir.path() + "/lockstep/summary.json"),
                    b = readJson(dir.path() + "/hw/summary.json");
  // Every key of the lockstep summary, plus the bus figures; the printed summary is the file's.
  // `truth` is the simulator's own (design/observer.md): an arm without truth has none.
  for (const QString& key : a.keys()) {
    if (key == "truth") continue;
    EXPECT_TRUE(b.contains(key)) << key.toStdString();
  }
  EXPECT_FALSE(b.contains("truth"));
  // The observer on the CAN arm (tensions read from the drives' currents) decides nothing on this step.
  const QJsonObject obs = b["observer"].toObject();
  EXPECT_FALSE(obs.contains("estimate"));
  EXPECT_TRUE(obs["contacts"].toArray().isEmpty()) << QJsonDocument(obs).toJson().toStdString();
  EXPECT_TRUE(obs["cable_faults"].toArray().isEmpty()) << QJsonDocument(obs).toJson().toStdString();
  EXPECT_TRUE(obs["held_at_s"].isNull());
  EXPECT_EQ(QJsonDocument::fromJson(hw.out.toUtf8()).object(), b);
  EXPECT_EQ(b["loop"].toObject()["pacing"].toString(), "real-time");
  EXPECT_FALSE(b["pretension"].toObject().contains("skipped"));  // pretensioned from the currents
  EXPECT_GT(b["pretension"].toObject()["time_s"].toDouble(), 0.0);
  const QJsonObject c = b["can"].toObject();
  EXPECT_EQ(c["plugin"].toString(), "virtualcan");
  EXPECT_EQ(c["interfaces"].toArray().size(), 2);
  EXPECT_EQ(c["feedback_missed"].toDouble(), 0);
  // cdhm-armsim's feed powered on unreferenced: homed with --home-feed, and said so.
  EXPECT_TRUE(c["feed_homed"].toBool());
  EXPECT_EQ(c["drive_mode"].toString(), "position");
  EXPECT_TRUE(hw.err.contains("the feed was homed: it is at 5.0 mm")) << hw.err.toStdString();
  // The real-time figures: how late the cycles started, and the feedback→setpoint time, each with
  // p50 ≤ p99 ≤ max (their values depend on the machine: docs/reliability.md has them).
  for (const QJsonObject& f : {b["loop"].toObject()["jitter_ms"].toObject(), c["feedback_to_setpoint_us"].toObject()}) {
    ASSERT_TRUE(f["p50"].isDouble() && f["p99"].isDouble() && f["max"].isDouble()) << QJsonDocument(f).toJson().toStdString();
    EXPECT_GE(f["p50"].toDouble(), 0);
    EXPECT_LE(f["p50"].toDouble(), f["p99"].toDouble());
    EXPECT_LE(f["p99"].toDouble(), f["max"].toDouble());
  }
  // The same telemetry columns but the truth's, which only the simulated arm has and which come
  // last (design/observer.md); the tension columns are empty (experiments.md: the simulated
  // arm's true tension; a CAN arm's read from its currents is the observer's tension_est_N).
  const QString lock_header = firstLine(dir.path() + "/lockstep/telemetry.csv"),
                hw_header = firstLine(dir.path() + "/hw/telemetry.csv");
  ASSERT_TRUE(lock_header.startsWith(hw_header + ",")) << hw_header.toStdString();
  for (const QString& column : lock_header.mid(hw_header.size() + 1).split(','))
    EXPECT_TRUE(column.contains("_true")) << column.toStdString();
  const auto rows = record::readTelemetryCsv((dir.path() + "/hw/telemetry.csv").toStdString(),
                                              shippedArm().model);
  // One row a cycle up to the end of the experiment (a late cycle skips the slots it missed).
  ASSERT_FALSE(rows.empty());
  EXPECT_NEAR(rows.back().t_s, 1.0, 0.0101);
  EXPECT_EQ(static_cast<double>(rows.size()), b["loop"].toObject()["cycles"].toDouble());
  EXPECT_TRUE(std::isnan(rows.back().tension_N[0]));
  // The CAN log: strict lines, as many as the interfaces counted.
  QFile log(dir.path() + "/can.log");
  ASSERT_TRUE(log.open(QIODevice::ReadOnly | QIODevice::Text));
  double lines = 0;
  while (!log.atEnd()) {
    const QString line = QString::fromUtf8(log.readLine()).chopped(1);
    ASSERT_TRUE(kCandump.match(line).hasMatch()) << line.toStdString();
    ++lines;
  }
  // After its clean disconnect it says how many frames went each way: the log has them all.
  const QRegularExpressionMatch m =
      QRegularExpression(R"(CAN: (\d+) frames sent, (\d+) received)").match(hw.err);
  ASSERT_TRUE(m.hasMatch()) << hw.err.toStdString();
  EXPECT_EQ(lines, m.captured(1).toDouble() + m.captured(2).toDouble());
  // The summary's counters were taken before that disconnect.
  double counted = 0;
  for (const QJsonValue& i : c["interfaces"].toArray())
    counted += i["tx_frames"].toDouble() + i["rx_frames"].toDouble();
  EXPECT_LE(counted, lines);
  sim.stop();
}

// cdhm run --hardware pretensions a CAN arm from its drives' currents (issue 30): against
// cdhm-armsim's truth (--truth), every joint's mean tension within 10 % of the target and every
// cable within 10 % of the target from where the lockstep run's pretension (the simulated arm
// reading its true tensions) leaves it; the pose's gravity load splits each joint's three.
TEST(CdhmRunHardware, PretensionsFromTheDrivesCurrentsWithinTenPercentOfTheTruth) {
  QTemporaryDir dir;
  const QString exp = writeExperiment(dir, "rest.json", R"({"name": "rest", "duration_s": 1.0})");
  const Proc lockstep = runCdhm({"run", exp, "--out", dir.path() + "/lockstep"});
  ASSERT_EQ(lockstep.code, 0) << lockstep.err.toStdString();
  Armsim sim;
  const QString truth_path = dir.path() + "/truth.csv";
  ASSERT_TRUE(sim.start({"--truth", truth_path})) << sim.output().toStdString();
  const Proc hw = runCdhm({"run", exp, "--out", dir.path() + "/hw", "--hardware", QString::fromStdString(sim.spec()), "--home-feed"});
  ASSERT_EQ(hw.code, 0) << hw.err.toStdString() << hw.out.toStdString();
  sim.stop();
  const model::ArmModel& arm = shippedArm().model;
  const double target = arm.cable.pretension_N;
  const QJsonObject pre = readJson(dir.path() + "/hw/summary.json")["pretension"].toObject();
  EXPECT_FALSE(pre.contains("skipped"));
  EXPECT_EQ(pre["target_N"].toDouble(), target);
  // The truth's last row: the arm at rest, pretensioned, held (drives disabled on the brake).
  QFile f(truth_path);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly | QIODevice::Text));
  const QStringList header = QString::fromUtf8(f.readLine()).trimmed().split(',');
  QStringList last;
  while (!f.atEnd()) {
    const QStringList row = QString::fromUtf8(f.readLine()).trimmed().split(',');
    if (row.size() == header.size()) last = row;
  }
  ASSERT_EQ(last.size(), header.size());
  ASSERT_EQ(header.indexOf("tension_N_1"), 1);
  const auto rows = record::readTelemetryCsv((dir.path() + "/lockstep/telemetry.csv").toStdString(), arm);
  ASSERT_FALSE(rows.empty());
  const Eigen::VectorXd& reference = rows.back().tension_N;
  double worst_mean = 0, worst_cable = 0;
  for (int i = 0; i < arm.joints(); ++i) {
    double mean = 0;
    for (int local = 0; local < 3; ++local) mean += last[1 + arm.jointCable(i, local)].toDouble() / 3.0;
    EXPECT_NEAR(mean, target, 0.1 * target) << "joint " << i + 1;
    worst_mean = std::max(worst_mean, std::abs(mean - target));
  }
  for (int j = 0; j < arm.cables(); ++j) {
    EXPECT_NEAR(last[1 + j].toDouble(), reference[j], 0.1 * target) << "cable " << j + 1;
    worst_cable = std::max(worst_cable, std::abs(last[1 + j].toDouble() - reference[j]));
  }
  std::printf("cdhm run --hardware: pretensioned in %.2f s; worst joint mean %.2f N off %.0f N, worst cable %.2f N off the lockstep run's\n",
              pre["time_s"].toDouble(), worst_mean, target, worst_cable);
}

TEST(CdhmRunHardware, RefusesBadInputWithExitStatus2) {
  QTemporaryDir dir;
  const QString fast = writeExperiment(dir, "fast.json", R"({"name": "fast", "duration_s": 1.0,
      "controller": {"rate_hz": 400}, "targets": []})");
  const QString ok =
      writeExperiment(dir, "ok.json", R"({"name": "ok", "duration_s": 1.0, "targets": []})");
  const Proc load =
      runCdhm({"run", fast, "--out", dir.path() + "/o", "--hardware", "virtualcan:can0,can1"});
  EXPECT_EQ(load.code, 2);
  EXPECT_TRUE(load.err.contains(
      "the control rate 400 Hz would load the buses beyond 70 %: can0 (buses can0, can1): 191.2 %"))
      << load.err.toStdString();
  const Proc spec = runCdhm(
      {"run", ok, "--out", dir.path() + "/o", "--hardware", "virtualcan:can0,can1,can2,can3,can4"});
  EXPECT_EQ(spec.code, 2);
  EXPECT_TRUE(spec.err.contains("5 interfaces for the arm file's 4 buses"))
      << spec.err.toStdString();
  const Proc log = runCdhm({"run", ok, "--out", dir.path() + "/o", "--can-log", "x.log"});
  EXPECT_EQ(log.code, 2);
  EXPECT_TRUE(log.err.contains("need --hardware")) << log.err.toStdString();
}

TEST(CdhmRunHardware, AMissingInterfaceSaysWhatToDo) {
  QTemporaryDir dir;
  const QString ok =
      writeExperiment(dir, "ok.json", R"({"name": "ok", "duration_s": 1.0, "targets": []})");
  // This machine's kernel has no SocketCAN ("Address family not supported by protocol"); a CAN
  // kernel without the interfaces says "No such device". Either way: the command to run.
  const Proc r = runCdhm(
      {"run", ok, "--out", dir.path() + "/o", "--hardware", "socketcan:cdhmnosuch0,cdhmnosuch1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.err.contains("sudo ip link set cdhmnosuch0 up type can bitrate 1000000"))
      << r.err.toStdString();
  EXPECT_TRUE(r.err.contains("txqueuelen 1000")) << r.err.toStdString();
}

TEST(CdhmRunHardware, KilledMidRunTheDrivesStopOnTheLostHeartbeatWithEmcy8130) {
  QTemporaryDir dir;
  const QString exp =
      writeExperiment(dir, "long.json", R"({"name": "long", "duration_s": 20.0, "pretension": false,
      "targets": [{"t_s": 0.2, "joint": 3, "beta_deg": 4}]})");
  Armsim sim;
  const QString log = dir.path() + "/armsim.log";
  ASSERT_TRUE(sim.start({"--log", log})) << sim.output().toStdString();
  QProcess console;
  console.setProcessChannelMode(QProcess::MergedChannels);
  console.start(binPath("cdhm"), {"run", exp, "--out", dir.path() + "/o", "--hardware",
                                  QString::fromStdString(sim.spec()), "--home-feed"});
  QString said;
  for (int i = 0; i < 300 && !said.contains("connected; running"); ++i) {
    console.waitForReadyRead(50);
    said += QString::fromUtf8(console.readAll());
  }
  ASSERT_TRUE(said.contains("connected; running")) << said.toStdString();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  console.kill();  // SIGKILL: no clean disconnect, the heartbeat just stops
  ASSERT_TRUE(console.waitForFinished(5000));
  ASSERT_TRUE(sim.waitFor("node 37 sent EMCY 0x8130", 5000)) << sim.output().toStdString();
  const QString out = sim.stop();
  // Every drive reported it, once, and none is enabled any more.
  std::set<int> nodes;
  const QRegularExpression emcy(R"(node (\d+) sent EMCY 0x8130 \(heartbeat)");
  for (auto it = emcy.globalMatch(out); it.hasNext();) nodes.insert(it.next().captured(1).toInt());
  EXPECT_EQ(nodes.size(), 37u) << out.toStdString();
  EXPECT_TRUE(out.contains("drives: 0 enabled, 37 in fault")) << out.toStdString();
  // Timing, from cdhm-armsim's log: no EMCY before 100 ms after the console's last heartbeat.
  QFile f(log);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly | QIODevice::Text));
  std::map<QString, long long> last_heartbeat_us;  // per interface: the drives consume their own
  std::map<int, std::pair<QString, long long>> emcy_us;
  while (!f.atEnd()) {
    const QString line = QString::fromUtf8(f.readLine()).chopped(1);
    const QRegularExpressionMatch m = kCandump.match(line);
    ASSERT_TRUE(m.hasMatch()) << line.toStdString();
    const long long us = m.captured(1).toLongLong() * 1000000 + m.captured(2).toLongLong();
    const int id = m.captured(4).toInt(nullptr, 16);
    if (id == 0x77F) last_heartbeat_us[m.captured(3)] = us;
    if (id > 0x080 && id < 0x100 && m.captured(5).startsWith("3081"))
      emcy_us.emplace(id - 0x80, std::pair{m.captured(3), us});
  }
  ASSERT_EQ(emcy_us.size(), 37u);
  for (const auto& [node, at] : emcy_us) {
    const long long after = at.second - last_heartbeat_us[at.first];
    EXPECT_GE(after, 100000) << "drive " << node << " faulted before its 100 ms consumer time";
    EXPECT_LT(after, 3000000) << "drive " << node;
  }
}

TEST(CdhmArmsim, RefusesBadInputWithExitStatus2AndTheReason) {
  struct Case {
    QStringList args;
    const char* message;
  };
  const Case cases[] = {
      {{}, "missing --can PLUGIN:IFACES"},
      {{"--can", "virtualcan:can0,can1", "--fault", "explode,node=1"}, "unknown fault \"explode\""},
      {{"--can", "virtualcan:can0,can1", "--fault", "drop,node=99"}, "no node 99 in the bus map"},
      {{"--can", "virtualcan:can0,can1", "--fault", "emcy,node=0x41,code=0x8611"}, "not a drive"},
      {{"--can", "virtualcan:can0,can1", "--rate", "0"}, "--rate must be a number in [1, 2000] Hz"},
      {{"--can", "virtualcan:can0,can1", "--arm", "/nonexistent/arm.json"},
       "/nonexistent/arm.json: cannot be read"},
      {{"--can", "virtualcan:a,b,c,d,e"}, "5 interfaces for the arm file's 4 buses"},
      {{"--can", "virtualcan:can0,can1", "extra"}, "unexpected argument \"extra\""},
      {{"--bogus"}, "bogus"},
  };
  for (const Case& c : cases) {
    QProcess p;
    p.start(binPath("cdhm-armsim"), c.args);
    ASSERT_TRUE(p.waitForFinished(20000));
    const QString err = QString::fromUtf8(p.readAllStandardError());
    EXPECT_EQ(p.exitCode(), 2) << c.args.join(' ').toStdString() << ": " << err.toStdString();
    EXPECT_TRUE(err.contains(c.message))
        << c.args.join(' ').toStdString() << ": " << err.toStdString();
  }
}

// ---- the real transport on fake devices ---------------------------------------------------------

// Two fake devices whose frames reach emulated nodes (and their answers come back), so that CanArm
// runs on QtCanTransport exactly as on a bus, and the test can put a device bus-off or fill its
// queue.
struct FakeBus {
  const io::ArmFile& f = shippedArm();
  can::BusLayout layout;
  std::unique_ptr<IdealPlant> plant;
  std::unique_ptr<can::emulation::NodeSet> nodes;
  std::vector<FakeCanDevice*> devices;
  std::vector<can::emulation::BusFrame> out;
  FakeBus() {
    std::string error;
    EXPECT_TRUE(can::parseBusLayout("socketcan:can0,can1", *f.bus_map, layout, error));
    plant = std::make_unique<IdealPlant>(f.model, *f.bus_map);
    nodes = std::make_unique<can::emulation::NodeSet>(*f.bus_map, layout.interface_of_bus, *plant,
                                                      0.01);
  }
  void deliver() {
    for (const auto& b : out)
      devices[static_cast<std::size_t>(b.bus)]->receive(QCanBusFrame(
          b.frame.id, QByteArray(reinterpret_cast<const char*>(b.frame.data.data()), b.frame.dlc)));
    out.clear();
  }
};

class BusDevice : public FakeCanDevice {
 public:
  BusDevice(FakeBus& bus, int index) : m_bus(bus), m_index(index) {}
  bool writeFrame(const QCanBusFrame& frame) override {
    if (!FakeCanDevice::writeFrame(frame)) return false;
    can::Frame f;
    f.id = frame.frameId();
    const QByteArray payload = frame.payload();
    f.dlc = static_cast<std::uint8_t>(std::min<qsizetype>(payload.size(), 8));
    std::copy(payload.begin(), payload.begin() + f.dlc, f.data.begin());
    const std::int64_t now = can::steadyMicros(can::SteadyClock::now());
    if (!m_powered_on) {
      m_powered_on = true;
      if (m_index == 0) m_bus.nodes->powerOnAll(now, m_bus.out);
    }
    m_bus.nodes->receive(m_index, f, now, m_bus.out);
    m_bus.nodes->tick(now, m_bus.out);
    m_bus.deliver();
    return true;
  }

 private:
  FakeBus& m_bus;
  int m_index;
  bool m_powered_on = false;
};

TEST(CanArmOnFakeDevices, BusOffAndWriteErrorsAreFaultsThatSayWhatToDo) {
  for (const bool bus_off : {true, false}) {
    SCOPED_TRACE(bus_off ? "bus-off" : "write error");
    FakeBus bus;
    can::QtCanTransport::Options t;
    t.plugin = "socketcan";
    t.interfaces = bus.layout.interfaces;
    t.factory = [&bus](const QString&, const QString&, QString*) -> QCanBusDevice* {
      auto* d = new BusDevice(bus, static_cast<int>(bus.devices.size()));
      bus.devices.push_back(d);
      return d;
    };
    auto transport = std::make_unique<can::QtCanTransport>(t);
    can::QtCanTransport* qt = transport.get();
    can::CanArm arm(bus.f.model, *bus.f.bus_map, bus.layout, std::move(transport), {.home_feed = true});
    runtime::ControlCycle cycle(bus.f.model, arm);
    std::string error;
    ASSERT_TRUE(cycle.connect(error)) << error;
    cycle.latchWithoutPretension();
    for (int k = 0; k < 5; ++k) cycle.step(k * 0.01, 0.01);
    ASSERT_TRUE(cycle.start());
    cycle.step(0.05, 0.01);
    ASSERT_EQ(cycle.state(), runtime::State::kRunning) << arm.fault().text.data();
    qt->runInIoThread([&](can::CanBusSet& set) {
      auto& dev = *static_cast<FakeCanDevice*>(set.device(1));
      if (bus_off)
        dev.busOff();
      else
        dev.fail_writes = true;
    });
    const std::uint64_t injected = arm.syncCount();
    for (int k = 0; k < 3 && cycle.state() == runtime::State::kRunning; ++k)
      cycle.step(0.06 + k * 0.01, 0.01);
    ASSERT_EQ(cycle.state(), runtime::State::kFault);
    EXPECT_EQ(arm.fault().kind, hw::ArmFault::Kind::kBus);
    EXPECT_EQ(arm.fault().bus, 2) << "the first of the arm's buses on interface can1";
    EXPECT_LE(arm.faultCycle() - injected, 2u) << "seen at the next cycle's read";
    const std::string text = arm.fault().text.data();
    if (bus_off) {
      EXPECT_NE(text.find("can1: bus-off (bus off): check termination, wiring"), std::string::npos)
          << text;
    } else {
      EXPECT_NE(text.find("can1: write failed (No buffer space available)"), std::string::npos)
          << text;
      EXPECT_NE(text.find("txqueuelen 1000"), std::string::npos) << text;
    }
  }
}

}  // namespace
}  // namespace cdhm::test
