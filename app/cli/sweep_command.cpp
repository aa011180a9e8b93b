// `cdhm sweep SWEEP.json --out DIR [--jobs N] [--keep-telemetry] [--dry-run]`: every run of a sweep
// (core/experiment/sweep.h) on the simulated arm, --jobs processes at a time (each run a `cdhm sweep
// SWEEP.json --out DIR --only RUN` of this program), then DIR/results.csv (docs/sweeps.md).
// Resumable: a run is finished when DIR/runs/<run>/figures.json exists; a second call runs only the
// others. A run is written into DIR/runs/<run>.partial and renamed when whole, so an interrupt (Ctrl-C,
// a kill) leaves every finished run whole. `cdhm sweep --collect DIR` writes results.csv from the runs.

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QLockFile>
#include <QProcess>
#include <QSocketNotifier>
#include <QThread>
#include <csignal>
#include <fcntl.h>
#include <cstdio>
#include <deque>
#include <map>
#include <sys/prctl.h>
#include <unistd.h>

#include "cli_common.h"
#include "commands.h"
#include "core/experiment/sweep.h"
#include "sweep_dir.h"
#include "sweep_slurm.h"
#include "core/io/json_reader.h"
#include "core/sim/simulated_arm_factory.h"

namespace cdhm::cli {
namespace {

using experiment::Sweep;

constexpr int kInterrupted = 130;  // the shell's status for a run ended by SIGINT

int g_signal_pipe[2] = {-1, -1};
void onSignal(int) {
  const char c = 1;
  [[maybe_unused]] const ssize_t n = ::write(g_signal_pipe[1], &c, 1);
}

// The local engine: --jobs children of this program, each one run, until none is left or an
// interrupt; then results.csv of the finished runs.
class LocalEngine {
 public:
  LocalEngine(const Sweep& s, QString sweep_path, QString out, int jobs, bool keep)
      : m_sweep(s), m_path(std::move(sweep_path)), m_out(std::move(out)), m_jobs(jobs), m_keep(keep) {}

  int run() {
    for (int r = 0; r < m_sweep.runs(); ++r) {
      QDir(runDir(m_out, r) + ".partial").removeRecursively();  // what an interrupt left
      if (!finished(m_out, r)) m_pending.push_back(r);
      else QFile::remove(runDir(m_out, r) + ".log");
    }
    m_total_left = static_cast<int>(m_pending.size());
    std::fprintf(stderr, "sweep: %d runs, %d finished before, %d to run with %d job%s\n", m_sweep.runs(),
                 m_sweep.runs() - m_total_left, m_total_left, m_jobs, m_jobs == 1 ? "" : "s");
    if (::pipe(g_signal_pipe) != 0 || ::fcntl(g_signal_pipe[0], F_SETFL, O_NONBLOCK) != 0)
      throw std::runtime_error("cannot make the signal pipe");
    QSocketNotifier notifier(g_signal_pipe[0], QSocketNotifier::Read);
    QObject::connect(&notifier, &QSocketNotifier::activated, [this] { interrupt(); });
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    m_clock.start();
    launch();
    if (!m_running.empty()) QCoreApplication::exec();
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    ::close(g_signal_pipe[0]);
    ::close(g_signal_pipe[1]);
    return finish();
  }

 private:
  void launch() {
    while (!m_interrupted && static_cast<int>(m_running.size()) < m_jobs && !m_pending.empty()) {
      const int r = m_pending.front();
      m_pending.pop_front();
      auto* p = new QProcess;
      p->setProgram(QCoreApplication::applicationFilePath());
      QStringList args{"sweep", m_path, "--out", m_out, "--only", QString::number(r)};
      if (m_keep) args << "--keep-telemetry";
      p->setArguments(args);
      p->setStandardOutputFile(QProcess::nullDevice());
      p->setStandardErrorFile(runDir(m_out, r) + ".log");
      // A sweep killed outright takes its runs with it: none goes on writing into DIR unwatched.
      p->setChildProcessModifier([] { ::prctl(PR_SET_PDEATHSIG, SIGKILL); });
      QObject::connect(p, &QProcess::finished, [this, p, r](int, QProcess::ExitStatus) { done(p, r); });
      QObject::connect(p, &QProcess::errorOccurred, [this, p, r](QProcess::ProcessError e) {
        if (e == QProcess::FailedToStart) done(p, r);
      });
      m_running[r] = p;
      p->start();
    }
    if (m_running.empty()) QCoreApplication::quit();
  }

  void done(QProcess* p, int r) {
    // A Ctrl-C reaches the children too, and their end may be seen before the signal: not failures.
    interrupt();
    m_running.erase(r);
    p->deleteLater();
    if (finished(m_out, r)) {
      // Whole, whatever its process did after (an interrupt may end it while it exits).
      QFile::remove(runDir(m_out, r) + ".log");
      ++m_done;
    } else if (!m_interrupted) {  // killed, or it exited without its figures
      m_failed.push_back(r);
    }
    progress(false);
    launch();
  }

