// Runs the real `cdhm` binary and checks its output contract (docs/cli.md) and exit statuses.

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>

#include "tests/support/run_program.h"

namespace {

using Result = cdhm::test::ProgramResult;
using cdhm::test::runProgram;

Result runCdhm(const QStringList& args) { return runProgram("cdhm", args); }

TEST(CdhmKinematics, PrintsTheContractObject) {
  const Result r = runCdhm({"kinematics", "--angles-deg", "10,0,0,5", "--feed-m", "0.1"});
  ASSERT_EQ(r.code, 0) << r.err.toStdString();
  const QJsonObject o = QJsonDocument::fromJson(r.out).object();
  ASSERT_EQ(o["cable_path_m"].toArray().size(), 36);
  ASSERT_EQ(o["tip_m"].toArray().size(), 3);
  ASSERT_EQ(o["joint_centers_m"].toArray().size(), 12);
  // Joint 1's first centre is on the feed axis: f_b + base tube + h.
  EXPECT_NEAR(o["joint_centers_m"].toArray()[0].toArray()[0].toDouble(), 0.1 + 0.2 + 0.015, 1e-12);
  // α1 = 10° yaws the tip toward +y.
  EXPECT_GT(o["tip_m"].toArray()[1].toDouble(), 0.2);
}

TEST(CdhmKinematics, ZeroAnglesByDefault) {
  const Result r = runCdhm({"kinematics"});
  ASSERT_EQ(r.code, 0) << r.err.toStdString();
  const QJsonObject o = QJsonDocument::fromJson(r.out).object();
  EXPECT_NEAR(o["tip_m"].toArray()[0].toDouble(), 0.2 + 1.8, 1e-12);
  EXPECT_NEAR(o["cable_path_m"].toArray()[0].toDouble(), 0.03, 1e-12);
}

TEST(CdhmKinematics, BadArgumentsExitWith2AndAMessage) {
  struct Case {
    QStringList args;
    const char* message;
  };
  const Case cases[] = {
      {{"kinematics", "--angles-deg", "10,x"}, "--angles-deg: entry 2 (\"x\") is not a number"},
      {{"kinematics", "--angles-deg", "40"}, "beyond the joint limit"},
      {{"kinematics", "--angles-deg", QString("1,").repeated(25) + "1"}, "26 angles given, the arm has 24"},
      {{"kinematics", "--feed-m", "3"}, "outside the feed travel"},
      {{"kinematics", "--bogus"}, "Unknown option 'bogus'"},
      {{"kinematics", "--arm", "/nonexistent/arm.json"}, "/nonexistent/arm.json: cannot be read"},
      {{"kinematics", "extra"}, "unexpected argument \"extra\""},
      {{"frobnicate"}, "unknown command \"frobnicate\""},
      {{}, "usage: cdhm"},
  };
  for (const Case& c : cases) {
    const Result r = runCdhm(c.args);
    EXPECT_EQ(r.code, 2) << c.args.join(' ').toStdString();
    EXPECT_TRUE(r.err.contains(c.message)) << c.args.join(' ').toStdString() << " -> " << r.err.toStdString();
    EXPECT_TRUE(r.out.isEmpty());
  }
}

TEST(CdhmKinematics, BadArmFileNamesTheField) {
  QTemporaryDir dir;
  QFile src(QString(CDHM_RESOURCE_DIR) + "/arms/sjtu-cdhm12.json");
  ASSERT_TRUE(src.open(QIODevice::ReadOnly));
  QJsonObject o = QJsonDocument::fromJson(src.readAll()).object();
  QJsonObject g = o["geometry"].toObject();
  g["joints"] = 0;
  o["geometry"] = g;
  const QString path = dir.path() + "/bad.json";
  QFile f(path);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(QJsonDocument(o).toJson());
  f.close();
  const Result r = runCdhm({"kinematics", "--arm", path});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.err.contains("geometry.joints: must be an integer in [1, 64], got 0")) << r.err.toStdString();
}

}  // namespace

