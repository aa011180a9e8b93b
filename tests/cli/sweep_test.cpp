// `cdhm sweep` (issue 32): a sweep of 16 runs gives the same results.csv with 1 job and with 2; an
// interrupted sweep (Ctrl-C's SIGINT, or SIGKILL) keeps every finished run whole, and the second
// call runs only what was missing; --collect writes the same file again. Bad sweep files and arguments:
// tests/cli/bad_input_test.cpp.

#include <gtest/gtest.h>

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QThread>
#include <csignal>
#include <map>

#include "tests/support/run_program.h"
#include "tests/support/sanitizers.h"

namespace {

using cdhm::test::programEnvironment;
using cdhm::test::programPath;
using cdhm::test::RunOptions;
using cdhm::test::runProgram;

// 16 runs (4 under the sanitizers) of a short step: two gains on the grid, the cables' stiffness
// and the seed sampled.
const int kRuns = static_cast<int>(cdhm::test::sanitizedCount(16, 4));

QString writeSweep(const QTemporaryDir& dir) {
  QFile e(dir.path() + "/step.json");
  EXPECT_TRUE(e.open(QIODevice::WriteOnly));
  e.write(R"({"name": "short-step", "duration_s": 1.5, "targets": [{"t_s": 0.2, "joint": 1, "alpha_deg": 5}]})");
  e.close();
  QFile s(dir.path() + "/sweep.json");
  EXPECT_TRUE(s.open(QIODevice::WriteOnly));
  s.write(QStringLiteral(R"({"format": "cdhm-sweep", "version": 1, "name": "test", "experiment": "step.json",
      "grid": {"controller.k_theta_per_s": [2, 4]},
      "sample": {"runs": %1, "seed": 5, "vary": {"arm.cables.ea_N": {"uniform": [36000, 54000]},
                                                "sim.seed": {"integers": [1, 1000]}}}})")
              .arg(kRuns / 2)
              .toUtf8());
  return dir.path() + "/sweep.json";
}

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

int finishedRuns(const QString& out) {
  int n = 0;
  for (int r = 0; r < kRuns; ++r) n += QFileInfo::exists(out + "/runs/" + QString::number(r) + "/figures.json");
  return n;
}

RunOptions longer() {
  RunOptions o;
  o.timeout_ms = 600000;
  return o;
}

TEST(Sweep, TheResultsAreTheSameWithOneJobAndWithTwo) {
  QTemporaryDir dir;
  const QString sweep = writeSweep(dir);
  const auto one = runProgram("cdhm", {"sweep", sweep, "--out", dir.path() + "/one", "--jobs", "1"}, longer());
  ASSERT_EQ(one.code, 0) << one.describe();
  const auto two = runProgram("cdhm", {"sweep", sweep, "--out", dir.path() + "/two", "--jobs", "2"}, longer());
  ASSERT_EQ(two.code, 0) << two.describe();
  const QByteArray csv = readAll(dir.path() + "/one/results.csv");
  EXPECT_EQ(csv, readAll(dir.path() + "/two/results.csv"));
  const QList<QByteArray> lines = csv.trimmed().split('\n');
  ASSERT_EQ(lines.size(), kRuns + 1) << csv.toStdString();
  EXPECT_EQ(lines[0], "run,controller.k_theta_per_s,arm.cables.ea_N,sim.seed,ok,fault,eps_worst_mm,tension_min_N,"
                      "settling_max_s,unsettled_steps,path_tip_rms_mm,path_joint_center_max_mm,observer_held_s,"
                      "eps_bar,tension_bar,settling_bar,path_bar,bars");
  // Every run finished, its gain the grid's; the seeds differ, so the figures do.
  std::map<QByteArray, int> eps;
  for (int r = 0; r < kRuns; ++r) {
    const QList<QByteArray> cells = lines[r + 1].split(',');
    ASSERT_EQ(cells.size(), 18) << lines[r + 1].toStdString();
    EXPECT_EQ(cells[0].toInt(), r);
    EXPECT_EQ(cells[1], r < kRuns / 2 ? "2" : "4");
    EXPECT_EQ(cells[4], "1") << lines[r + 1].toStdString();
    EXPECT_GT(cells[7].toDouble(), 5.0) << "tension_min_N of run " << r;
    ++eps[cells[6]];
    EXPECT_TRUE(QFileInfo::exists(dir.path() + "/one/runs/" + QString::number(r) + "/summary.json"));
    EXPECT_FALSE(QFileInfo::exists(dir.path() + "/one/runs/" + QString::number(r) + "/telemetry.csv"));
  }
  EXPECT_GT(eps.size(), static_cast<std::size_t>(kRuns / 2));
  EXPECT_NE(two.err.indexOf(QStringLiteral("%1 runs, 0 finished before, %1 to run with 2 jobs").arg(kRuns).toUtf8()), -1) << two.describe();

  // --collect writes the same bytes from the run directories; a second call runs nothing.
  QFile::remove(dir.path() + "/two/results.csv");
  const auto collected = runProgram("cdhm", {"sweep", "--collect", dir.path() + "/two"});
  ASSERT_EQ(collected.code, 0) << collected.describe();
  EXPECT_EQ(readAll(dir.path() + "/two/results.csv"), csv);
  const auto again = runProgram("cdhm", {"sweep", sweep, "--out", dir.path() + "/two"}, longer());
  ASSERT_EQ(again.code, 0) << again.describe();
  EXPECT_NE(again.err.indexOf(QStringLiteral("%1 finished before, 0 to run").arg(kRuns).toUtf8()), -1) << again.describe();
  EXPECT_EQ(readAll(dir.path() + "/two/results.csv"), csv);
}

