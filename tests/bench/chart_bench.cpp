// The console's live chart (widgets/live_chart_widget.h, Qt Charts, the console's only chart):
// the time one refresh that paints new data takes with a full ring (120 s of snapshots at the
// console's 30 Hz), from refresh() (decimation to ≤ 2 points per 2 pixel columns, one replace() per
// series) until the chart has been painted. Each timed refresh has a new sample, moving every
// series beyond the chart's "flat" threshold (as while the arm moves, when the chart refreshes at
// its 10 Hz); a refresh the chart skips anyway (nothing moved beyond it, < 250 ms since the last)
// or that paints nothing is not timed but counted (`skipped`), and the next sample is tried.
// Offscreen platform, raster, 800×450 (the size of the console's chart dock at 1600×1000).

#include <benchmark/benchmark.h>

#include <QAbstractScrollArea>
#include <QChartView>
#include <QCoreApplication>
#include <QEvent>
#include <time.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "tests/bench/bench_app.h"
#include "tests/support/test_arm.h"
#include "widgets/live_chart_widget.h"

namespace {

using namespace cdhm;
using Clock = std::chrono::steady_clock;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

constexpr double kSnapshotHz = 30.0;  // Session::start's default refresh rate

class PaintCounter : public QObject {
 public:
  int paints = 0;
  bool eventFilter(QObject*, QEvent* e) override {
    if (e->type() == QEvent::Paint) ++paints;
    return false;
  }
};

// Every joint moving on its own sine, every cable stretching, fast enough that every series of a
// mode moves beyond the chart's threshold (1 % of its range, the sensors' noise) at every sample:
// of the 4 angle series (α, β 1 rad apart) and of a joint's 3 cables (2π/3 apart) one is always
// far from its turning point.
runtime::ArmSnapshot movingSnapshot(const model::ArmModel& arm, long k) {
  runtime::ArmSnapshot s(arm);
  const double t = static_cast<double>(k) / kSnapshotHz;
  s.t_s = t;
  for (int a = 0; a < arm.angles(); ++a) {
    s.desired_rad[a] = 0.2 * std::sin(3.0 * t + a);
    s.angles_rad[a] = 0.2 * std::sin(3.0 * t + a - 0.05) + 0.001 * std::sin(37.0 * t);
  }
  for (int j = 0; j < arm.cables(); ++j) {
    const double phase = 2.0 * std::numbers::pi / 3.0 * (j / arm.joints()) + j % arm.joints();
    s.eps_m[j] = 0.003 * std::sin(4.0 * t + phase);
  }
  for (int d = 0; d < 3; ++d) s.tip_m[d] = 0.5 + 0.1 * std::sin(2.0 * t + d);
  return s;
}

void BM_ChartRefresh(benchmark::State& state, int window_s, widgets::LiveChartWidget::Mode mode) {
  bench::app();
  const model::ArmModel& arm = test::defaultArm();
  widgets::LiveChartWidget chart(arm);
  chart.resize(800, 450);
  chart.setMode(mode);
  chart.selectJoint(5);
  chart.setWindowSeconds(window_s);
  chart.show();
  PaintCounter counter;
  QWidget* viewport = chart.findChild<QChartView*>()->viewport();
  viewport->installEventFilter(&counter);
  long k = 0;
  for (; k < static_cast<long>(120 * kSnapshotHz); ++k) chart.addSnapshot(movingSnapshot(arm, k));
  for (int n = 0; n < 5; ++n) QCoreApplication::processEvents();
  double refresh_s = 0, paint_s = 0, cpu_s = 0;
  long skipped = 0;
  for (auto _ : state) {
    // One refresh that paints a new sample; the ones that do not are counted, not timed.
    for (;;) {
      chart.addSnapshot(movingSnapshot(arm, k++));
      const double cpu0 = threadCpuSeconds();
      const auto t0 = Clock::now();
      chart.refresh();
      const auto t1 = Clock::now();
      // What the event loop does next: the scene's dirty items, the layout, the paint.
      const int before = counter.paints;
      for (int n = 0; n < 8 && counter.paints == before; ++n) QCoreApplication::processEvents();
      const auto t2 = Clock::now();
      if (counter.paints == before) {
        ++skipped;
        if (skipped > 100 * (static_cast<long>(state.iterations()) + 1)) {
          state.SkipWithError("the chart paints (almost) no refresh");
          break;
        }
        continue;
      }
      cpu_s += threadCpuSeconds() - cpu0;
      refresh_s += std::chrono::duration<double>(t1 - t0).count();
      paint_s += std::chrono::duration<double>(t2 - t1).count();
      state.SetIterationTime(std::chrono::duration<double>(t2 - t0).count());
      break;
    }
  }
  const double n = static_cast<double>(state.iterations());
  long points = 0;
  for (int s = 0; s < chart.seriesCount(); ++s) points += chart.seriesPoints(s).size();
  state.counters["refresh_ms"] = (refresh_s + paint_s) / n * 1e3;
  state.counters["refresh_cpu_ms"] = cpu_s / n * 1e3;
  state.counters["replace_ms"] = refresh_s / n * 1e3;
  state.counters["paint_ms"] = paint_s / n * 1e3;
  state.counters["samples"] = chart.sampleCount();
  state.counters["series"] = chart.seriesCount();
  state.counters["points"] = static_cast<double>(points);
  // Every timed refresh painted once: the counts say how many were timed and how many were not.
  state.counters["timed"] = n;
  state.counters["skipped"] = static_cast<double>(skipped);
}
BENCHMARK_CAPTURE(BM_ChartRefresh, angles_30s, 30, cdhm::widgets::LiveChartWidget::Mode::kAngles)
    ->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ChartRefresh, angles_120s, 120, cdhm::widgets::LiveChartWidget::Mode::kAngles)
    ->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ChartRefresh, elongations_120s, 120, cdhm::widgets::LiveChartWidget::Mode::kElongations)
    ->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