namespace {

TEST(CdhmRun, WritesSummaryAndTelemetry) {
  QTemporaryDir dir;
  QFile e(dir.path() + "/e.json");
  ASSERT_TRUE(e.open(QIODevice::WriteOnly));
  e.write(R"({"name": "cli", "duration_s": 0.5, "targets": [{"t_s": 0.1, "joint": 1, "alpha_deg": 1}]})");
  e.close();
  const Result r = runCdhm({"run", e.fileName(), "--out", dir.path() + "/out"});
  ASSERT_EQ(r.code, 0) << r.err.toStdString();
  const QJsonObject s = QJsonDocument::fromJson(r.out).object();
  EXPECT_EQ(s["name"].toString(), "cli");
  EXPECT_EQ(s["controller"].toString(), "puller-follower-ff");
  EXPECT_EQ(s["cables"].toArray().size(), 36);
  EXPECT_EQ(s["loop"].toObject()["cycles"].toInt(), 51);
  EXPECT_TRUE(QFile::exists(dir.path() + "/out/summary.json"));
  QFile csv(dir.path() + "/out/telemetry.csv");
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  EXPECT_EQ(csv.readAll().count('\n'), 52);  // header + one row per cycle
}

TEST(CdhmRun, BadExperimentExitsWith2NamingFileAndField) {
  QTemporaryDir dir;
  QFile e(dir.path() + "/bad.json");
  ASSERT_TRUE(e.open(QIODevice::WriteOnly));
  e.write(R"({"name": "x", "duration_s": 5, "targets": [{"t_s": 1, "joint": 13, "alpha_deg": 5}]})");
  e.close();
  const Result r = runCdhm({"run", e.fileName(), "--out", dir.path() + "/out"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.err.contains((e.fileName() + ": targets[0].joint: unknown joint 13").toUtf8())) << r.err.toStdString();
  EXPECT_FALSE(QFile::exists(dir.path() + "/out/summary.json")) << "nothing written for bad input";
  EXPECT_EQ(runCdhm({"run", e.fileName()}).code, 2);  // missing --out
  EXPECT_EQ(runCdhm({"run", "--out", dir.path()}).code, 2);  // missing file
}

}  // namespace

namespace {

TEST(CdhmSimCheck, PrintsTensionsElongationsAndDroop) {
  const Result r = runCdhm({"sim-check", "--settle-s", "1"});
  ASSERT_EQ(r.code, 0) << r.err.toStdString();
  const QJsonObject o = QJsonDocument::fromJson(r.out).object();
  const QJsonArray cables = o["cables"].toArray(), joints = o["joints"].toArray();
  ASSERT_EQ(cables.size(), 36);
  ASSERT_EQ(joints.size(), 12);
  for (const auto& c : cables) {
    EXPECT_GT(c.toObject()["tension_N"].toDouble(), 0.0) << "no slack cable after pretension";
    EXPECT_LT(std::abs(c.toObject()["eps_mm"].toDouble()), 2.0);
  }
  // Gravity pulls the held arm down at joint 1 (β < 0), and nothing yaws.
  EXPECT_LT(joints[0].toObject()["beta_deg"].toDouble(), 0.0);
  EXPECT_NEAR(joints[0].toObject()["alpha_deg"].toDouble(), 0.0, 0.05);
  EXPECT_EQ(runCdhm({"sim-check", "--settle-s", "-1"}).code, 2);
}

}  // namespace

namespace {

Result runPlot(const QStringList& args) { return runProgram("cdhm-plot", args); }

TEST(CdhmPlot, RendersTelemetryColumnsToAPng) {
  QTemporaryDir dir;
  QFile e(dir.path() + "/e.json");
  ASSERT_TRUE(e.open(QIODevice::WriteOnly));
  e.write(R"({"name": "plot", "duration_s": 0.3, "targets": [{"t_s": 0.1, "joint": 1, "alpha_deg": 1}]})");
  e.close();
  ASSERT_EQ(runCdhm({"run", e.fileName(), "--out", dir.path()}).code, 0);
  const QString png = dir.path() + "/a.png";
  const Result r = runPlot({dir.path() + "/telemetry.csv", "--out", png, "--columns", "alpha_des_deg_1,alpha_deg_1",
                            "--size", "400x300"});
  ASSERT_EQ(r.code, 0) << r.err.toStdString();
  QFile f(png);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  EXPECT_TRUE(f.read(8).startsWith("\x89PNG")) << "a PNG file";
  EXPECT_GT(f.size(), 2000);
  // Bad input: exit 2 naming what is wrong.
  const Result bad = runPlot({dir.path() + "/telemetry.csv", "--out", png, "--columns", "nope"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(bad.err.contains("\"nope\" is not a column")) << bad.err.toStdString();
  EXPECT_EQ(runPlot({dir.path() + "/missing.csv", "--out", png, "--columns", "t_s"}).code, 2);
  EXPECT_EQ(runPlot({dir.path() + "/telemetry.csv", "--out", png, "--columns", "alpha_deg_1", "--size", "9x9"}).code, 2);
}

}  // namespace