// The shipped study (docs/robustness.md) is a sweep every run of which loads: 120 runs, its fields.
TEST(Sweep, TheShippedStudyIsChecked) {
  const auto r = runProgram("cdhm", {"sweep", QStringLiteral(CDHM_RESOURCE_DIR "/studies/robustness.json"), "--dry-run"});
  ASSERT_EQ(r.code, 0) << r.describe();
  EXPECT_NE(r.out.indexOf("120 runs of 2 experiments"), -1) << r.describe();
  EXPECT_NE(r.out.indexOf("fields: controller.type, experiment, sim.sensor_gain_spread, arm.cables.ea_N"), -1) << r.describe();
}

TEST(Sweep, AnInterruptKeepsTheFinishedRunsWholeAndTheSecondCallRunsOnlyTheOthers) {
  QTemporaryDir dir;
  const QString sweep = writeSweep(dir), out = dir.path() + "/out";
  QTemporaryDir home;
  QProcess p;
  p.setProcessEnvironment(programEnvironment(home.path()));
  p.start(programPath("cdhm"), {"sweep", sweep, "--out", out, "--jobs", "1"});
  ASSERT_TRUE(p.waitForStarted(10000));
  // Interrupted (SIGINT, as Ctrl-C sends) once a few runs are done and the next is under way.
  for (int i = 0; i < 6000 && finishedRuns(out) < 2; ++i) QThread::msleep(20);
  ASSERT_GE(finishedRuns(out), 2) << p.readAllStandardError().toStdString();
  ::kill(static_cast<pid_t>(p.processId()), SIGINT);
  ASSERT_TRUE(p.waitForFinished(60000));
  const QString err = QString::fromUtf8(p.readAllStandardError());
  EXPECT_EQ(p.exitCode(), 130) << err.toStdString();
  EXPECT_TRUE(err.contains("resume with: cdhm sweep " + sweep + " --out " + out)) << err.toStdString();
  const int before = finishedRuns(out);
  ASSERT_LT(before, kRuns) << "the sweep finished before the interrupt: nothing to resume";

  // Each finished run is whole (its figures and summary); what was under way is not a run.
  std::map<int, QByteArray> kept;
  for (int r = 0; r < kRuns; ++r) {
    const QString run = out + "/runs/" + QString::number(r);
    if (!QFileInfo::exists(run + "/figures.json")) {
      EXPECT_FALSE(QFileInfo::exists(run)) << run.toStdString();
      continue;
    }
    kept[r] = readAll(run + "/figures.json");
    EXPECT_EQ(QJsonDocument::fromJson(kept[r]).object()["run"].toInt(), r);
    EXPECT_TRUE(QFileInfo::exists(run + "/summary.json"));
  }

  const auto resumed = runProgram("cdhm", {"sweep", sweep, "--out", out, "--jobs", "2"}, longer());
  ASSERT_EQ(resumed.code, 0) << resumed.describe();
  EXPECT_NE(resumed.err.indexOf(QStringLiteral("%1 finished before, %2 to run").arg(before).arg(kRuns - before).toUtf8()), -1)
      << resumed.describe();
  for (const auto& [r, bytes] : kept) EXPECT_EQ(readAll(out + "/runs/" + QString::number(r) + "/figures.json"), bytes) << r;
  EXPECT_EQ(finishedRuns(out), kRuns);
  QDirIterator partial(out + "/runs", {"*.partial", "*.log"}, QDir::AllEntries);
  EXPECT_FALSE(partial.hasNext()) << partial.next().toStdString();

  // Killed outright (SIGKILL, the sweep and its running child: no handler runs): the finished runs
  // are still whole, and the next call runs only the others.
  const QString killed = dir.path() + "/killed";
  QProcess k;
  k.setProcessEnvironment(programEnvironment(home.path()));
  k.start(programPath("cdhm"), {"sweep", sweep, "--out", killed, "--jobs", "1"});
  ASSERT_TRUE(k.waitForStarted(10000));
  for (int i = 0; i < 6000 && finishedRuns(killed) < 1; ++i) QThread::msleep(20);
  ASSERT_GE(finishedRuns(killed), 1);
  // Its running child dies with it (PR_SET_PDEATHSIG): wait until no process runs in `killed`.
  ::kill(static_cast<pid_t>(k.processId()), SIGKILL);
  ASSERT_TRUE(k.waitForFinished(10000));
  bool gone = false;
  for (int i = 0; i < 500 && !gone; ++i) {
    QProcess pgrep;
    pgrep.start("pgrep", {"-f", "sweep .* --out " + killed + " --only"});
    ASSERT_TRUE(pgrep.waitForFinished(10000));
    gone = pgrep.exitCode() == 1;  // pgrep: 1 = nothing matched
    if (!gone) QThread::msleep(20);
  }
  ASSERT_TRUE(gone) << "a run of the killed sweep is still running";
  const int survived = finishedRuns(killed);
  ASSERT_LT(survived, kRuns);
  const auto after_kill = runProgram("cdhm", {"sweep", sweep, "--out", killed, "--jobs", "2"}, longer());
  ASSERT_EQ(after_kill.code, 0) << after_kill.describe();
  EXPECT_NE(after_kill.err.indexOf(QStringLiteral("%1 finished before, %2 to run").arg(survived).arg(kRuns - survived).toUtf8()), -1)
      << after_kill.describe();

  // The same results as a sweep never interrupted.
  const auto whole = runProgram("cdhm", {"sweep", sweep, "--out", dir.path() + "/whole", "--jobs", "2"}, longer());
  ASSERT_EQ(whole.code, 0) << whole.describe();
  EXPECT_EQ(readAll(out + "/results.csv"), readAll(dir.path() + "/whole/results.csv"));
  EXPECT_EQ(readAll(killed + "/results.csv"), readAll(dir.path() + "/whole/results.csv"));
}

}  // namespace
