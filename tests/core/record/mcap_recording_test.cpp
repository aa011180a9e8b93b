// A recording's MCAP file (mcap_recording.h) against the CSV written beside it: the same cycles,
// the same values to 1e-9 (the quantities are written to 1e-10), the controller's state and
// parameters exact; a replay from it agrees with the replay from the CSV; bad files are refused.

#include "core/record/mcap_recording.h"

#include <gtest/gtest.h>

#include <QFile>
#include <QTemporaryDir>
#include <cmath>
#include <fstream>

#include "core/io/json_reader.h"
#include "core/runtime/control_loop.h"
#include "core/record/recorder.h"
#include "core/record/replay.h"
#include "core/sim/simulated_arm.h"
#include "core/record/recording_loader.h"
#include "tests/support/test_arm.h"

namespace cdhm::record {
using namespace runtime;
namespace {

// `cycles` lockstep cycles of the simulated arm (pretension, latch, a step on joint 1) recorded
// in `dir` as CSV and MCAP.
void record(const std::string& dir, int cycles, RecordingFormats formats = {}) {
  const model::ArmModel& arm = test::defaultArm();
  sim::SimulatedArm hw{arm};
  ControlCycle cycle{arm, hw};
  ControlLoop loop{arm, cycle, arm.controller.rate_hz};
  Recorder recorder{arm};
  std::string err;
  ASSERT_TRUE(cycle.connect(err)) << err;
  ASSERT_TRUE(recorder.start(dir, QJsonObject{{"test", true}}, err, nullptr, formats)) << err;
  loop.setSink(&recorder);
  loop.post(Command::of(Command::Kind::kPretension));
  loop.runLockstep(cycles / 3);
  loop.post(Command::of(Command::Kind::kLatch));
  loop.post(Command::of(Command::Kind::kStart));
  Command step = Command::of(Command::Kind::kSetTargets);
  step.targets_rad[0] = 0.1;
  loop.post(step);
  recorder.event("a step on joint 1");
  loop.runLockstep(cycles - cycles / 3);
  loop.detachSink();
  recorder.stop();
  ASSERT_EQ(recorder.rowsWritten(), static_cast<std::uint64_t>(cycles));
}

void expectNear(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tol, const char* what,
                std::uint64_t cycle) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    if (std::isnan(a[k]) || std::isnan(b[k])) {
      ASSERT_EQ(std::isnan(a[k]), std::isnan(b[k])) << what << "[" << k << "] at cycle " << cycle;
      continue;
    }
    ASSERT_NEAR(a[k], b[k], tol) << what << "[" << k << "] at cycle " << cycle;
  }
}

