#pragma once
// Runs one of the project's programs (from the build's bin directory, CDHM_BIN_DIR) to completion
// and captures its exit status, stdout and stderr. QtCore only (QProcess); for the tests that run
// `cdhm`, `cdhm-console`, `cdhm-armsim` or `cdhm-plot` as a process.
//
//   const cdhm::test::ProgramResult r = cdhm::test::runProgram("cdhm", {"kinematics"});
//   EXPECT_EQ(r.code, 0) << r.describe();
//
// A GUI program gets QT_QPA_PLATFORM=offscreen and a home (settings) of its own unless the
// caller's options say otherwise. A program that does not finish within the timeout is killed and
// reported (timed_out, code -1): a test never hangs on it.

#include <QByteArray>
#include <QProcess>
#include <QProcessEnvironment>
#include <QString>
#include <QStringList>
#include <QTemporaryDir>
#include <string>

#ifndef CDHM_BIN_DIR
#error "run_program.h needs CDHM_BIN_DIR (the build's bin directory)"
#endif

namespace cdhm::test {

struct ProgramResult {
  int code = -1;           ///< exit status; -1 if it crashed, timed out or did not start
  bool crashed = false;    ///< ended by a signal
  bool timed_out = false;  ///< killed at the timeout
  bool started = true;
  QByteArray out, err;
  /// "<program> <args>: exit N; stderr: …" for failure messages.
  std::string describe(const QString& command = {}) const {
    QString s = command.isEmpty() ? QString() : command + ": ";
    if (!started) return (s + "did not start").toStdString();
    s += timed_out ? QStringLiteral("timed out") : crashed ? QStringLiteral("crashed") : QStringLiteral("exit %1").arg(code);
    return (s + "\nstdout: " + QString::fromUtf8(out.left(2000)) + "\nstderr: " + QString::fromUtf8(err.left(4000))).toStdString();
  }
};

struct RunOptions {
  int timeout_ms = 120000;
  QString working_directory;        ///< empty: the test's
  QStringList env;                  ///< extra NAME=VALUE entries
  QByteArray stdin_bytes;           ///< written to its stdin, which is then closed
  bool own_home = true;             ///< HOME and XDG_CONFIG_HOME in a fresh temporary directory
};

/// The path of a program of the build.
inline QString programPath(const QString& program) { return QString(CDHM_BIN_DIR) + "/" + program; }

/// The environment a program of the build runs in from a test: offscreen unless the test's says
/// otherwise, and (with a non-empty `home`) HOME and XDG_CONFIG_HOME there, so that no setting of
/// the machine's user is read or written.
inline QProcessEnvironment programEnvironment(const QString& home) {
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  if (!env.contains("QT_QPA_PLATFORM")) env.insert("QT_QPA_PLATFORM", "offscreen");
  if (!home.isEmpty()) {
    env.insert("HOME", home);
    env.insert("XDG_CONFIG_HOME", home);
  }
  return env;
}

/// Runs `program` (a name in the build's bin directory) with `args` to completion.
inline ProgramResult runProgram(const QString& program, const QStringList& args, const RunOptions& options = {}) {
  ProgramResult r;
  QTemporaryDir home;
  QProcess p;
  QProcessEnvironment env = programEnvironment(options.own_home ? home.path() : QString());
  for (const QString& e : options.env) env.insert(e.section('=', 0, 0), e.section('=', 1));
  p.setProcessEnvironment(env);
  if (!options.working_directory.isEmpty()) p.setWorkingDirectory(options.working_directory);
  p.start(programPath(program), args);
  if (!p.waitForStarted(10000)) {
    r.started = false;
    return r;
  }
  if (!options.stdin_bytes.isEmpty()) p.write(options.stdin_bytes);
  p.closeWriteChannel();
  if (!p.waitForFinished(options.timeout_ms)) {
    r.timed_out = true;
    p.kill();
    p.waitForFinished(5000);
  }
  r.out = p.readAllStandardOutput();
  r.err = p.readAllStandardError();
  r.crashed = !r.timed_out && p.exitStatus() == QProcess::CrashExit;
  r.code = r.timed_out || r.crashed ? -1 : p.exitCode();
  return r;
}

}  // namespace cdhm::test
