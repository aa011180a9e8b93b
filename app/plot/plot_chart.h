#pragma once
// cdhm-plot's chart: the columns against t_s, each series handed its points with one replace(),
// on round axes (widgets/nice_axis.h): the value axis from a multiple of a 1/2/5 × 10^k step to
// another with a label on every step, the time axis over the data with a tick at every multiple of
// its step. Apart from main() so that a test can read the axes.

#include <QList>
#include <QPointF>
#include <QString>
#include <QStringList>

class QChart;

namespace cdhm::plot {

/// The wanted columns against t_s within the time range, and their extent.
struct PlotData {
  QList<QList<QPointF>> points;  // per column
  double ymin = 1e300, ymax = -1e300, tmin = 1e300, tmax = -1e300;
};

/// What the chart is titled with.
struct PlotText {
  QString title, ylabel;
  QStringList names;  // one per column of PlotData::points
};

/// The chart of `d` (owned by the caller; a QChartView takes it over).
QChart* makePlotChart(const PlotData& d, const PlotText& text);

}  // namespace cdhm::plot
