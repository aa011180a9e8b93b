// The project's MCAP recordings read by an independent reader from the npm registry: @mcap/core
// (its indexed and its stream reader) under Node, tests/node/check_mcap_recording.mjs. The npm
// packages are installed by scripts/setup.sh (npm ci in tests/node).

#include <gtest/gtest.h>
#include <signal.h>

#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QThread>

#include "core/io/arm_file.h"
#include "core/io/mcap.h"
#include "core/runtime/mcap_recording.h"
#include "core/runtime/recording.h"
#include "tests/support/run_program.h"

namespace {

const QString kNodeDir = QStringLiteral(CDHM_SOURCE_DIR "/tests/node");

// Runs the checker on `dir`; its one line of JSON.
QJsonObject check(const QString& dir, bool cut) {
  if (!QFileInfo::exists(kNodeDir + "/node_modules/@mcap/core")) {
    ADD_FAILURE() << "tests/node/node_modules has no @mcap/core: run scripts/setup.sh (npm ci --prefix tests/node)";
    return {};
  }
  QProcess node;
  QStringList args{kNodeDir + "/check_mcap_recording.mjs", dir};
  if (cut) args << "--cut";
  node.start("node", args);
  if (!node.waitForFinished(120000)) node.kill();
  const QByteArray out = node.readAllStandardOutput(), err = node.readAllStandardError();
  EXPECT_EQ(node.exitCode(), 0) << err.toStdString() << out.toStdString();
  return QJsonDocument::fromJson(out).object();
}

TEST(McapNode, TheIndexedAndTheStreamReaderReadARecordingAsTheCsvBesideIt) {
  QTemporaryDir dir;
  const cdhm::test::ProgramResult r = cdhm::test::runProgram("cdhm", {"record", "--out", dir.path(), "--cycles", "300"});
  ASSERT_EQ(r.code, 0) << r.describe();
  const QJsonObject header = cdhm::runtime::readRecordingHeader(dir.path().toStdString());
  const QJsonObject report = check(dir.path(), false);
  ASSERT_FALSE(report.isEmpty());
  const int cycles = report["cycles"].toInt();
  EXPECT_GE(cycles, 300);
  EXPECT_EQ(cycles, header["rows"].toInt());
  EXPECT_EQ(report["compared"].toInt(), 4 * cycles);  // joints, cables, tip, state: each against its row
  EXPECT_GE(report["chunks"].toInt(), 6);             // ≥ 3 s at a chunk every 0.5 s
  EXPECT_TRUE(report["footer"].toBool() && report["done"].toBool());
  EXPECT_GE(report["window_joints"].toInt(), 9);  // 100 ms at 100 Hz, found through the index
  EXPECT_TRUE(report["metadata"].toArray().contains("cdhm.recording"));
  EXPECT_TRUE(report["attachments"].toArray().contains("arm.json"));
  EXPECT_EQ(report["counts"].toObject()["/robot_description"].toInt(), 1);
}

TEST(McapNode, AFileCutBySigkillYieldsEveryCompleteChunkUpToTheLastFlush) {
  QTemporaryDir dir;
  QProcess rec;
  rec.start(cdhm::test::programPath("cdhm"), {"record", "--out", dir.path(), "--seconds", "60"});
  ASSERT_TRUE(rec.waitForStarted());
  // Until the file holds a few chunks (a chunk every 0.5 s of control time), then kill -9.
  const QString path = dir.filePath(cdhm::runtime::kMcapFileName);
  for (int k = 0; k < 400; ++k) {
    QThread::msleep(50);
    if (QFileInfo(path).size() > 150000) break;
  }
  ASSERT_GT(QFileInfo(path).size(), 150000) << "the recording did not grow";
  ::kill(static_cast<pid_t>(rec.processId()), SIGKILL);
  rec.waitForFinished();
  ASSERT_EQ(rec.exitStatus(), QProcess::CrashExit);
  const QJsonObject report = check(dir.path(), true);
  ASSERT_FALSE(report.isEmpty());
  const int cycles = report["cycles"].toInt();
  EXPECT_GE(cycles, 100);
  EXPECT_FALSE(report["footer"].toBool());
  EXPECT_LE(report["beyond_csv"].toInt(), 30) << "the CSV is flushed every 100 ms";
  // Ours reads the same cycles, and says the file was cut.
  const cdhm::model::ArmModel arm = cdhm::io::loadArmFile(cdhm::io::defaultArmFilePath());
  const cdhm::io::mcap::File f = cdhm::io::mcap::readFile(path.toStdString());
  EXPECT_FALSE(f.complete);
  EXPECT_NE(f.cut.find("cut short"), std::string::npos) << f.cut;
  EXPECT_EQ(f.chunks, static_cast<std::uint32_t>(report["chunks"].toInt()));
  const cdhm::runtime::Recording r = cdhm::runtime::loadMcapRecording(path.toStdString(), arm);
  EXPECT_EQ(static_cast<int>(r.rows.size()), cycles);
}

}  // namespace
