// Recording and replay (recording.h, replay.h): a recording read back gives the controller exactly
// the inputs it had, so a replay with the recorded parameters reproduces every recorded setpoint
// bit for bit, from the first cycle on or from the middle of a run; other parameters give other
// setpoints; bad --gains are refused with the item and the reason.

#include "core/record/replay.h"

#include <gtest/gtest.h>

#include <QFile>
#include <QJsonDocument>
#include <QTemporaryDir>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <thread>

#include "core/control/cable_controller.h"
#include "core/io/json_reader.h"
#include "core/runtime/control_loop.h"
#include "core/record/recorder.h"
#include "core/record/recording.h"
#include "core/record/replay_source.h"
#include "core/sim/simulated_arm.h"
#include "core/record/recording_loader.h"
#include "tests/support/test_arm.h"

namespace cdhm::record {
using namespace runtime;
namespace {

constexpr double kDeg = std::numbers::pi / 180;
using K = Command::Kind;

// The simulated arm on the lockstep loop with a recorder (the console's threads, on simulated
// time).
struct Rig {
  explicit Rig(const model::ArmModel& model = test::defaultArm()) : arm(model) {
    std::string err;
    EXPECT_TRUE(cycle.connect(err)) << err;
  }
  // Runs `cycles` cycles, letting the writer thread keep up (its queue holds 2048).
  void run(long cycles) {
    while (cycles > 0) {
      const long n = std::min(cycles, 400L);
      const std::uint64_t want = recorder.rowsWritten() + static_cast<std::uint64_t>(n);
      loop.runLockstep(n);
      cycles -= n;
      for (int k = 0; k < 500 && recorder.recording() && recorder.rowsWritten() < want; ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  void post(K kind) { loop.post(Command::of(kind)); }
  void target(int angle, double rad) {
    Command c = Command::of(K::kSetTargets);
    targets[angle] = rad;
    for (int k = 0; k < arm.angles(); ++k) c.targets_rad[k] = targets[k];
    loop.post(c);
  }
  const model::ArmModel& arm;
  sim::SimulatedArm hw{arm};
  ControlCycle cycle{arm, hw};
  ControlLoop loop{arm, cycle, arm.controller.rate_hz};
  Recorder recorder{arm};
  std::array<double, 128> targets{};
};

Recording recordAndLoad(Rig& r, const QTemporaryDir& dir) {
  r.loop.detachSink();
  r.recorder.stop();
  EXPECT_EQ(r.recorder.dropped(), 0u);
  EXPECT_TRUE(r.recorder.error().empty()) << r.recorder.error();
  return loadRecording(dir.path().toStdString(), r.arm);
}

TEST(Recording, ExactNumbersReadBackAsTheSameDoubles) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::string s;
  for (int k = 0; k < 20000; ++k) {
    double v;
    const std::uint64_t b = bits(rng);
    std::memcpy(&v, &b, sizeof v);
    if (!std::isfinite(v)) continue;
    s.clear();
    appendExact(s, v);
    double back = 0;
    ASSERT_TRUE(parseExact(std::string_view(s).substr(1), back)) << s;
    ASSERT_EQ(std::memcmp(&v, &back, sizeof v), 0) << s;
  }
  for (double v : {0.0, -0.0, 1e-300, 0.1, 3.0 / 7.0, std::numeric_limits<double>::infinity()}) {
    s.clear();
    appendExact(s, v);
    double back = 0;
    ASSERT_TRUE(parseExact(std::string_view(s).substr(1), back)) << s;
    EXPECT_EQ(std::memcmp(&v, &back, sizeof v), 0) << s;
  }
  s.clear();
  appendExact(s, std::nan(""));
  double back = 0;
  ASSERT_TRUE(parseExact(std::string_view(s).substr(1), back));
  EXPECT_TRUE(std::isnan(back));
  EXPECT_FALSE(parseExact("1.5x", back));
  EXPECT_FALSE(parseExact("", back));
  // The parameters' JSON reads back exactly too (QJsonDocument writes the shortest form).
  model::ControllerParams p = test::defaultArm().controller;
  p.k_theta_per_s = 3.0 / 7.0;
  p.dead_zone_alpha_rad = 0.04 * kDeg;
  const QByteArray json = QJsonDocument(controllerParamsToJson(p)).toJson(QJsonDocument::Compact);
  EXPECT_TRUE(controllerParamsFromJson(QJsonDocument::fromJson(json).object(), "x", "params") == p)
      << json.toStdString();
}

TEST(Recording, ControllerStateRestoredContinuesBitForBit) {
  const model::ArmModel& arm = test::defaultArm();
  control::CableController a(arm, arm.controller), b(arm, arm.controller);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(arm.angles()),
                  motor = Eigen::VectorXd::Constant(arm.cables(), 0.01);
  Eigen::VectorXd target = q;
  target[0] = 5 * kDeg;
  a.latch(q, motor);
  for (int k = 0; k < 50; ++k) {
    a.update(0.01, q, target, motor);
    motor = a.setpoints();
    q[0] += 0.05 * kDeg;
  }
  std::vector<double> state(a.stateSize());
  a.saveState(state);
  ASSERT_TRUE(b.restoreState(state));
  for (int k = 0; k < 100; ++k) {
    a.update(0.01, q, target, motor);
    b.update(0.01, q, target, motor);
    ASSERT_EQ(
        std::memcmp(a.setpoints().data(), b.setpoints().data(), sizeof(double) * arm.cables()), 0)
        << "cycle " << k;
    motor = a.setpoints();
    q[0] += 0.03 * kDeg;
  }
  EXPECT_FALSE(b.restoreState(std::vector<double>(3, 0.0)));
  EXPECT_EQ(control::CableController::stateSize(arm), a.stateSize());
}

// The whole session on record: pretension (latch, pretension cycles, latch), start, a step, hold,
// start again, a gain change, a second step.
TEST(Replay, TheRecordedParametersReproduceEverySetpointBitForBit) {
  Rig r;
  QTemporaryDir dir;
  std::string err;
  ASSERT_TRUE(r.recorder.start(dir.path().toStdString(), QJsonObject{{"test", true}}, err)) << err;
  r.loop.setSink(&r.recorder);
  r.run(20);
  r.post(K::kPretension);
  r.post(K::kStart);
  for (int k = 0; k < 40 && r.cycle.state() != State::kRunning; ++k) r.run(50);
  ASSERT_EQ(r.cycle.state(), State::kRunning) << stateName(r.cycle.state());
  r.target(0, 6 * kDeg);
  r.run(150);
  r.post(K::kHold);
  r.run(30);
  r.post(K::kStart);
  Command gains = Command::of(K::kSetParams);
  gains.params = r.arm.controller;
  gains.params.k_theta_per_s = 4.5;
  r.loop.post(gains);
  r.target(3, -4 * kDeg);
  r.run(150);
  const Recording rec = recordAndLoad(r, dir);
  ASSERT_GT(rec.rows.size(), 350u);
  EXPECT_EQ(rec.version, kRecordingFormatVersion);
  ASSERT_TRUE(rec.has_controller);
  EXPECT_EQ(rec.params.size(), 2u) << "the start's parameters and the change";
  // Every kind of controller call is on record.
  std::string all;
  for (const RecordedCycle& row : rec.rows) all += row.calls;
  for (char c : std::string("rLTU")) EXPECT_NE(all.find(c), std::string::npos) << c;

  const ReplayResult same = replayController(rec, r.arm, {});
  EXPECT_EQ(same.first_row, 1u);
  const QJsonObject s = replaySummary(rec, r.arm, {}, same);
  EXPECT_TRUE(s["identical"].toBool()) << QJsonDocument(s).toJson().toStdString();
  EXPECT_EQ(s["max_abs_diff_mm"].toDouble(), 0.0);
  EXPECT_GT(s["replayed_rows"].toDouble(), 300);
  EXPECT_EQ(s["identical_rows"].toDouble(), s["replayed_rows"].toDouble());
  for (std::size_t k = 0; k < rec.rows.size(); ++k)
    ASSERT_EQ(std::memcmp(same.setpoint_m[k].data(), rec.rows[k].ctl_setpoint_m.data(),
                          sizeof(double) * r.arm.cables()),
              0)
        << "line " << rec.rows[k].line;

  // Another gain, another controller: other setpoints, and the summary says by how much.
  ParamOverrides other;
  std::string error;
  ASSERT_TRUE(parseGains("k_theta=8", other, error)) << error;
  const QJsonObject d = replaySummary(rec, r.arm, other, replayController(rec, r.arm, other));
  EXPECT_FALSE(d["identical"].toBool());
  EXPECT_GT(d["max_abs_diff_mm"].toDouble(), 1e-3);
  EXPECT_EQ(d["controller"].toObject()["replayed"].toObject()["k_theta_per_s"].toDouble(), 8.0);
  ParamOverrides angle_only;
  angle_only.type = model::ControllerType::kAngleOnly;
  const QJsonObject a =
      replaySummary(rec, r.arm, angle_only, replayController(rec, r.arm, angle_only));
  EXPECT_FALSE(a["identical"].toBool());
  EXPECT_GT(a["max_abs_diff_mm"].toDouble(), 1e-3);
}

TEST(Replay, ARecordingStartedMidRunReplaysFromItsSecondCycle) {
  Rig r;
  r.post(K::kLatch);
  r.post(K::kStart);
  r.loop.runLockstep(50);
  r.target(1, 5 * kDeg);
  r.loop.runLockstep(80);  // the reference is moving: the controller's state matters
  QTemporaryDir dir;
  std::string err;
  ASSERT_TRUE(r.recorder.start(dir.path().toStdString(), {}, err)) << err;
  r.loop.setSink(&r.recorder);
  r.run(200);
  const Recording rec = recordAndLoad(r, dir);
  ASSERT_EQ(rec.rows.size(), 200u);
  EXPECT_EQ(rec.state_cycle, rec.rows.front().cycle);
  const ReplayResult res = replayController(rec, r.arm, {});
  EXPECT_EQ(res.first_row, 1u);
  const QJsonObject s = replaySummary(rec, r.arm, {}, res);
  EXPECT_TRUE(s["identical"].toBool()) << QJsonDocument(s).toJson().toStdString();
  EXPECT_EQ(s["replayed_rows"].toDouble(), 199);
  // replay.csv: the recorded and the replayed setpoints side by side, no difference.
  const QString csv = dir.path() + "/replay.csv";
  std::string error;
  ASSERT_TRUE(writeReplayCsv(csv.toStdString(), rec, res, error)) << error;
  QFile f(csv);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly | QIODevice::Text));
  const QStringList header = QString::fromUtf8(f.readLine()).trimmed().split(',');
  EXPECT_EQ(header.size(), 4 + 3 * r.arm.cables());
  EXPECT_EQ(header[4], "cmd_mm_1");
  EXPECT_EQ(header[5], "replay_cmd_mm_1");
  EXPECT_EQ(header[6], "diff_mm_1");
  int lines = 0;
  while (!f.atEnd()) {
    const QStringList cells = QString::fromUtf8(f.readLine()).trimmed().split(',');
    ASSERT_EQ(cells.size(), header.size());
    EXPECT_EQ(cells[4], cells[5]);
    EXPECT_EQ(cells[6].toDouble(), 0.0);
    ++lines;
  }
  EXPECT_EQ(lines, 200);
}

TEST(Replay, BadGainsAreRefusedWithTheItemAndTheReason) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"k_theta", "item 1 \"k_theta\": expected KEY=VALUE"},
      {"k_theta=3,,k_eps=1", "item 2 \"\": expected KEY=VALUE"},
      {"k_theta=abc", "item 1 \"k_theta=abc\": \"abc\" is not a finite number"},
      {"k_eps=-1", "k_eps_per_s must be >= 0"},
      {"k_theta=3,gain=2",
       "item 2 \"gain=2\": unknown key \"gain\" (known: k_theta_per_s, k_eps_per_s"},
      {"=3", "expected KEY=VALUE"},
  };
  for (const Case& c : cases) {
    ParamOverrides o;
    std::string error;
    EXPECT_FALSE(parseGains(c.text, o, error)) << c.text;
    EXPECT_NE(error.find(c.message), std::string::npos) << c.text << ": " << error;
  }
  ParamOverrides o;
  std::string error;
  ASSERT_TRUE(
      parseGains("k_theta=6, k_eps_per_s=2.5,dead_zone_deg=0.1,eps_desired_m=-0.0005", o, error))
      << error;
  model::ControllerParams p = test::defaultArm().controller;
  o.apply(p);
  EXPECT_EQ(p.k_theta_per_s, 6.0);
  EXPECT_EQ(p.k_eps_per_s, 2.5);
  EXPECT_DOUBLE_EQ(p.dead_zone_alpha_rad, 0.1 * kDeg);
  EXPECT_DOUBLE_EQ(p.dead_zone_beta_rad, 0.1 * kDeg);
  EXPECT_EQ(p.eps_desired_m, -0.0005);
}