TEST(McapRecording, ItHoldsTheCyclesOfTheCsvBesideItToWithin1e9) {
  QTemporaryDir dir;
  const std::string d = dir.path().toStdString();
  record(d, 600);
  const model::ArmModel& arm = test::defaultArm();
  const Recording csv = loadRecording(d, arm);
  const Recording mcap = loadMcapRecording(d + "/" + kMcapFileName, arm);
  ASSERT_EQ(csv.rows.size(), 600u);
  ASSERT_EQ(mcap.rows.size(), csv.rows.size());
  EXPECT_EQ(mcap.header.value("arm_file"), csv.header.value("arm_file"));
  EXPECT_EQ(mcap.rate_hz, csv.rate_hz);
  bool saw_pretension = false, saw_running = false;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const RecordedCycle &a = csv.rows[k], &b = mcap.rows[k];
    ASSERT_EQ(a.cycle, b.cycle);
    ASSERT_NEAR(a.t_s, b.t_s,
                5e-7 + 1e-12);  // the CSV prints the time to 1 µs (%.6f); MCAP has it exact
    ASSERT_EQ(a.state, b.state);
    ASSERT_EQ(a.calls, b.calls);
    ASSERT_EQ(a.roles, b.roles);
    saw_pretension |= a.state == State::kPretensioning;
    saw_running |= a.state == State::kRunning;
    // The exact columns of the CSV (ctl_*) and the printed ones (10 significant digits).
    expectNear(a.ctl_angles_rad, b.ctl_angles_rad, 1e-9, "measured rad", a.cycle);
    expectNear(a.ctl_desired_rad, b.ctl_desired_rad, 1e-9, "controller desired rad", a.cycle);
    expectNear(a.desired_rad, b.desired_rad, 1e-9, "desired rad", a.cycle);
    expectNear(a.ctl_motor_m, b.ctl_motor_m, 1e-9, "motor abs m", a.cycle);
    expectNear(a.ctl_setpoint_m, b.ctl_setpoint_m, 1e-9, "setpoint m", a.cycle);
    expectNear(a.ctl_tension_N, b.ctl_tension_N, 1e-9, "pretension tension N", a.cycle);
    expectNear(a.cmd_mm / 1000, b.cmd_mm / 1000, 1e-9, "command m", a.cycle);
    expectNear(a.motor_m, b.motor_m, 1e-9, "motor m", a.cycle);
    expectNear(a.eps_m, b.eps_m, 1e-9, "eps m", a.cycle);
    // The CSV prints tension with 10 significant digits: of ~100 N, to 1e-7 N.
    expectNear(a.tension_N, b.tension_N, 2e-7, "tension N", a.cycle);
    ASSERT_NEAR(a.feed_m, b.feed_m, 1e-9);
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(a.tip_m[i], b.tip_m[i], 1e-9);
  }
  EXPECT_TRUE(saw_pretension && saw_running);
  // The controller's side: exact.
  ASSERT_TRUE(mcap.has_controller);
  EXPECT_EQ(mcap.state_cycle, csv.state_cycle);
  EXPECT_EQ(mcap.state, csv.state);
  ASSERT_EQ(mcap.params.size(), csv.params.size());
  for (std::size_t k = 0; k < csv.params.size(); ++k) {
    EXPECT_EQ(mcap.params[k].cycle, csv.params[k].cycle);
    EXPECT_TRUE(mcap.params[k].params == csv.params[k].params);
  }
  // The file's other topics.
  const io::mcap::File f = io::mcap::readFile(d + "/" + kMcapFileName);
  ASSERT_TRUE(f.complete);
  for (const char* t : {"/arm/scene", "/arm/events", "/robot_description", "/arm/controller_state"})
    EXPECT_NE(f.channel(t), nullptr) << t;
  std::size_t scenes = 0, events = 0;
  for (const io::mcap::Message& m : f.messages) {
    scenes += m.channel_id == f.channel("/arm/scene")->id;
    if (m.channel_id == f.channel("/arm/events")->id) {
      ++events;
      EXPECT_NE(m.data.find("a step on joint 1"), std::string::npos) << m.data;
    }
  }
  // 6 s of cycles at 100 Hz: the scene at kSceneHz (the first cycle's, then every 1/kSceneHz).
  EXPECT_EQ(scenes, static_cast<std::size_t>(std::floor(599 * 0.01 * kSceneHz + 1e-6)) + 1);
  EXPECT_EQ(events, 1u);
  ASSERT_EQ(f.attachments.size(), 1u);
  EXPECT_EQ(f.attachments[0].name, "arm.json");
}

TEST(McapRecording, AReplayFromItAgreesWithTheReplayFromTheCsv) {
  QTemporaryDir dir;
  const std::string d = dir.path().toStdString();
  record(d, 400);
  const model::ArmModel& arm = test::defaultArm();
  const ReplayResult a = replayController(loadRecording(d, arm), arm, {});
  const ReplayResult b = replayController(loadMcapRecording(d + "/" + kMcapFileName, arm), arm, {});
  ASSERT_EQ(a.setpoint_m.size(), b.setpoint_m.size());
  ASSERT_EQ(a.first_row, b.first_row);
  for (std::size_t k = a.first_row; k < a.setpoint_m.size(); ++k)
    expectNear(a.setpoint_m[k], b.setpoint_m[k], 1e-8, "replayed setpoint m", k);
}

TEST(McapRecording, WithoutTheCsvTheDirectoryIsReadFromTheMcapFile) {
  QTemporaryDir dir;
  const std::string d = dir.path().toStdString();
  record(d, 200, {.csv = false, .mcap = true});
  EXPECT_FALSE(QFile::exists(dir.filePath("telemetry.csv")));
  const Recording rec = loadRecording(d, test::defaultArm());
  EXPECT_EQ(rec.rows.size(), 200u);
  EXPECT_TRUE(rec.has_controller);
}

TEST(McapRecording, BadFilesAreRefusedNamingTheFileAndWhatIsWrong) {
  QTemporaryDir dir;
  const std::string d = dir.path().toStdString();
  const model::ArmModel& arm = test::defaultArm();
  // Another program's MCAP file: valid, but no recording.
  const std::string other = d + "/other.mcap";
  {
    io::mcap::Writer w;
    ASSERT_TRUE(w.open(other, {}));
    w.write(w.addChannel(0, "/x", "json"), 1, 1, "{}");
    ASSERT_TRUE(w.close());
  }
  try {
    loadMcapRecording(other, arm);
    ADD_FAILURE();
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), other);
    EXPECT_NE(std::string(e.what()).find("cdhm.recording"), std::string::npos) << e.what();
  }
  // A recording whose message was changed: its byte is named.
  record(d + "/r", 120);
  const std::string path = d + "/r/" + kMcapFileName;
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  bytes[bytes.size() / 2] ^= 0x20;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  try {
    loadMcapRecording(path, arm);
    ADD_FAILURE();
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.field().find("byte "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cdhm::record
