// Recording: what the loop queues reaches the CSV; write errors stop the recording, never the
// loop; a killed recorder leaves files that parse up to the last flush.

#include "core/record/recorder.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <chrono>
#include <thread>

#include "core/runtime/control_loop.h"
#include "core/sim/simulated_arm.h"
#include "core/record/telemetry.h"
#include "tests/support/test_arm.h"

namespace cdhm::record {
using namespace runtime;
namespace {

struct Rig {
  const model::ArmModel& arm = test::defaultArm();
  sim::SimulatedArm hw{arm};
  ControlCycle cycle{arm, hw};
  ControlLoop loop{arm, cycle, arm.controller.rate_hz};
  Recorder recorder{arm};
  Rig() {
    std::string err;
    EXPECT_TRUE(cycle.connect(err));
    loop.post(Command::of(Command::Kind::kLatch));
    loop.post(Command::of(Command::Kind::kStart));
  }
};

TEST(Recorder, EveryCycleReachesTheCsv) {
  Rig r;
  QTemporaryDir dir;
  std::string err;
  ASSERT_TRUE(r.recorder.start(dir.path().toStdString(), QJsonObject{{"test", true}}, err)) << err;
  r.loop.setSink(&r.recorder);
  r.loop.runLockstep(300);
  r.loop.detachSink();
  r.recorder.stop();
  EXPECT_EQ(r.recorder.rowsWritten(), 300u);
  EXPECT_EQ(r.recorder.dropped(), 0u);
  const auto rows = readTelemetryCsv((dir.path() + "/telemetry.csv").toStdString(), r.arm);
  ASSERT_EQ(rows.size(), 300u);
  EXPECT_NEAR(rows[299].t_s, 299 * r.loop.period(), 1e-6);
  // The last row is the last snapshot.
  r.loop.updateSnapshot();
  const ArmSnapshot& s = r.loop.snapshot();
  for (int j = 0; j < r.arm.cables(); ++j) EXPECT_NEAR(rows.back().eps_mm[j], s.eps_m[j] * 1000, 1e-6);
  QFile header(dir.path() + "/header.json");
  ASSERT_TRUE(header.open(QIODevice::ReadOnly));
  EXPECT_TRUE(header.readAll().contains("\"format\": \"cdhm-recording\""));
}

TEST(Recorder, AnUnwritableDirectoryIsRefusedWithItsName) {
  Recorder rec(test::defaultArm());
  std::string err;
  EXPECT_FALSE(rec.start("/proc/no-such/recording", {}, err));
  EXPECT_NE(err.find("/proc/no-such/recording"), std::string::npos) << err;
  EXPECT_FALSE(rec.recording());
  EXPECT_FALSE(rec.push(CycleRecord{}));
}

TEST(Recorder, ADiskFullStopsTheRecordingNotTheLoop) {
  Rig r;
  QTemporaryDir dir;
  // telemetry.csv on /dev/full: every write fails with ENOSPC, as on a full disk.
  ASSERT_EQ(::symlink("/dev/full", (dir.path() + "/telemetry.csv").toLocal8Bit().constData()), 0);
  std::string err;
  if (!r.recorder.start(dir.path().toStdString(), {}, err)) {
    // Refused at the header write already: also an error with the file named, and no stall.
    EXPECT_NE(err.find("telemetry"), std::string::npos) << err;
    return;
  }
  r.loop.setSink(&r.recorder);
  for (int k = 0; k < 50 && r.recorder.recording(); ++k) {
    r.loop.runLockstep(20);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_FALSE(r.recorder.recording());
  EXPECT_NE(r.recorder.error().find("recording stopped"), std::string::npos) << r.recorder.error();
  // The loop goes on cycling and publishing.
  const std::uint64_t before = r.loop.snapshot().sequence;
  r.loop.runLockstep(10);
  r.loop.updateSnapshot();
  EXPECT_GE(r.loop.snapshot().sequence, before + 10);
  r.loop.detachSink();
}

TEST(Recorder, AKilledRecordingParsesUpToTheLastFlush) {
  QTemporaryDir dir;
  QProcess p;
  p.start(QString(CDHM_BIN_DIR) + "/cdhm", {"record", "--out", dir.path(), "--seconds", "60"});
  ASSERT_TRUE(p.waitForStarted());
  // Killed once more than 60 rows are on disk (about a second of recording: several 100 ms
  // flushes), however long a loaded or instrumented machine takes to get there.
  const QString telemetry = dir.path() + "/telemetry.csv";
  auto lines_on_disk = [&] {
    QFile f(telemetry);
    return f.open(QIODevice::ReadOnly) ? f.readAll().count('\n') : 0;
  };
  for (int k = 0; k < 1200 && lines_on_disk() <= 61 && p.state() == QProcess::Running; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(p.state(), QProcess::Running) << p.readAllStandardError().toStdString();
  ASSERT_GT(lines_on_disk(), 61) << "60 s without 60 rows on disk";
  ::kill(static_cast<pid_t>(p.processId()), SIGKILL);
  ASSERT_TRUE(p.waitForFinished());
  EXPECT_EQ(p.exitStatus(), QProcess::CrashExit);
  // Every complete line parses; a partial last line (the write that was cut) is the only loss.
  QFile f(telemetry);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  QByteArray all = f.readAll();
  const int last_newline = all.lastIndexOf('\n');
  ASSERT_GT(last_newline, 0);
  all.truncate(last_newline + 1);
  QFile cut(dir.path() + "/complete.csv");
  ASSERT_TRUE(cut.open(QIODevice::WriteOnly));
  cut.write(all);
  cut.close();
  const auto rows = readTelemetryCsv((dir.path() + "/complete.csv").toStdString(), test::defaultArm());
  // The header line and at least 60 rows were on disk before the kill.
  EXPECT_GE(rows.size(), 60u);
  for (size_t k = 1; k < rows.size(); ++k) ASSERT_GT(rows[k].t_s, rows[k - 1].t_s);
}

}  // namespace
}  // namespace cdhm::record
