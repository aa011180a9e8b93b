// `cdhm calibrate` run as a process: on the simulated arm and on recorded pairs, its table, its
// file, its exit statuses, and an arm file that uses what it wrote.

#include <gtest/gtest.h>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <cmath>
#include <random>

#include "tests/support/run_program.h"

namespace {

using Result = cdhm::test::ProgramResult;

// cdhm calibrate collects on the simulated arm: minutes on an instrumented build.
Result runCdhm(const QStringList& args) {
  cdhm::test::RunOptions options;
  options.timeout_ms = 300000;
  return cdhm::test::runProgram("cdhm", args, options);
}

QJsonObject readJson(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
  return QJsonDocument::fromJson(f.readAll()).object();
}

void writeFile(const QString& path, const QByteArray& bytes) {
  QFile f(path);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  f.write(bytes);
}

// Pairs for the 24 sensors of the shipped arm through gain 50 + s/10, offset 2000 + s; `edit`
// may change each line (joint, axis, point index, angle, counts) or drop it (return false).
QByteArray pairsCsv(const std::function<bool(int, const char*, int, double&, double&)>& edit = {}) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  QByteArray csv = "joint,axis,reference_deg,counts\n";
  for (int s = 0; s < 24; ++s)
    for (int k = 0; k < 40; ++k) {
      double a = -20.0 + 40.0 * k / 39, c = std::round(2000 + s + (50 + 0.1 * s) * a + g(rng));
      const int joint = s / 2 + 1;
      const char* axis = s % 2 ? "beta" : "alpha";
      if (edit && !edit(joint, axis, k, a, c)) continue;
      csv += QByteArray::number(joint) + "," + axis + "," + QByteArray::number(a, 'g', 12) + "," +
             QByteArray::number(c, 'g', 12) + "\n";
    }
  return csv;
}

// The shipped arm file with its calibration list replaced by `calibration_file`.
QString armUsing(const QString& dir, const QString& calibration_file) {
  QJsonObject arm = readJson(QString(CDHM_RESOURCE_DIR) + "/arms/sjtu-cdhm12.json");
  QJsonObject sensors = arm["sensors"].toObject();
  sensors.remove("calibration");
  sensors["calibration_file"] = calibration_file;
  arm["sensors"] = sensors;
  const QString path = dir + "/arm.json";
  writeFile(path, QJsonDocument(arm).toJson());
  return path;
}

