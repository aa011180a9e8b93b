// Round axes (widgets/nice_axis.h): the pure arithmetic, the live chart's axes and cdhm-plot's.

#include "widgets/nice_axis.h"

#include <gtest/gtest.h>

#include <QCategoryAxis>
#include <QChart>
#include <QChartView>
#include <QRegularExpression>
#include <QValueAxis>
#include <cmath>
#include <memory>
#include <numbers>

#include "app/plot/plot_chart.h"
#include "tests/support/test_arm.h"
#include "widgets/live_chart_widget.h"

namespace cdhm::widgets {
namespace {

// `v` is a whole multiple of `step` (to a millionth of a step).
bool multipleOf(double v, double step) { return std::abs(v / step - std::round(v / step)) < 1e-6; }

// A 1, 2 or 5 × 10^k step.
bool niceStep(double step) {
  const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  return std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9;
}

void expectRound(const NiceAxis& a, double lo, double hi) {
  EXPECT_TRUE(niceStep(a.step)) << a.step;
  EXPECT_TRUE(multipleOf(a.min, a.step)) << a.min << " step " << a.step;
  EXPECT_TRUE(multipleOf(a.max, a.step)) << a.max << " step " << a.step;
  EXPECT_LE(a.min, lo);
  EXPECT_GE(a.max, hi);
  for (const QString& label : a.labels())
    EXPECT_FALSE(QRegularExpression("^-0(\\.0*)?$").match(label).hasMatch()) << label.toStdString();
}

TEST(NiceAxis, TheTipOfAPlotTicksAtRoundMillimetres) {
  // What a cdhm-plot of the tip ticked at: 1469.5, 2280.8, 3092.1 mm.
  const NiceAxis a = niceAxis(1469.5, 3092.1, 6);
  expectRound(a, 1469.5, 3092.1);
  EXPECT_DOUBLE_EQ(a.min, 1000);
  EXPECT_DOUBLE_EQ(a.max, 3500);
  EXPECT_DOUBLE_EQ(a.step, 500);
  EXPECT_EQ(a.labels(), (QStringList{"1000", "1500", "2000", "2500", "3000", "3500"}));
}

TEST(NiceAxis, AnglesAndSmallRangesAcrossZeroNeverWriteMinusZero) {
  // What the live chart ticked at: 12.3, 8.7, 5.0 °.
  const NiceAxis deg = niceAxis(5.0, 12.3, 6);
  expectRound(deg, 5.0, 12.3);
  EXPECT_EQ(deg.decimals, 0);
  EXPECT_EQ(deg.labels(), (QStringList{"4", "6", "8", "10", "12", "14"}));
  // A joint held straight with noise: 0.05 steps, and zero is "0.00".
  const NiceAxis noise = niceAxis(-0.15, 0.15, 6);
  expectRound(noise, -0.15, 0.15);
  EXPECT_EQ(noise.labels(),
            (QStringList{"-0.15", "-0.10", "-0.05", "0.00", "0.05", "0.10", "0.15"}));
  // Sums of 0.1 steps are written as tenths (0.30000000000000004 is 0.3).
  const NiceAxis tenths = niceAxis(0.01, 0.59, 6);
  EXPECT_EQ(tenths.labels(), (QStringList{"0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6"}));
  // A flat line gets a range around it.
  const NiceAxis flat = niceAxis(5, 5, 6);
  expectRound(flat, 5, 5);
  EXPECT_LT(flat.min, 5);
  EXPECT_GT(flat.max, 5);
}

TEST(NiceAxis, AFollowingAxisStaysWhileTheDataFitsAndMovesWhenItLeavesOrShrinks) {
  NiceAxis a = followNiceAxis({}, false, 5.0, 12.3, 6, 0.1);
  expectRound(a, 5.0, 12.3);
  // New samples inside: the same range, frame after frame.
  for (double hi = 12.3; hi > 8; hi -= 0.1)
    EXPECT_EQ(followNiceAxis(a, true, 5.0, hi, 6, 0.1), a) << hi;
  // Beyond its end: a new round range holding the data.
  const NiceAxis grown = followNiceAxis(a, true, 5.0, 31.0, 6, 0.1);
  expectRound(grown, 5.0, 31.0);
  EXPECT_NE(grown, a);
  // The data a sliver of the range (held still at 10°): a range of its own.
  const NiceAxis shrunk = followNiceAxis(grown, true, 9.9, 10.1, 6, 0.1);
  expectRound(shrunk, 9.9, 10.1);
  EXPECT_LT(shrunk.max - shrunk.min, 1.0);
}

runtime::ArmSnapshot tipAt(const model::ArmModel& arm, double t, double x_mm) {
  runtime::ArmSnapshot s(arm);
  s.t_s = t;
  s.tip_m = Eigen::Vector3d(x_mm, 0.5 * x_mm, 100) / 1000;
  s.desired_rad[0] = s.angles_rad[0] = (5.0 + 7.3 * t / 30) * std::numbers::pi / 180;
  return s;
}

QCategoryAxis* valueAxisOf(LiveChartWidget& w) {
  const QList<QAbstractAxis*> axes = w.findChild<QChartView*>()->chart()->axes(Qt::Vertical);
  return axes.isEmpty() ? nullptr : qobject_cast<QCategoryAxis*>(axes.front());
}

TEST(LiveChartWidget, AxesTickAtRoundValuesAndTheValueAxisHoldsStill) {
  const auto& arm = test::defaultArm();
  LiveChartWidget w(arm);
  w.resize(700, 350);
  w.show();
  w.setMode(LiveChartWidget::Mode::kTip);
  // 30 s of the tip moving from 1469.5 to 3092.1 mm at 30 Hz.
  for (int k = 0; k <= 900; ++k)
    w.addSnapshot(tipAt(arm, k / 30.0, 1469.5 + (3092.1 - 1469.5) * k / 900.0));
  w.refresh();
  QCategoryAxis* y = valueAxisOf(w);
  ASSERT_NE(y, nullptr);
  const NiceAxis a = w.valueAxis();
  expectRound(a, 0.5 * 1469.5, 3092.1);
  EXPECT_DOUBLE_EQ(y->min(), a.min);
  EXPECT_DOUBLE_EQ(y->max(), a.max);
  EXPECT_EQ(y->categoriesLabels(), a.labels());
  EXPECT_EQ(y->labelsPosition(), QCategoryAxis::AxisLabelsPositionOnValue);
  // The time axis: a tick every 5 s of the 30 s window, whole seconds.
  const QList<QAbstractAxis*> xs = w.findChild<QChartView*>()->chart()->axes(Qt::Horizontal);
  ASSERT_FALSE(xs.isEmpty());
  auto* x = qobject_cast<QValueAxis*>(xs.front());
  ASSERT_NE(x, nullptr);
  EXPECT_EQ(x->tickType(), QValueAxis::TicksDynamic);
  EXPECT_DOUBLE_EQ(x->tickAnchor(), 0);
  EXPECT_DOUBLE_EQ(x->tickInterval(), 5);
  EXPECT_EQ(x->labelFormat(), "%.0f");
  w.setWindowSeconds(120);
  EXPECT_DOUBLE_EQ(x->tickInterval(), 20);
  w.setWindowSeconds(30);
  // A second more inside the range: the value axis does not move.
  for (int k = 901; k <= 930; ++k) w.addSnapshot(tipAt(arm, k / 30.0, 3000.0 - (k - 900)));
  w.refresh();
  EXPECT_EQ(w.valueAxis(), a);
  // Paused and zoomed: round ticks of the zoomed range; live again: the live axes.
  w.setPaused(true);
  y->setRange(2010, 2090);
  int inside = 0;
  for (const QString& label : y->categoriesLabels())
    inside += y->endValue(label) >= 2010 && y->endValue(label) <= 2090;
  EXPECT_GE(inside, 3) << y->categoriesLabels().join(' ').toStdString();
  x->setRange(-10, -8);
  EXPECT_DOUBLE_EQ(x->tickInterval(), 0.5);
  EXPECT_EQ(x->labelFormat(), "%.1f");
  w.setPaused(false);
  w.refresh();
  EXPECT_DOUBLE_EQ(x->tickInterval(), 5);
  EXPECT_DOUBLE_EQ(y->min(), a.min);
  EXPECT_EQ(y->categoriesLabels(), a.labels());
  // The angles of joint 1 from 5.0 to 12.3°: round degrees.
  w.setMode(LiveChartWidget::Mode::kAngles);
  w.selectJoint(1);
  const NiceAxis deg = w.valueAxis();
  expectRound(deg, 5.0, 12.3);
  EXPECT_EQ(deg.decimals, 0);
  EXPECT_EQ(valueAxisOf(w)->categoriesLabels(), deg.labels());
}

TEST(PlotChart, TheValueAxisHasRoundEndsAndTheTimeAxisRoundTicks) {
  plot::PlotData d;
  d.points.append(QList<QPointF>{});
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k, v = 1469.5 + (3092.1 - 1469.5) * k / 200.0;
    d.points[0].append({t, v});
    d.ymin = std::min(d.ymin, v);
    d.ymax = std::max(d.ymax, v);
    d.tmin = std::min(d.tmin, t);
    d.tmax = std::max(d.tmax, t);
  }
  const std::unique_ptr<QChart> chart(plot::makePlotChart(d, {"tip", "x (mm)", {"tip_x_mm"}}));
  auto* y = qobject_cast<QCategoryAxis*>(chart->axes(Qt::Vertical).value(0));
  ASSERT_NE(y, nullptr);
  EXPECT_DOUBLE_EQ(y->min(), 1000);
  EXPECT_DOUBLE_EQ(y->max(), 3500);
  EXPECT_EQ(y->categoriesLabels(), (QStringList{"1000", "1500", "2000", "2500", "3000", "3500"}));
  auto* x = qobject_cast<QValueAxis*>(chart->axes(Qt::Horizontal).value(0));
  ASSERT_NE(x, nullptr);
  EXPECT_DOUBLE_EQ(x->min(), 0);
  EXPECT_DOUBLE_EQ(x->max(), 20);
  EXPECT_EQ(x->tickType(), QValueAxis::TicksDynamic);
  EXPECT_TRUE(niceStep(x->tickInterval())) << x->tickInterval();
  EXPECT_DOUBLE_EQ(x->tickAnchor(), 0);
}

}  // namespace
}  // namespace cdhm::widgets
