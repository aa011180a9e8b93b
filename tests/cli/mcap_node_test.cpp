// The project's MCAP recordings read by an independent reader from the npm registry: @mcap/core
// (its indexed and its stream reader) under Node, tests/node/check_mcap_recording.mjs. The npm
// packages are installed by scripts/setup.sh (npm ci in tests/node).

#include <gtest/gtest.h>
#include <signal.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QThread>
#include <cmath>

#include "core/io/arm_file.h"
#include "core/io/mcap.h"
#include "core/record/mcap_recording.h"
#include "core/record/recording.h"
#include "core/record/telemetry.h"
#include "core/record/recording_loader.h"
#include "tests/support/run_program.h"

namespace {

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

const QString kNodeDir = QStringLiteral(CDHM_SOURCE_DIR "/tests/node");

// Runs the checker on `dir`; its one line of JSON.
QJsonObject check(const QString& dir, bool cut) {
  if (!QFileInfo::exists(kNodeDir + "/node_modules/@mcap/core")) {
    ADD_FAILURE() << "tests/node/node_modules has no @mcap/core: run scripts/setup.sh (npm ci "
                     "--prefix tests/node)";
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
  const cdhm::test::ProgramResult r =
      cdhm::test::runProgram("cdhm", {"record", "--out", dir.path(), "--cycles", "300"});
  ASSERT_EQ(r.code, 0) << r.describe();
  const QJsonObject header = cdhm::record::readRecordingHeader(dir.path().toStdString());
  const QJsonObject report = check(dir.path(), false);
  ASSERT_FALSE(report.isEmpty());
  const int cycles = report["cycles"].toInt();
  EXPECT_GE(cycles, 300);
  EXPECT_EQ(cycles, header["rows"].toInt());
  EXPECT_EQ(report["compared"].toInt(),
            4 * cycles);                   // joints, cables, tip, state: each against its row
  EXPECT_GE(report["chunks"].toInt(), 6);  // ≥ 3 s at a chunk every 0.5 s
  EXPECT_TRUE(report["footer"].toBool() && report["done"].toBool());
  EXPECT_GE(report["window_joints"].toInt(), 9);  // 100 ms at 100 Hz, found through the index
  EXPECT_TRUE(report["metadata"].toArray().contains("cdhm.recording"));
  EXPECT_TRUE(report["attachments"].toArray().contains("arm.json"));
  EXPECT_EQ(report["counts"].toObject()["/robot_description"].toInt(), 1);
  // The observer's /arm/estimate from its latch on (after the pretension), each checked against
  // the cycle's row by the reader (sizes, tensions ≥ 0, the tip within 5 mm of the measured one).
  EXPECT_GT(report["estimates"].toInt(), 0) << QJsonDocument(report).toJson().toStdString();
  EXPECT_EQ(report["estimates"].toInt(), report["counts"].toObject()["/arm/estimate"].toInt());
  // /arm/state carries the loop's timing (cdhm record paces it at the arm file's 100 Hz).
  EXPECT_GT(report["loop"].toObject()["achieved_rate_hz"].toDouble(), 50) << QJsonDocument(report).toJson().toStdString();
}

TEST(McapNode, AFileCutBySigkillYieldsEveryCompleteChunkUpToTheLastFlush) {
  QTemporaryDir dir;
  QProcess rec;
  rec.start(cdhm::test::programPath("cdhm"), {"record", "--out", dir.path(), "--seconds", "60"});
  ASSERT_TRUE(rec.waitForStarted());
  // Until the file holds a few chunks (a chunk every 0.5 s of control time), then kill -9.
  const QString path = dir.filePath(cdhm::record::kMcapFileName);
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
  const cdhm::record::Recording r = cdhm::record::loadMcapRecording(path.toStdString(), arm);
  EXPECT_EQ(static_cast<int>(r.rows.size()), cycles);
}

// An older recording (CSV only) converted: the independent reader finds it as the recorder's own.
TEST(McapNode, ACsvRecordingConvertedReadsAsTheCsv) {
  QTemporaryDir dir;
  const cdhm::test::ProgramResult r = cdhm::test::runProgram(
      "cdhm", {"record", "--out", dir.path(), "--cycles", "200", "--formats", "csv"});
  ASSERT_EQ(r.code, 0) << r.describe();
  ASSERT_FALSE(QFileInfo::exists(dir.filePath(cdhm::record::kMcapFileName)));
  const cdhm::test::ProgramResult c = cdhm::test::runProgram(
      "cdhm", {"convert", dir.path(), "--mcap", dir.filePath(cdhm::record::kMcapFileName)});
  ASSERT_EQ(c.code, 0) << c.describe();
  const QJsonObject report = check(dir.path(), false);
  ASSERT_FALSE(report.isEmpty());
  EXPECT_EQ(report["cycles"].toInt(),
            cdhm::record::readRecordingHeader(dir.path().toStdString())["rows"].toInt());
  EXPECT_EQ(report["compared"].toInt(), 4 * report["cycles"].toInt());
  // events.log's lines became /arm/events.
  EXPECT_EQ(report["counts"].toObject()["/arm/events"].toInt(),
            QString(readAll(dir.filePath("events.log"))).count('\n'));
}

// `cdhm run --mcap`: the run's cycles, as its telemetry.csv has them; a lockstep run's file is the
// same byte for byte for a seed (log times from 0).
TEST(McapNode, ARunsMcapFileHoldsItsTelemetryAndIsTheSameForASeed) {
  QTemporaryDir dir;
  const QString exp = CDHM_RESOURCE_DIR "/experiments/single-joint-alpha-step.json";
  for (const char* n : {"a", "b"}) {
    const cdhm::test::ProgramResult r = cdhm::test::runProgram(
        "cdhm",
        {"run", exp, "--out", dir.filePath(n), "--mcap", dir.filePath(QString(n) + "/run.mcap")});
    ASSERT_EQ(r.code, 0) << r.describe();
  }
  EXPECT_EQ(readAll(dir.filePath("a/run.mcap")), readAll(dir.filePath("b/run.mcap")));
  const cdhm::model::ArmModel arm = cdhm::io::loadArmFile(cdhm::io::defaultArmFilePath());
  const cdhm::record::Recording rec =
      cdhm::record::loadRecording(dir.filePath("a/run.mcap").toStdString(), arm);
  const auto rows =
      cdhm::record::readTelemetryCsv(dir.filePath("a/telemetry.csv").toStdString(), arm);
  ASSERT_EQ(rec.rows.size(), rows.size());
  ASSERT_GT(rows.size(), 100u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    // To 1e-9 in SI units (rad, m), or the CSV's own 10 significant digits of degrees and mm.
    for (int q = 0; q < arm.angles(); ++q)
      ASSERT_NEAR(rec.rows[k].angles_rad[q], rows[k].angle_deg[q] * M_PI / 180,
                  1e-9 + 1e-9 * std::abs(rows[k].angle_deg[q]));
    for (int j = 0; j < arm.cables(); ++j)
      ASSERT_NEAR(rec.rows[k].eps_m[j] * 1000, rows[k].eps_mm[j],
                  1e-6 + 1e-9 * std::abs(rows[k].eps_mm[j]));
  }
  EXPECT_TRUE(rec.has_controller);
  // cdhm-plot decodes its messages: the step of joint 1 plotted from /arm/joints.
  const cdhm::test::ProgramResult p = cdhm::test::runProgram(
      "cdhm-plot", {dir.filePath("a/run.mcap"), "--topic", "/arm/joints", "--columns",
                    "desired_rad[0],measured_rad[0]", "--out", dir.filePath("plot.png")});
  ASSERT_EQ(p.code, 0) << p.describe();
  EXPECT_TRUE(readAll(dir.filePath("plot.png")).startsWith("\x89PNG"));
}

}  // namespace
