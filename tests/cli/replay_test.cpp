// `cdhm replay` as a process: a recording made by `cdhm record` (the control thread in real time)
// replayed with its own parameters reproduces its setpoints exactly; other gains or another
// controller give other setpoints; bad input exits with status 2 and says what and where.

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>

#include "tests/support/run_program.h"

namespace {

using Result = cdhm::test::ProgramResult;

Result runCdhm(const QStringList& args) { return cdhm::test::runProgram("cdhm", args); }

// One recording for the whole suite: 300 cycles of `cdhm record` (a slow sine on joint 1; 3 s on
// the optimised build, longer on an instrumented one).
class CdhmReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_dir = new QTemporaryDir;
    const Result r = runCdhm({"record", "--out", s_dir->path() + "/rec", "--cycles", "300"});
    ASSERT_EQ(r.code, 0) << r.err.toStdString();
  }
  static void TearDownTestSuite() {
    delete s_dir;
    s_dir = nullptr;
  }
  static QString recording() { return s_dir->path() + "/rec"; }
  static QString out(const char* name) { return s_dir->path() + "/" + name; }
  static QTemporaryDir* s_dir;
};
QTemporaryDir* CdhmReplay::s_dir = nullptr;

QJsonObject readJson(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
  return QJsonDocument::fromJson(f.readAll()).object();
}

TEST_F(CdhmReplay, TheRecordedGainsReproduceTheRecordedSetpointsExactly) {
  const Result r = runCdhm({"replay", recording(), "--out", out("same")});
  ASSERT_EQ(r.code, 0) << r.err.toStdString();
  const QJsonObject s = readJson(out("same") + "/summary.json");
  EXPECT_EQ(QJsonDocument::fromJson(r.out).object(), s) << "the printed summary is the file's";
  EXPECT_TRUE(s["identical"].toBool()) << r.out.toStdString();
  EXPECT_EQ(s["max_abs_diff_mm"].toDouble(), 0.0);
  // At least 300 cycles recorded: all but the first replayed (its state is the replay's start).
  EXPECT_GE(s["rows"].toDouble(), 300);
  EXPECT_EQ(s["replayed_rows"].toDouble(), s["rows"].toDouble() - 1);
  EXPECT_EQ(s["identical_rows"].toDouble(), s["replayed_rows"].toDouble());
  EXPECT_EQ(s["cables"].toArray().size(), 36);
  EXPECT_TRUE(s["gaps"].toArray().isEmpty());
  EXPECT_EQ(s["controller"].toObject()["recorded"], s["controller"].toObject()["replayed"]);
  // replay.csv: a row per recorded cycle, the two setpoints of every cable and their difference.
  QFile csv(out("same") + "/replay.csv");
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly | QIODevice::Text));
  const QStringList header = QString::fromUtf8(csv.readLine()).trimmed().split(',');
  EXPECT_EQ(header.size(), 4 + 3 * 36);
  EXPECT_EQ(header.mid(0, 4), (QStringList{"t_s", "state", "calls", "replayed"}));
  EXPECT_EQ(header.last(), "diff_mm_36");
  int rows = 0;
  while (!csv.atEnd()) {
    csv.readLine();
    ++rows;
  }
  EXPECT_EQ(rows, s["rows"].toInt());
}

TEST_F(CdhmReplay, OtherGainsOrAnotherControllerGiveOtherSetpoints) {
  const Result g =
      runCdhm({"replay", recording(), "--out", out("gains"), "--gains", "k_theta=8,k_eps=1"});
  ASSERT_EQ(g.code, 0) << g.err.toStdString();
  const QJsonObject s = QJsonDocument::fromJson(g.out).object();
  EXPECT_FALSE(s["identical"].toBool());
  EXPECT_GT(s["max_abs_diff_mm"].toDouble(), 1e-4);
  EXPECT_GT(s["cables"].toArray()[0].toObject()["rms_diff_mm"].toDouble(), 0.0);
  const QJsonObject replayed = s["controller"].toObject()["replayed"].toObject();
  EXPECT_EQ(replayed["k_theta_per_s"].toDouble(), 8.0);
  EXPECT_EQ(replayed["k_eps_per_s"].toDouble(), 1.0);
  EXPECT_EQ(s["controller"].toObject()["overrides"].toObject()["k_theta_per_s"].toDouble(), 8.0);
  const Result c =
      runCdhm({"replay", recording(), "--out", out("type"), "--controller", "angle-only"});
  ASSERT_EQ(c.code, 0) << c.err.toStdString();
  const QJsonObject t = QJsonDocument::fromJson(c.out).object();
  EXPECT_FALSE(t["identical"].toBool());
  EXPECT_EQ(t["controller"].toObject()["replayed"].toObject()["type"].toString(), "angle-only");
}

TEST_F(CdhmReplay, BadInputExitsWith2AndSaysWhatAndWhere) {
  QTemporaryDir tmp;
  QDir().mkpath(tmp.path() + "/empty");
  // A recording with a damaged line.
  const QString damaged = tmp.path() + "/damaged";
  QDir().mkpath(damaged);
  for (const char* f : {"header.json", "controller.jsonl", "events.log"})
    ASSERT_TRUE(QFile::copy(recording() + "/" + f, damaged + "/" + f));
  {
    QFile in(recording() + "/telemetry.csv"), outf(damaged + "/telemetry.csv");
    ASSERT_TRUE(in.open(QIODevice::ReadOnly) && outf.open(QIODevice::WriteOnly));
    QList<QByteArray> lines = in.readAll().split('\n');
    QList<QByteArray> cells = lines[5].split(',');
    cells[3] = "oops";
    lines[5] = cells.join(',');
    outf.write(lines.join('\n'));
  }
  struct Case {
    QStringList args;
    const char* message;
  };
  const QString o = tmp.path() + "/o";
  const Case cases[] = {
      {{"replay", "--out", o}, "missing RECORDING_DIR"},
      {{"replay", recording()}, "missing --out DIR"},
      {{"replay", "/nonexistent/rec", "--out", o}, "/nonexistent/rec: no such directory"},
      {{"replay", tmp.path() + "/empty", "--out", o}, "header.json: missing"},
      {{"replay", recording(), "--out", o, "--gains", "k_theta"},
       "--gains: item 1 \"k_theta\": expected KEY=VALUE"},
      {{"replay", recording(), "--out", o, "--gains", "k_theta=3,k_eps=fast"},
       "--gains: item 2 \"k_eps=fast\": \"fast\" is not a finite number"},
      {{"replay", recording(), "--out", o, "--gains", "k_gamma=1"},
       "--gains: item 1 \"k_gamma=1\": unknown key \"k_gamma\" (known: k_theta_per_s"},
      {{"replay", recording(), "--out", o, "--controller", "pid"},
       "--controller: unknown controller \"pid\""},
      {{"replay", recording(), "--out", o, "--arm", "/nonexistent/arm.json"},
       "/nonexistent/arm.json: cannot be read"},
      {{"replay", damaged, "--out", o}, "telemetry.csv: line 6, column 4 (\"oops\"): not a number"},
      {{"replay", recording(), "extra", "--out", o}, "unexpected argument \"extra\""},
  };
  for (const Case& c : cases) {
    const Result r = runCdhm(c.args);
    EXPECT_EQ(r.code, 2) << c.args.join(' ').toStdString() << ": " << r.err.toStdString();
    EXPECT_TRUE(r.err.contains(c.message))
        << c.args.join(' ').toStdString() << ": " << r.err.toStdString();
  }
}

}  // namespace
