// A recording on a CAN arm (the console's Session on CanArm, cdhm-armsim over virtualcan, the
// control thread in real time): can.log has every frame in and out, in strict candump format, as
// many as the transport counted while the recording ran; it replays through can-utils' canplayer
// of this platform; and the recording's controller replays exactly.
//
// canplayer opens a PF_CAN socket before it reads a line, and this kernel has no SocketCAN (no
// AF_CAN, no vcan). So canplayer runs here with a preloaded shim (tests/support/fake_socketcan.c)
// that fakes the kernel's part only: canplayer still reads and parses every line (its sscanf and
// parse_canframe), maps can0/can1 to vcan0/vcan1 and sends each frame; the shim writes what was
// sent, and the test compares it with the log.

#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTextStream>
#include <functional>
#include <map>
#include <numbers>

#include "core/can/candump.h"
#include "core/record/recording.h"
#include "core/record/replay.h"
#include "core/session/session.h"
#include "core/record/recording_loader.h"
#include "tests/integration/armsim_process.h"
#include "tests/support/qt_wait.h"

namespace cdhm::test {
namespace {

const QRegularExpression kCandump(
    R"(^\((\d{10})\.(\d{6})\) (can0|can1) ([0-9A-F]{3})#((?:[0-9A-F]{2}){0,8})$)");

QStringList readLines(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly | QIODevice::Text)) << path.toStdString();
  QStringList lines;
  QTextStream in(&f);
  while (!in.atEnd()) lines << in.readLine();
  return lines;
}

// One recording for the suite: the console's Session on the CAN arm, running, recorded for 2.5 s
// while joint 1 steps.
class CanRecording : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s = new Shared;
    ASSERT_TRUE(s->sim.start()) << s->sim.output().toStdString();
    const io::ArmFile& f = shippedArm();
    std::string error;
    ASSERT_TRUE(can::parseBusLayout(s->sim.spec(), *f.bus_map, s->layout, error)) << error;
    auto factory = [](const model::ArmModel& arm) -> std::unique_ptr<hw::Arm> {
      can::QtCanTransport::Options t;
      t.plugin = s->layout.plugin;
      t.interfaces = s->layout.interfaces;
      can::CanArmOptions o;
      o.rate_hz = arm.controller.rate_hz;
      o.home_feed = true;
      return std::make_unique<can::CanArm>(arm, *shippedArm().bus_map, s->layout,
                                               std::make_unique<can::QtCanTransport>(t), o);
    };
    s->session = std::make_unique<session::Session>(f.model, factory);
    ASSERT_TRUE(s->session->start(error)) << error;
    s->session->post(runtime::Command::of(runtime::Command::Kind::kLatch));
    s->session->post(runtime::Command::of(runtime::Command::Kind::kStart));
    ASSERT_TRUE(
        waitFor([] { return s->session->snapshot().state == runtime::State::kRunning; }, 10));
    s->dir = s->tmp.path() + "/rec";
    ASSERT_TRUE(s->session->startRecording(s->dir.toStdString(), error)) << error;
    Eigen::VectorXd targets = Eigen::VectorXd::Zero(f.model.angles());
    targets[0] = 3 * std::numbers::pi / 180;
    s->session->setTargets(targets);
    waitFor([] { return false; }, 2.5);
    s->session->stopRecording();
    s->session->stop();
    s->recorded = true;
  }
  static void TearDownTestSuite() {
    if (s) s->session.reset();
    delete s;
    s = nullptr;
  }
  void SetUp() override {
    if (!s || !s->recorded)
      GTEST_SKIP() << "the recording on the CAN arm was not made (see the first failure)";
  }
  struct Shared {
    Armsim sim;
    can::BusLayout layout;
    std::unique_ptr<session::Session> session;
    QTemporaryDir tmp;
    QString dir;
    bool recorded = false;
  };
  static Shared* s;
};
CanRecording::Shared* CanRecording::s = nullptr;