TEST(Replay, RecordingsThatCannotBeReplayedSayWhy) {
  const model::ArmModel& arm = test::defaultArm();
  EXPECT_THROW(
      {
        try {
          loadRecording("/nonexistent/recording", arm);
        } catch (const io::InputError& e) {
          EXPECT_NE(std::string(e.what()).find("/nonexistent/recording"), std::string::npos)
              << e.what();
          EXPECT_NE(std::string(e.what()).find("no such directory"), std::string::npos) << e.what();
          throw;
        }
      },
      io::InputError);
  // A damaged row is refused with its line and column.
  Rig r;
  QTemporaryDir dir;
  std::string err;
  ASSERT_TRUE(r.recorder.start(dir.path().toStdString(), {}, err)) << err;
  r.loop.setSink(&r.recorder);
  r.run(20);
  r.loop.detachSink();
  r.recorder.stop();
  QFile f(dir.path() + "/telemetry.csv");
  ASSERT_TRUE(f.open(QIODevice::ReadWrite | QIODevice::Text));
  QByteArray all = f.readAll();
  const int third_line = all.indexOf('\n', all.indexOf('\n', all.indexOf('\n') + 1) + 1) + 1;
  all.replace(third_line, 1, "x");
  f.seek(0);
  f.write(all);
  f.close();
  try {
    loadRecording(dir.path().toStdString(), arm);
    FAIL() << "a damaged line was accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("telemetry.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line 4, column 1"), std::string::npos) << e.what();
  }
}