  // Reads the signal pipe; on the first signal stops launching and ends the running children.
  void interrupt() {
    char c;
    if (::read(g_signal_pipe[0], &c, 1) != 1 || m_interrupted) return;
    m_interrupted = true;
    std::fprintf(stderr, "\nsweep: interrupted: stopping %zu running runs (their partial directories are removed on resume)\n", m_running.size());
    for (auto& [r, p] : m_running) p->terminate();
  }

  void progress(bool last) {
    const double elapsed = m_clock.elapsed() / 1000.0;
    const int left = m_total_left - m_done - static_cast<int>(m_failed.size());
    const bool tty = ::isatty(STDERR_FILENO);
    if (!last && (left == 0 || (!tty && elapsed - m_last_print < 5.0))) return;  // the last line is finish()'s
    m_last_print = elapsed;
    const std::string eta = m_done > 0 && left > 0 ? ", about " + duration(elapsed / m_done * left) + " left" : "";
    std::fprintf(stderr, "%ssweep: %d of %d runs done, %zu failed%s%s", tty ? "\r" : "", m_sweep.runs() - m_total_left + m_done,
                 m_sweep.runs(), m_failed.size(), eta.c_str(), tty && !last ? "   " : "\n");
  }

  int finish() {
    progress(true);
    const std::vector<int> missing = collect(m_sweep, m_out);
    const std::string resume = "cdhm sweep " + m_path.toStdString() + " --out " + m_out.toStdString();
    if (m_interrupted) {
      std::fprintf(stderr, "sweep: %d of %d runs finished, each whole in %s/runs; resume with: %s\n",
                   m_sweep.runs() - static_cast<int>(missing.size()), m_sweep.runs(), qPrintable(m_out), resume.c_str());
      return kInterrupted;
    }
    if (!m_failed.empty()) {
      std::fprintf(stderr, "sweep: %zu runs failed (their logs: %s/runs/<run>.log): %s; run them again with: %s\n",
                   m_failed.size(), qPrintable(m_out), listRuns(m_failed).c_str(), resume.c_str());
      return kFailure;
    }
    std::fprintf(stderr, "sweep: every run finished in %s; %s/results.csv\n", duration(m_clock.elapsed() / 1000.0).c_str(), qPrintable(m_out));
    return kOk;
  }