TEST(CdhmCalibrate, OnTheSimulatedArmThenFromItsPairs) {
  QTemporaryDir dir;
  const QString cal = dir.path() + "/cal.json", pairs = dir.path() + "/pairs.csv";
  const Result r =
      runCdhm({"calibrate", "--sim", "--seed", "3", "--sensor-error", "2,30", "--levels", "5",
               "--samples", "10", "--out", cal, "--pairs-out", pairs});
  ASSERT_EQ(r.code, 0) << r.err.toStdString() << r.out.toStdString();
  // The table: a header and a row per sensor, each usable, with the true mapping beside the fit.
  EXPECT_TRUE(r.out.contains("from the simulated arm")) << r.out.toStdString();
  EXPECT_TRUE(r.out.contains("120 poses")) << r.out.toStdString();
  EXPECT_TRUE(r.out.contains("gain c/deg")) << r.out.toStdString();
  EXPECT_TRUE(r.out.contains("true gain")) << r.out.toStdString();
  EXPECT_EQ(r.out.count("  ok\n"), 24) << r.out.toStdString();
  EXPECT_TRUE(r.out.contains("joint 1 alpha  0x41/0")) << r.out.toStdString();
  EXPECT_TRUE(r.out.contains("joint 12 beta  0x46/3")) << r.out.toStdString();
  EXPECT_TRUE(r.out.contains(("wrote " + cal).toUtf8()));
  // The file.
  const QJsonObject o = readJson(cal);
  EXPECT_EQ(o["format"].toString(), "cdhm-calibration");
  EXPECT_EQ(o["version"].toInt(), 1);
  EXPECT_EQ(o["arm"].toString(),
            readJson(QString(CDHM_RESOURCE_DIR) + "/arms/sjtu-cdhm12.json")["name"].toString());
  EXPECT_TRUE(
      o["method"].toString().contains("seed 3, sensor gain spread 2 %, offset spread 30 counts"));
  const QJsonArray sensors = o["sensors"].toArray();
  ASSERT_EQ(sensors.size(), 24);
  for (const auto& v : sensors) {
    const QJsonObject s = v.toObject();
    EXPECT_TRUE(s["usable"].toBool());
    EXPECT_LT(s["residual_rms_deg"].toDouble(), 0.03);
    EXPECT_GE(s["points_used"].toInt(), 40);
  }
  // The recorded pairs fit to the same mapping.
  const QString cal2 = dir.path() + "/cal2.json";
  const Result d = runCdhm({"calibrate", "--data", pairs, "--out", cal2});
  ASSERT_EQ(d.code, 0) << d.err.toStdString();
  EXPECT_TRUE(d.out.contains(("from " + pairs).toUtf8()));
  EXPECT_FALSE(d.out.contains("true gain"));
  const QJsonArray sensors2 = readJson(cal2)["sensors"].toArray();
  ASSERT_EQ(sensors2.size(), 24);
  for (qsizetype k = 0; k < 24; ++k) {
    EXPECT_NEAR(sensors2[k].toObject()["gain_counts_per_deg"].toDouble(),
                sensors[k].toObject()["gain_counts_per_deg"].toDouble(), 1e-6);
    EXPECT_NEAR(sensors2[k].toObject()["offset_counts"].toDouble(),
                sensors[k].toObject()["offset_counts"].toDouble(), 1e-5);
  }
  // An arm file that uses the calibration loads (here through `cdhm kinematics`).
  EXPECT_EQ(runCdhm({"kinematics", "--arm", armUsing(dir.path(), "cal2.json")}).code, 0);
}

TEST(CdhmCalibrate, ARefusedDataSetExitsWith2NamingTheSensorAndWritesNothing) {
  QTemporaryDir dir;
  const QString pairs = dir.path() + "/pairs.csv", cal = dir.path() + "/cal.json";
  // Joint 5 beta never recorded; joint 8 alpha unplugged (reads 0).
  writeFile(pairs, pairsCsv([](int joint, const char* axis, int, double&, double& c) {
              if (joint == 8 && QByteArray(axis) == "alpha") c = 0;
              return !(joint == 5 && QByteArray(axis) == "beta");
            }));
  const Result r = runCdhm({"calibrate", "--data", pairs, "--out", cal});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(
      r.err.contains((pairs + ": joint 5 beta: too few points: 0 (at least 10 needed)").toUtf8()))
      << r.err.toStdString();
  EXPECT_TRUE(r.err.contains(
      (pairs + ": joint 8 alpha: the counts do not change (all 40 points read 0)").toUtf8()))
      << r.err.toStdString();
  EXPECT_TRUE(r.err.contains("2 of 24 sensors refused")) << r.err.toStdString();
  EXPECT_TRUE(r.out.contains("joint 8 alpha  -        refused: the counts do not change"))
      << r.out.toStdString();
  EXPECT_FALSE(QFile::exists(cal));
  // NaN in the data: the line and the sensor.
  writeFile(pairs, pairsCsv([](int joint, const char* axis, int k, double& a, double&) {
              if (joint == 2 && QByteArray(axis) == "alpha" && k == 3) a = std::nan("");
              return true;
            }));
  const Result n = runCdhm({"calibrate", "--data", pairs, "--out", cal});
  EXPECT_EQ(n.code, 2);
  EXPECT_TRUE(n.err.contains(
      (pairs + ": line 85: joint 2 alpha: reference_deg must be a finite number, got \"nan\"")
          .toUtf8()))
      << n.err.toStdString();
  EXPECT_FALSE(QFile::exists(cal));
}

