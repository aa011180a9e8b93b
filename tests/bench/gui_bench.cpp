// The console's GUI thread: CPU time per second of wall time with every panel refreshing on the
// simulated arm (offscreen, raster; the 3D view is the placeholder there), while a sine runs.

#include <benchmark/benchmark.h>
#include <time.h>

#include <QApplication>
#include <QTest>

#include "core/sim/simulated_arm_factory.h"
#include "main_window.h"
#include "tests/bench/bench_app.h"
#include "tests/bench/xvfb.h"
#include "tests/support/test_arm.h"
#include "widgets/joint_target_panel.h"

namespace {

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

void BM_GuiThreadCpuPerSecond(benchmark::State& state) {
  cdhm::bench::app();
  for (auto _ : state) {
    cdhm::session::Session session(cdhm::test::defaultArm(), cdhm::sim::simulatedArmFactory());
    cdhm::console::MainWindow window(session);
    window.resize(1600, 1000);
    window.show();
    std::string error;
    session.start(error);
    using K = cdhm::runtime::Command::Kind;
    session.post(cdhm::runtime::Command::of(K::kLatch));
    session.post(cdhm::runtime::Command::of(K::kStart));
    window.targets()->startPreset("sine");
    QTest::qWait(1000);  // warm up
    const double cpu0 = threadCpuSeconds();
    QTest::qWait(3000);
    const double cpu = threadCpuSeconds() - cpu0;
    state.counters["gui_cpu_ms_per_s"] = cpu / 3.0 * 1000.0;
    state.counters["loop_jitter_p99_us"] = session.snapshot().loop.jitter_p99_s * 1e6;
    session.stop();
  }
}
BENCHMARK(BM_GuiThreadCpuPerSecond)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

// The whole console as an operator runs it: `cdhm-console` as its own process on a real X display
// (Xvfb at 1920×1080, 24 bit, started here) with software OpenGL (Mesa llvmpipe) for the 3D view,
// on the simulated arm (its physics and control thread included: the whole process's CPU), the
// window filling the screen. Arg 0: holding still after the start; arg 1: while the α1 sine
// preset runs. CPU from /proc (utime + stime of every thread), in % of one core, over 10 s after
// a 10 s warm-up (pretension and start); the heaviest threads by name as extra counters.
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QThread>
#include <map>
#include <unistd.h>

namespace {

// CPU seconds of a process by thread name (summed over threads of the same name), from /proc.
std::map<std::string, double> threadCpu(qint64 pid) {
  std::map<std::string, double> out;
  const double tick = double(sysconf(_SC_CLK_TCK));
  const QDir tasks(QString("/proc/%1/task").arg(pid));
  for (const QString& tid : tasks.entryList(QDir::Dirs | QDir::NoDotAndDotDot)) {
    QFile f(tasks.filePath(tid + "/stat"));
    if (!f.open(QIODevice::ReadOnly)) continue;
    const QByteArray stat = f.readAll();
    // pid (comm) state ppid … utime(14) stime(15): fields after the closing parenthesis.
    const int open = stat.indexOf('('), close = stat.lastIndexOf(')');
    if (open < 0 || close < 0) continue;
    std::string name = stat.mid(open + 1, close - open - 1).toStdString();
    // llvmpipe-0, llvmpipe-1, …: one figure for Mesa's rasteriser threads.
    if (name.rfind("llvmpipe", 0) == 0) name = "llvmpipe";
    const QList<QByteArray> fields = stat.mid(close + 2).split(' ');
    if (fields.size() < 13) continue;
    out[name] += (fields[11].toDouble() + fields[12].toDouble()) / tick;
  }
  return out;
}

double total(const std::map<std::string, double>& m) {
  double s = 0;
  for (const auto& [name, v] : m) s += v;
  return s;
}

void BM_ConsoleProcessCpu(benchmark::State& state) {
  cdhm::bench::app();
  const bool moving = state.range(0) == 1;
  for (auto _ : state) {
    QProcess server;
    const QString display = cdhm::bench::startXvfb(server);
    if (display.isEmpty()) {
      state.SkipWithError("Xvfb is not installed (scripts/setup.sh installs it)");
      return;
    }
    QTemporaryDir home;  // fresh settings: the default layout
    QProcess console;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("DISPLAY", display);
    env.insert("QT_QPA_PLATFORM", "xcb");
    env.insert("HOME", home.path());
    env.insert("XDG_CONFIG_HOME", home.path());
    console.setProcessEnvironment(env);
    console.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    QStringList args{"--sim", "--run", "--fill-screen", "--lang", "en"};
    if (moving) args << "--preset" << "sine";
    console.start(QString(CDHM_BIN_DIR) + "/cdhm-console", args);
    if (!console.waitForStarted(10000)) {
      state.SkipWithError("cdhm-console did not start");
      return;
    }
    QThread::sleep(10);  // pretension (about 4 s), start, the preset under way
    const auto c0 = threadCpu(console.processId());
    const auto x0 = threadCpu(server.processId());
    QThread::sleep(10);
    const auto c1 = threadCpu(console.processId());
    const auto x1 = threadCpu(server.processId());
    const bool alive = console.state() == QProcess::Running;
    console.terminate();
    console.waitForFinished(5000);
    server.terminate();
    server.waitForFinished(5000);
    if (!alive) {
      state.SkipWithError("cdhm-console ended during the measurement");
      return;
    }
    state.counters["console_pct_of_one_core"] = (total(c1) - total(c0)) / 10.0 * 100.0;
    state.counters["xvfb_pct"] = (total(x1) - total(x0)) / 10.0 * 100.0;
    for (const auto& [name, v] : c1) {
      const double pct = (v - (c0.count(name) ? c0.at(name) : 0.0)) / 10.0 * 100.0;
      if (pct >= 1.0) state.counters["thread " + name] = pct;
    }
  }
}
BENCHMARK(BM_ConsoleProcessCpu)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