  const Sweep& m_sweep;
  QString m_path, m_out;
  int m_jobs;
  bool m_keep;
  std::deque<int> m_pending;
  std::map<int, QProcess*> m_running;
  std::vector<int> m_failed;
  int m_total_left = 0, m_done = 0;
  bool m_interrupted = false;
  QElapsedTimer m_clock;
  double m_last_print = -1e9;
};

int collectCommand(const QString& out) {
  const std::string file = (out + "/sweep.json").toStdString();
  const io::JsonReader id(file, io::readJsonObjectFile(file));
  const Sweep s = experiment::loadSweep(id.string("sweep"));
  if (identity(s)["plan_sha256"].toString().toStdString() != id.string("plan_sha256"))
    throw io::InputError(file, "plan_sha256", "the sweep " + id.string("sweep") + " or its files changed since these runs");
  const std::vector<int> missing = collect(s, out);
  if (!missing.empty()) {
    std::fprintf(stderr, "sweep: %zu of %d runs are not finished: %s; results.csv has the others\n", missing.size(), s.runs(),
                 listRuns(missing).c_str());
    return kFailure;
  }
  std::fprintf(stderr, "sweep: %d runs in %s/results.csv\n", s.runs(), qPrintable(out));
  return kOk;
}

}  // namespace

int sweepCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Runs a sweep file (docs/sweeps.md): one experiment many times with fields of the experiment or "
      "the arm file changed, on a grid and by Latin hypercube samples, on the simulated arm, several "
      "runs at once; writes DIR/runs/<run>/ and DIR/results.csv. A second call resumes.");
  parser.addPositionalArgument("SWEEP.json", "The sweep file.");
  parser.addOption({"out", "The sweep's directory (created if missing; resumed if it holds this sweep).", "DIR"});
  parser.addOption({"jobs", "Runs at once, each its own process (default: the cores).", "N"});
  parser.addOption({"keep-telemetry", "Keep each run's telemetry.csv beside its summary.json."});
  parser.addOption({"dry-run", "Check the sweep and every run's files, print the plan's size, run nothing."});
  parser.addOption({"only", "Run these runs here, one after another (\"3\", \"0-15\", \"1,4,9-12\"), and no results.csv.", "RUNS"});
  parser.addOption({"collect", "Write DIR/results.csv from the finished runs in DIR.", "DIR"});
  parser.addOption({"engine", "local (default: --jobs processes here) or slurm (a job array through sbatch).", "ENGINE"});
  parser.addOption({"runs-per-task", "With --engine slurm: runs in each array task (default: about 5 minutes of them).", "N"});
  parser.addOption({"sbatch-arg", "With --engine slurm: an argument for sbatch (--partition=..., --account=...); repeatable.", "ARG"});
  parser.addOption({"status", "What the Slurm job of DIR is doing, and which tasks failed.", "DIR"});
  parser.addOption({"resubmit", "Submit the failed tasks of DIR's Slurm job again.", "DIR"});
  if (!parseArguments(parser, args, 1)) return kOk;
  for (const char* dir_only : {"collect", "status", "resubmit"}) {
    if (!parser.isSet(dir_only)) continue;
    if (!parser.positionalArguments().isEmpty() || parser.isSet("out"))
      throw UsageError{std::string("--") + dir_only + " DIR takes no sweep file and no --out"};
    const QString dir = parser.value(dir_only);
    if (std::string(dir_only) == "status") return slurmStatus(dir);
    if (std::string(dir_only) == "resubmit") return slurmResubmit(dir);
    return collectCommand(dir);
  }
  const QString engine = parser.isSet("engine") ? parser.value("engine") : "local";
  if (engine != "local" && engine != "slurm") throw UsageError{"--engine must be local or slurm, got \"" + engine.toStdString() + "\""};
  if (engine != "slurm" && (parser.isSet("runs-per-task") || parser.isSet("sbatch-arg")))
    throw UsageError{"--runs-per-task and --sbatch-arg need --engine slurm"};
  SlurmOptions slurm;
  slurm.sbatch_args = parser.values("sbatch-arg");
  slurm.keep_telemetry = parser.isSet("keep-telemetry");
  if (parser.isSet("runs-per-task")) {
    bool ok = false;
    slurm.runs_per_task = parser.value("runs-per-task").toInt(&ok);
    if (!ok || slurm.runs_per_task < 1)
      throw UsageError{"--runs-per-task must be a positive integer, got \"" + parser.value("runs-per-task").toStdString() + "\""};
  }
  if (parser.positionalArguments().isEmpty()) throw UsageError{"missing SWEEP.json"};
  if (parser.isSet("dry-run") && (parser.isSet("only") || parser.isSet("out")))
    throw UsageError{"--dry-run runs nothing: it takes no --only and no --out"};
  if (!parser.isSet("dry-run") && parser.value("out").isEmpty()) throw UsageError{"missing --out DIR"};
  int jobs = QThread::idealThreadCount();
  if (parser.isSet("jobs")) {
    bool ok = false;
    jobs = parser.value("jobs").toInt(&ok);
    if (!ok || jobs < 1 || jobs > 256) throw UsageError{"--jobs must be an integer in [1, 256], got \"" + parser.value("jobs").toStdString() + "\""};
  }
  const QString sweep_path = parser.positionalArguments().first(), out = parser.value("out");
  const Sweep s = experiment::loadSweep(sweep_path.toStdString());
  if (parser.isSet("only")) {
    const std::vector<int> runs = parseRuns(parser.value("only"), s.runs());
    checkOutputDirectory(out, "out");
    prepareDirectory(s, out);
    for (int r : runs) runOne(s, out, r, parser.isSet("keep-telemetry"));
    return kOk;
  }
  experiment::checkRuns(s, sim::simulationRefusal);
  if (parser.isSet("dry-run")) {
    const std::string experiments = s.experiment_files.empty() ? s.experiment_path : std::to_string(s.experiment_files.size()) + " experiments";
    std::printf("%s: %d runs of %s on %s; fields: %s\n", qPrintable(sweep_path), s.runs(), experiments.c_str(),
                s.arm_path.c_str(), qPrintable(s.fields().join(", ")));
    return kOk;
  }
  checkOutputDirectory(out, "out");
  prepareDirectory(s, out);
  // One engine at a time in DIR (each removes the partial runs it finds); the --only children do not lock.
  QLockFile lock(out + "/sweep.lock");
  lock.setStaleLockTime(0);
  if (!lock.tryLock(0)) {
    qint64 pid = 0;
    QString host, app;
    lock.getLockInfo(&pid, &host, &app);
    throw UsageError{"--out " + out.toStdString() + ": another cdhm sweep (pid " + std::to_string(pid) + ") is running in it"};
  }
  if (engine == "slurm") return submitSlurm(s, sweep_path, out, slurm);
  refuseWhileQueued(out);  // a Slurm job's tasks write into DIR too
  return LocalEngine(s, sweep_path, out, jobs, parser.isSet("keep-telemetry")).run();
}

}  // namespace cdhm::cli