TEST(ReplaySource, SeekingShowsTheRowAtOrBeforeThatTime) {
  Rig r;
  QTemporaryDir dir;
  std::string err;
  ASSERT_TRUE(r.recorder.start(dir.path().toStdString(), {}, err)) << err;
  r.loop.setSink(&r.recorder);
  r.post(K::kLatch);
  r.post(K::kStart);
  r.target(0, 4 * kDeg);
  r.run(300);
  r.loop.detachSink();
  r.recorder.stop();
  ReplaySource source(r.arm);
  std::vector<double> shown, sampled;
  int restarts = 0;
  QObject::connect(&source, &ReplaySource::snapshotUpdated,
                   [&](const ArmSnapshot& s) { shown.push_back(s.t_s); });
  QObject::connect(&source, &ReplaySource::sampled,
                   [&](const ArmSnapshot& s) { sampled.push_back(s.t_s); });
  QObject::connect(&source, &ReplaySource::restarted, [&] { ++restarts; });
  std::string error;
  ASSERT_TRUE(source.open(dir.path(), error)) << error;
  EXPECT_NEAR(source.duration(), 2.99, 1e-9);
  shown.clear();
  sampled.clear();
  source.seek(1.234);
  const Recording& rec = source.recording();
  ASSERT_EQ(shown.size(), 1u);
  EXPECT_EQ(source.row(), 123u);  // 1.23 s ≤ 1.234 s < 1.24 s
  EXPECT_DOUBLE_EQ(shown.back(), rec.rows[123].t_s);
  EXPECT_EQ(sampled.size(), 124u) << "the history up to the row, for the charts";
  EXPECT_EQ(restarts, 2);
  for (int k = 0; k < r.arm.angles(); ++k)
    EXPECT_EQ(source.snapshot().angles_rad[k], rec.rows[123].ctl_angles_rad[k]);
  EXPECT_EQ(source.snapshot().state, State::kRunning);
  source.seek(99);
  EXPECT_EQ(source.row(), rec.rows.size() - 1);
  source.seek(-5);
  EXPECT_EQ(source.row(), 0u);
  // A directory that is no recording is refused, and the one open stays.
  EXPECT_FALSE(source.open("/nonexistent", error));
  EXPECT_NE(error.find("no such directory"), std::string::npos) << error;
  EXPECT_EQ(source.recording().rows.size(), rec.rows.size());
}

}  // namespace
}  // namespace cdhm::record