TEST_F(CanRecording, CanLogHasEveryFrameTheTransportCountedInStrictCandump) {
  QFile hf(s->dir + "/header.json");
  ASSERT_TRUE(hf.open(QIODevice::ReadOnly));
  const QJsonObject h = QJsonDocument::fromJson(hf.readAll()).object();
  EXPECT_EQ(h["files"].toObject()["can"].toString(), "can.log")
      << "the header references the CAN log";
  const QJsonObject can = h["can"].toObject();
  const QStringList lines = readLines(s->dir + "/can.log");
  // Every line strict; as many lines as the interfaces counted frames (in and out) while the
  // recording ran, counted by the thread that writes the log.
  ASSERT_GT(lines.size(), 1000);
  EXPECT_EQ(static_cast<double>(lines.size()), can["frames"].toDouble());
  EXPECT_EQ(can["frames"].toDouble(), can["tx_frames"].toDouble() + can["rx_frames"].toDouble());
  EXPECT_FALSE(can["write_failed"].toBool());
  std::uint64_t syncs = 0, setpoints = 0, feedback = 0, boards = 0;
  long long previous_us = 0;
  for (int k = 0; k < lines.size(); ++k) {
    const QRegularExpressionMatch m = kCandump.match(lines[k]);
    ASSERT_TRUE(m.hasMatch()) << "line " << k + 1 << ": " << lines[k].toStdString();
    ASSERT_FALSE(can::checkCandumpFormat(lines[k].toStdString()).has_value())
        << lines[k].toStdString();
    const long long us = m.captured(1).toLongLong() * 1000000 + m.captured(2).toLongLong();
    EXPECT_GE(us + 2000, previous_us)
        << "line " << k + 1 << " goes back in time";  // two threads stamp
    previous_us = std::max(previous_us, us);
    const int id = m.captured(4).toInt(nullptr, 16);
    const auto bytes = m.captured(5).size() / 2;
    syncs += id == 0x080 && bytes == 0;
    setpoints += id > 0x200 && id <= 0x225 && bytes == 4;
    feedback += id > 0x180 && id <= 0x1A5 && bytes == 8;  // statusword, position, current
    boards += id >= 0x1C1 && id <= 0x1C6 && bytes == 8;
  }
  // Per recorded cycle: a SYNC on each of the two interfaces, 37 setpoints, 37 drive feedbacks, 6
  // sensor frames (the log and the rows start and stop a cycle or two apart).
  const double rows = h["rows"].toDouble();
  ASSERT_GT(rows, 100);
  EXPECT_NEAR(static_cast<double>(syncs) / 2, rows, 3);
  EXPECT_NEAR(static_cast<double>(setpoints) / 37, rows, 3);
  EXPECT_NEAR(static_cast<double>(feedback) / 37, rows, 3);
  EXPECT_NEAR(static_cast<double>(boards) / 6, rows, 3);
  std::printf("can.log: %lld frames (%.0f tx, %.0f rx) over %.0f recorded cycles\n",
              static_cast<long long>(lines.size()), can["tx_frames"].toDouble(),
              can["rx_frames"].toDouble(), rows);
}

TEST_F(CanRecording, CanLogReplaysThroughCanplayer) {
  const QString canplayer = QStandardPaths::findExecutable("canplayer");
  if (canplayer.isEmpty())
    GTEST_SKIP() << "can-utils' canplayer is not installed (scripts/setup.sh installs can-utils)";
  const QString out = s->tmp.path() + "/canplayer-sent.txt";
  QFile::remove(out);
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("LD_PRELOAD", CDHM_FAKE_SOCKETCAN);
  env.insert("CDHM_FAKE_CAN_OUT", out);
  p.setProcessEnvironment(env);
  // -t: as fast as it can (no timestamps), -g 0: no gap; the logged interfaces onto vcan0/vcan1.
  p.start(canplayer, {"-t", "-g", "0", "-I", s->dir + "/can.log", "vcan0=can0", "vcan1=can1"});
  ASSERT_TRUE(p.waitForFinished(60000));
  ASSERT_EQ(p.exitCode(), 0) << p.readAllStandardError().toStdString()
                             << p.readAllStandardOutput().toStdString();
  const QStringList log = readLines(s->dir + "/can.log"), sent = readLines(out);
  ASSERT_EQ(sent.size(), log.size()) << "canplayer sent every logged frame";
  for (int k = 0; k < log.size(); ++k) {
    const QRegularExpressionMatch m = kCandump.match(log[k]);
    ASSERT_TRUE(m.hasMatch());
    const QString expected = "v" + m.captured(3) + " " + m.captured(4) + "#" + m.captured(5);
    ASSERT_EQ(sent[k], expected) << "line " << k + 1;
  }
}

TEST_F(CanRecording, TheRecordedControllerReplaysExactly) {
  const io::ArmFile& f = shippedArm();
  const record::Recording rec = record::loadRecording(s->dir.toStdString(), f.model);
  const record::ReplayResult r = record::replayController(rec, f.model, {});
  const QJsonObject summary = record::replaySummary(rec, f.model, {}, r);
  EXPECT_TRUE(summary["identical"].toBool()) << QJsonDocument(summary).toJson().toStdString();
  std::map<std::string, int> states;  // of the cycles replayed (from the second on)
  for (std::size_t k = r.first_row; k < rec.rows.size(); ++k)
    ++states[runtime::stateName(rec.rows[k].state)];
  std::string seen;
  for (const auto& [name, count] : states) seen += name + ": " + std::to_string(count) + " ";
  // Every Running cycle is a replayed one (a loaded machine may fault the arm: fewer then).
  EXPECT_EQ(summary["replayed_rows"].toDouble(), states["Running"]) << seen;
  EXPECT_GT(summary["replayed_rows"].toDouble(), 50) << seen;
  // The tension columns are empty on CAN (no tension over the protocol).
  EXPECT_TRUE(std::isnan(rec.rows.back().tension_N[0]));
}

}  // namespace
}  // namespace cdhm::test
