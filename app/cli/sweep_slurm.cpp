#include "sweep_slurm.h"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QProcess>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <sys/resource.h>

#include "cli_common.h"
#include "core/io/json_reader.h"
#include "sweep_dir.h"

namespace cdhm::cli {
namespace {

using experiment::Sweep;

constexpr double kTaskTarget_s = 300;  // a task's work at the measured cost, by default
constexpr int kMaxArrayTasks = 1000;   // Slurm's default MaxArraySize is 1001 (0-1000)

QString slurmDir(const QString& out) { return out + "/slurm"; }
QString jobFile(const QString& out) { return slurmDir(out) + "/job.json"; }

// A word for sh, in single quotes.
QString shellQuoted(const QString& s) {
  QString q = s;
  q.replace("'", "'\\''");
  return "'" + q + "'";
}

// Runs a Slurm client program; its stdout, or throws naming it and its stderr.
QByteArray slurmClient(const QString& program, const QStringList& args) {
  QProcess p;
  p.start(program, args);
  if (!p.waitForStarted(10000))
    throw std::runtime_error(program.toStdString() + " cannot be started (is Slurm's client installed and on PATH?)");
  if (!p.waitForFinished(60000)) {
    p.kill();
    throw std::runtime_error(program.toStdString() + " did not answer within 60 s");
  }
  if (p.exitStatus() != QProcess::NormalExit || p.exitCode() != 0)
    throw std::runtime_error(program.toStdString() + " " + args.join(' ').toStdString() + ": " +
                             QString::fromUtf8(p.readAllStandardError()).trimmed().toStdString());
  return p.readAllStandardOutput();
}

QJsonObject readJob(const QString& out) {
  if (!QFileInfo::exists(jobFile(out))) return {};
  return io::readJsonObjectFile(jobFile(out).toStdString());
}

// Every job id of the last submission (the array and its resubmissions) → task → squeue's state.
std::map<int, QString> activeTasks(const QJsonObject& submission) {
  std::set<QString> jobs{submission["job"].toString()};
  for (const QJsonValue& r : submission["resubmitted"].toArray()) jobs.insert(r.toObject()["job"].toString());
  std::map<int, QString> active;
  const QByteArray listing = slurmClient("squeue", {"-h", "-r", "-o", "%i %T"});
  for (const QByteArray& line : listing.split('\n')) {
    const QList<QByteArray> cells = line.trimmed().split(' ');
    if (cells.size() != 2) continue;
    const QList<QByteArray> id = cells[0].split('_');  // JOB_TASK
    if (id.size() == 2 && jobs.count(QString::fromLatin1(id[0]))) active[id[1].toInt()] = QString::fromLatin1(cells[1]);
  }
  return active;
}

QString taskFile(const QString& out, int submission, const QString& task, const char* ext) {
  return slurmDir(out) + "/task-" + QString::number(submission) + "-" + task + ext;
}

// A line of the script's comment: no control character can end it (and the #SBATCH block).
QString commentSafe(QString text) {
  for (QChar& c : text)
    if (c.unicode() < 0x20 || c.unicode() == 0x7f) c = ' ';
  return text;
}

// The batch script: task i runs line i+1 of the tasks file with --only, then writes its exit status.
QByteArray batchScript(const Sweep& s, const QString& sweep_path, const QString& out, int k, int tasks,
                       int minutes, int memory_mb, bool keep) {
  const QString self = QCoreApplication::applicationFilePath(), abs_out = QFileInfo(out).absoluteFilePath();
  const QString tasks_file = slurmDir(abs_out) + "/tasks-" + QString::number(k) + ".txt";
  QString sh;
  sh += "#!/bin/sh\n";
  sh += "# cdhm sweep --engine slurm: " + commentSafe(s.name) + " (" + QString::number(s.runs()) + " runs), submission " +
        QString::number(k) + "; its output file is sbatch's --output (a path is not quoted in #SBATCH)\n";
  sh += "#SBATCH --job-name=cdhm-sweep\n";
  sh += "#SBATCH --array=0-" + QString::number(tasks - 1) + "\n";
  sh += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  sh += "#SBATCH --mem=" + QString::number(memory_mb) + "M\n";
  sh += "#SBATCH --time=" + QString::number(minutes) + "\n";
  sh += "exit_file=" + shellQuoted(slurmDir(abs_out) + "/task-" + QString::number(k) + "-") + "\"$SLURM_ARRAY_TASK_ID.exit\"\n";
  sh += "rm -f \"$exit_file\"\n";
  sh += "runs=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " + shellQuoted(tasks_file) + ")\n";
  sh += shellQuoted(self) + " sweep " + shellQuoted(QFileInfo(sweep_path).absoluteFilePath()) + " --out " + shellQuoted(abs_out) +
        " --only \"$runs\"" + (keep ? " --keep-telemetry" : "") + "\n";
  sh += "code=$?\necho \"$code\" > \"$exit_file\"\nexit \"$code\"\n";
  return sh.toUtf8();
}

// Runs one run here as the tasks will, for its wall time and the largest child's memory.
std::pair<double, double> measureRun(const QString& sweep_path, const QString& out, int run, bool keep) {
  QProcess p;
  p.setProgram(QCoreApplication::applicationFilePath());
  p.setArguments(QStringList{"sweep", sweep_path, "--out", out, "--only", QString::number(run)} +
                 (keep ? QStringList{"--keep-telemetry"} : QStringList{}));
  p.setStandardErrorFile(runDir(out, run) + ".log");
  QElapsedTimer clock;
  clock.start();
  p.start();
  if (!p.waitForFinished(-1) || p.exitStatus() != QProcess::NormalExit || p.exitCode() != 0 || !finished(out, run))
    throw std::runtime_error("run " + std::to_string(run) + ", run here to measure the cost, failed: " +
                             (runDir(out, run) + ".log").toStdString());
  QFile::remove(runDir(out, run) + ".log");
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return {clock.elapsed() / 1000.0, usage.ru_maxrss / 1024.0};
}

// A task's exit status from its file: nullopt where there is none or it does not hold a number.
std::optional<int> taskExit(const QString& out, int submission, int task) {
  QFile f(taskFile(out, submission, QString::number(task), ".exit"));
  if (!f.open(QIODevice::ReadOnly)) return std::nullopt;
  bool ok = false;
  const int code = f.readAll().trimmed().toInt(&ok);
  return ok ? std::optional<int>(code) : std::nullopt;
}

}  // namespace

void refuseWhileQueued(const QString& out) {
  const QJsonArray submissions = readJob(out)["submissions"].toArray();
  if (submissions.isEmpty()) return;
  const QJsonObject last = submissions.last().toObject();
  if (const auto active = activeTasks(last); !active.empty())
    throw UsageError{"--out " + out.toStdString() + ": job " + last["job"].toString().toStdString() + " still has " +
                     std::to_string(active.size()) + " tasks queued or running (cdhm sweep --status " + out.toStdString() +
                     "): wait for them, or scancel " + last["job"].toString().toStdString()};
}

int submitSlurm(const Sweep& s, const QString& sweep_path, const QString& out, const SlurmOptions& o) {
  refuseWhileQueued(out);
  QJsonObject job = readJob(out);
  QJsonArray submissions = job["submissions"].toArray();
  std::vector<int> pending;
  for (int r = 0; r < s.runs(); ++r) {
    QDir(runDir(out, r) + ".partial").removeRecursively();
    if (!finished(out, r)) pending.push_back(r);
  }
  if (pending.empty()) {
    collect(s, out);
    std::fprintf(stderr, "sweep: every run is finished; %s/results.csv\n", qPrintable(out));
    return kOk;
  }
  const auto [seconds, memory_mb] = measureRun(sweep_path, out, pending.front(), o.keep_telemetry);
  std::fprintf(stderr, "sweep: run %d here, to measure the cost: %.2f s, %.0f MB\n", pending.front(), seconds, memory_mb);
  pending.erase(pending.begin());
  if (pending.empty()) return submitSlurm(s, sweep_path, out, o);
  int per_task = o.runs_per_task > 0 ? o.runs_per_task : std::max(1, static_cast<int>(kTaskTarget_s / std::max(seconds, 0.01)));
  per_task = std::max(per_task, static_cast<int>((pending.size() + kMaxArrayTasks - 1) / kMaxArrayTasks));
  const int tasks = static_cast<int>((pending.size() + per_task - 1) / per_task);
  // Three times the measured cost and a minute to start; half as much memory again and 50 MB.
  const int minutes = static_cast<int>(std::ceil((3 * seconds * per_task + 60) / 60));
  const int mem = static_cast<int>(std::ceil(1.5 * memory_mb + 50));
  const int k = static_cast<int>(submissions.size());
  QByteArray lines;
  for (int t = 0; t < tasks; ++t) {
    const std::size_t a = static_cast<std::size_t>(t) * per_task, b = std::min(pending.size(), a + per_task);
    lines += runRanges(std::vector<int>(pending.begin() + a, pending.begin() + b)).toUtf8() + "\n";
  }
  if (!QDir().mkpath(slurmDir(out))) throw std::runtime_error(slurmDir(out).toStdString() + ": cannot be created");
  writeWhole(slurmDir(out) + "/tasks-" + QString::number(k) + ".txt", lines);
  const QString script = slurmDir(out) + "/sweep-" + QString::number(k) + ".sbatch";
  writeWhole(script, batchScript(s, sweep_path, out, k, tasks, minutes, mem, o.keep_telemetry));
  // Each task's output; % doubled where the path has one (sbatch expands %a, %A, …).
  QString log = QFileInfo(taskFile(out, k, "", "")).absoluteFilePath();
  log.replace("%", "%%");
  const QStringList args = QStringList{"--output=" + log + "%a.log"} + o.sbatch_args;
  const QString id = QString::fromUtf8(slurmClient("sbatch", QStringList{"--parsable"} + args + QStringList{script})).trimmed().section(';', 0, 0);
  submissions.append(QJsonObject{{"job", id}, {"script", QFileInfo(script).fileName()}, {"tasks", tasks},
                                 {"runs_per_task", per_task}, {"runs", static_cast<int>(pending.size())},
                                 {"measured_run_s", seconds}, {"measured_memory_mb", memory_mb},
                                 {"time_limit_min", minutes}, {"memory_mb", mem},
                                 {"sbatch_args", QJsonArray::fromStringList(args)}});
  job["submissions"] = submissions;
  writeWhole(jobFile(out), QJsonDocument(job).toJson(QJsonDocument::Indented));
  std::fprintf(stderr,
               "sweep: submitted job %s: %d tasks of up to %d runs (%d in all), %d min and %d MB each (%s)\n"
               "sweep: follow it with cdhm sweep --status %s; when it is done, cdhm sweep --collect %s\n",
               qPrintable(id), tasks, per_task, static_cast<int>(pending.size()), minutes, mem, qPrintable(script),
               qPrintable(out), qPrintable(out));
  return kOk;
}

int slurmStatus(const QString& out) {
  const QJsonObject job = readJob(out);
  const QJsonArray submissions = job["submissions"].toArray();
  if (submissions.isEmpty()) throw UsageError{"--status " + out.toStdString() + ": no Slurm job was submitted for it (" + jobFile(out).toStdString() + ")"};
  const std::string id_file = (out + "/sweep.json").toStdString();
  const int runs = io::JsonReader(id_file, io::readJsonObjectFile(id_file)).integer("runs");
  int runs_done = 0;
  for (int r = 0; r < runs; ++r) runs_done += finished(out, r);
  const int k = static_cast<int>(submissions.size()) - 1;
  const QJsonObject last = submissions.last().toObject();
  const std::map<int, QString> active = activeTasks(last);
  std::map<QString, int> states;
  std::vector<std::string> failed;
  for (int t = 0; t < last["tasks"].toInt(); ++t) {
    const QString tid = QString::number(t);
    if (const auto it = active.find(t); it != active.end()) {
      ++states[it->second.toLower()];
      continue;
    }
    const std::optional<int> exit_code = taskExit(out, k, t);
    const QString log = taskFile(out, k, tid, ".log");
    if (exit_code) {
      const int code = *exit_code;
      if (code == 0) {
        ++states["done"];
        continue;
      }
      failed.push_back("task " + std::to_string(t) + ": exit " + std::to_string(code) + ", log " + log.toStdString());
    } else {
      failed.push_back("task " + std::to_string(t) + ": left the queue without finishing (cancelled, out of time or memory?), log " + log.toStdString());
    }
  }
  std::string counts;
  for (const auto& [state, n] : states) counts += std::to_string(n) + " " + state.toStdString() + ", ";
  std::printf("sweep %s: job %s: %s%zu failed; %d of %d runs finished\n", qPrintable(out), qPrintable(last["job"].toString()),
              counts.c_str(), failed.size(), runs_done, runs);
  for (const std::string& f : failed) std::printf("  %s\n", f.c_str());
  if (!failed.empty()) std::printf("resubmit the failed tasks with: cdhm sweep --resubmit %s\n", qPrintable(out));
  else if (active.empty() && runs_done == runs) std::printf("every run finished: cdhm sweep --collect %s\n", qPrintable(out));
  return failed.empty() ? kOk : kFailure;
}

int slurmResubmit(const QString& out) {
  QJsonObject job = readJob(out);
  QJsonArray submissions = job["submissions"].toArray();
  if (submissions.isEmpty()) throw UsageError{"--resubmit " + out.toStdString() + ": no Slurm job was submitted for it"};
  const int k = static_cast<int>(submissions.size()) - 1;
  QJsonObject last = submissions.last().toObject();
  const std::map<int, QString> active = activeTasks(last);
  std::vector<int> again;
  for (int t = 0; t < last["tasks"].toInt(); ++t) {
    if (active.count(t)) continue;
    if (taskExit(out, k, t).value_or(1) != 0) again.push_back(t);
  }
  if (again.empty()) {
    std::fprintf(stderr, "sweep: no task of job %s failed: nothing to resubmit\n", qPrintable(last["job"].toString()));
    return kOk;
  }
  const QString script = slurmDir(out) + "/" + last["script"].toString();
  QStringList args{"--parsable", "--array=" + runRanges(again)};
  for (const QJsonValue& a : last["sbatch_args"].toArray()) args << a.toString();  // its --output, partition, account
  const QString id = QString::fromUtf8(slurmClient("sbatch", args + QStringList{script})).trimmed().section(';', 0, 0);
  QJsonArray re = last["resubmitted"].toArray();
  QJsonArray tasks;
  for (int t : again) tasks.append(t);
  re.append(QJsonObject{{"job", id}, {"tasks", tasks}});
  last["resubmitted"] = re;
  submissions[k] = last;
  job["submissions"] = submissions;
  writeWhole(jobFile(out), QJsonDocument(job).toJson(QJsonDocument::Indented));
  std::fprintf(stderr, "sweep: resubmitted tasks %s of job %s as job %s\n", qPrintable(runRanges(again)),
               qPrintable(last["job"].toString()), qPrintable(id));
  return kOk;
}

}  // namespace cdhm::cli