TEST(CdhmCalibrate, APoorSensorIsWrittenAsNotUsableExitsWith1AndTheArmRefusesIt) {
  QTemporaryDir dir;
  const QString pairs = dir.path() + "/pairs.csv", cal = dir.path() + "/cal.json";
  std::mt19937 rng(2);
  std::normal_distribution<double> g(0.0, 5.0);
  writeFile(pairs, pairsCsv([&](int joint, const char* axis, int, double&, double& c) {
              if (joint == 6 && QByteArray(axis) == "beta")
                c += std::round(g(rng));  // a noisy wiper
              return true;
            }));
  const Result r = runCdhm({"calibrate", "--data", pairs, "--out", cal});
  EXPECT_EQ(r.code, 1) << r.err.toStdString();
  EXPECT_TRUE(r.err.contains("flagged poor, recorded as not usable: joint 6 beta;"))
      << r.err.toStdString();
  EXPECT_TRUE(r.out.contains("POOR: residual RMS")) << r.out.toStdString();
  EXPECT_EQ(r.out.count("  ok\n"), 23);
  const QJsonObject s = readJson(cal)["sensors"].toArray()[11].toObject();
  EXPECT_EQ(s["joint"].toInt(), 6);
  EXPECT_FALSE(s["usable"].toBool());
  EXPECT_EQ(s["flags"].toArray().size(), 1);
  // An arm file that uses it is refused, naming the calibration file and the sensor.
  const Result k = runCdhm({"kinematics", "--arm", armUsing(dir.path(), "cal.json")});
  EXPECT_EQ(k.code, 2);
  EXPECT_TRUE(k.err.contains((cal + ": sensors[11]: joint 6 beta is flagged").toUtf8()))
      << k.err.toStdString();
  // A looser threshold makes it usable.
  EXPECT_EQ(runCdhm({"calibrate", "--data", pairs, "--out", cal, "--max-residual-deg", "0.2"}).code,
            0);
}

TEST(CdhmCalibrate, BadArgumentsExitWith2AndAMessage) {
  QTemporaryDir dir;
  const QString pairs = dir.path() + "/pairs.csv", cal = dir.path() + "/cal.json";
  writeFile(pairs, pairsCsv());
  struct Case {
    QStringList args;
    const char* message;
  };
  const Case cases[] = {
      {{"calibrate", "--out", cal}, "give one of --sim or --data PAIRS.csv"},
      {{"calibrate", "--sim", "--data", pairs, "--out", cal},
       "give one of --sim or --data PAIRS.csv"},
      {{"calibrate", "--sim"}, "missing --out CAL.json"},
      {{"calibrate", "--data", pairs, "--out", cal, "--seed", "3"}, "--seed applies to --sim only"},
      {{"calibrate", "--sim", "--out", cal, "--sensor-error", "2"},
       "--sensor-error takes GAIN_PCT,OFFSET_COUNTS"},
      {{"calibrate", "--sim", "--out", cal, "--sensor-error", "2,x"},
       "--sensor-error: entry 2 (\"x\") is not a number"},
      {{"calibrate", "--sim", "--out", cal, "--amplitude-deg", "40"},
       "--amplitude-deg takes one number in [1, 28]"},
      {{"calibrate", "--sim", "--out", cal, "--levels", "2.5"}, "--levels takes an integer"},
      {{"calibrate", "--data", dir.path() + "/absent.csv", "--out", cal},
       "absent.csv: cannot be read"},
      {{"calibrate", "--data", pairs, "--out", cal, "--arm", "/nonexistent/arm.json"},
       "/nonexistent/arm.json: cannot be read"},
  };
  for (const Case& c : cases) {
    const Result r = runCdhm(c.args);
    EXPECT_EQ(r.code, 2) << c.args.join(' ').toStdString();
    EXPECT_TRUE(r.err.contains(c.message))
        << c.args.join(' ').toStdString() << " -> " << r.err.toStdString();
    EXPECT_FALSE(QFile::exists(cal));
  }
}

}  // namespace
