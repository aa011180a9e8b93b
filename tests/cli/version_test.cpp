// Every program answers --version without a display (issue 33), with the build's version: the
// project's and the git description of the tree it was built from (core/io/build_version.h); and
// summary.json carries the same.

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>

#include "tests/support/run_program.h"

namespace {

using cdhm::test::runProgram;

// HEAD's abbreviated hash of the source tree, or empty outside a git checkout.
QString headHash() {
  QProcess git;
  git.start("git", {"-C", CDHM_SOURCE_DIR, "rev-parse", "--short=7", "HEAD"});
  if (!git.waitForFinished(10000) || git.exitCode() != 0) return {};
  return QString::fromUtf8(git.readAllStandardOutput()).trimmed();
}

TEST(Version, EveryProgramSaysItsBuildWithoutADisplay) {
  const QString head = headHash();
  // No display: a program that made its application first would abort on this one.
  cdhm::test::RunOptions no_display;
  no_display.env = {"QT_QPA_PLATFORM=xcb", "DISPLAY=:4711", "WAYLAND_DISPLAY="};
  QString first;
  for (const char* program : {"cdhm", "cdhm-console", "cdhm-armsim", "cdhm-plot"}) {
    SCOPED_TRACE(program);
    const cdhm::test::ProgramResult r = runProgram(program, {"--version"}, no_display);
    ASSERT_EQ(r.code, 0) << r.describe(QString(program) + " --version");
    const QString out = QString::fromUtf8(r.out);
    const QRegularExpressionMatch m =
        QRegularExpression(QString("^%1 (%2(?:\\+g([0-9a-f]+)(-dirty)?)?)\\n$").arg(QRegularExpression::escape(program), QRegularExpression::escape(CDHM_PROJECT_VERSION)))
            .match(out);
    ASSERT_TRUE(m.hasMatch()) << out.toStdString();
    if (!head.isEmpty()) {
      EXPECT_EQ(m.captured(2), head) << "the build is of the tree's HEAD";
    }
    if (first.isEmpty()) first = m.captured(1);
    EXPECT_EQ(m.captured(1), first) << "every program of one build says the same";
  }
  // The same in what a run writes.
  QTemporaryDir dir;
  QFile f(dir.path() + "/rest.json");
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(R"({"name": "rest", "duration_s": 0.1, "pretension": false})");
  f.close();
  const cdhm::test::ProgramResult run = runProgram("cdhm", {"run", dir.path() + "/rest.json", "--out", dir.path() + "/out"});
  ASSERT_EQ(run.code, 0) << run.describe("cdhm run");
  QFile s(dir.path() + "/out/summary.json");
  ASSERT_TRUE(s.open(QIODevice::ReadOnly));
  EXPECT_EQ(QJsonDocument::fromJson(s.readAll()).object()["program_version"].toString(), first);
}

}  // namespace
