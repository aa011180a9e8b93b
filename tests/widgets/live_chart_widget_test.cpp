// Live charts: ring buffer, one series set per mode, decimation, cursors, export.

#include "widgets/live_chart_widget.h"

#include <gtest/gtest.h>

#include <QFile>
#include <QTemporaryDir>
#include <cmath>

#include "tests/support/test_arm.h"

namespace cdhm::widgets {
namespace {

runtime::ArmSnapshot sampleAt(const model::ArmModel& arm, double t) {
  runtime::ArmSnapshot s(arm);
  s.t_s = t;
  s.desired_rad[0] = 0.1;
  s.angles_rad[0] = 0.1 * (1 - std::exp(-t));
  s.eps_m[0] = 0.001 * std::sin(t);
  return s;
}

TEST(LiveChartWidget, ShowsTheSelectedJointsAnglesDecimated) {
  const auto& arm = test::defaultArm();
  LiveChartWidget w(arm);
  w.resize(600, 300);
  w.show();
  for (int k = 0; k <= 3000; ++k) w.addSnapshot(sampleAt(arm, k * 0.01));  // 30 s at 100 Hz
  w.refresh();
  ASSERT_EQ(w.seriesCount(), 4);  // α desired, α, β desired, β
  const QList<QPointF> alpha = w.seriesPoints(1);
  ASSERT_FALSE(alpha.isEmpty());
  // Relative time: the newest point at 0, nothing older than the window.
  EXPECT_NEAR(alpha.back().x(), 0.0, 1e-9);
  EXPECT_GE(alpha.front().x(), -30.0);
  EXPECT_NEAR(alpha.back().y(), 0.1 * (1 - std::exp(-30.0)) * 180 / M_PI, 1e-3);
  // At most two points per pixel column of the plot.
  EXPECT_LT(alpha.size(), 3000);
  EXPECT_NEAR(w.seriesPoints(0).back().y(), 0.1 * 180 / M_PI, 1e-4);
  w.setMode(LiveChartWidget::Mode::kElongations);
  w.refresh();
  EXPECT_EQ(w.seriesCount(), 3);
}

TEST(LiveChartWidget, CursorsAndExportOfTheVisibleRange) {
  const auto& arm = test::defaultArm();
  LiveChartWidget w(arm);
  w.setWindowSeconds(10);
  for (int k = 0; k <= 2000; ++k) w.addSnapshot(sampleAt(arm, k * 0.01));
  w.refresh();
  w.setCursor(false, -5.0);
  w.setCursor(true, -1.0);
  EXPECT_TRUE(w.cursorText().contains("Δt 4.000")) << w.cursorText().toStdString();
  QTemporaryDir dir;
  QString err;
  ASSERT_TRUE(w.exportCsv(dir.path() + "/v.csv", err)) << err.toStdString();
  QFile f(dir.path() + "/v.csv");
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QList<QByteArray> lines = f.readAll().split('\n');
  EXPECT_TRUE(lines[0].startsWith("t_s,"));
  // 10 s window at 100 Hz: about 1000 rows, all within the visible range.
  EXPECT_NEAR(lines.size(), 1002, 3);
  EXPECT_GE(lines[1].split(',')[0].toDouble(), 10.0 - 1e-6);
  EXPECT_FALSE(w.exportCsv("/proc/none/x.csv", err));
  EXPECT_TRUE(err.contains("cannot be written"));
  ASSERT_TRUE(w.exportPng(dir.path() + "/v.png", err));
  // Paused: new samples are not taken.
  w.setPaused(true);
  const int n = w.sampleCount();
  w.addSnapshot(sampleAt(arm, 30.0));
  EXPECT_EQ(w.sampleCount(), n);
}

}  // namespace
}  // namespace cdhm::widgets
