// The console's GUI thread: CPU time per second of wall time with every panel refreshing on the
// simulated arm (offscreen, raster; the 3D view is the placeholder there), while a sine runs.

#include <benchmark/benchmark.h>
#include <time.h>

#include <QApplication>
#include <QTest>

#include "main_window.h"
#include "tests/bench/bench_app.h"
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
    cdhm::runtime::Session session(cdhm::test::defaultArm(), cdhm::runtime::Session::simulatedArm());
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
