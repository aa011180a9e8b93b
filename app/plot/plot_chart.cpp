#include "plot_chart.h"

#include <QCategoryAxis>
#include <QChart>
#include <QLineSeries>
#include <QValueAxis>
#include <algorithm>

#include "widgets/nice_axis.h"

namespace cdhm::plot {

QChart* makePlotChart(const PlotData& d, const PlotText& text) {
  auto* chart = new QChart();
  QList<QLineSeries*> series;
  for (int s = 0; s < d.points.size(); ++s) {
    auto* line = new QLineSeries(chart);
    line->setName(s < text.names.size() ? text.names[s].trimmed() : QString());
    line->replace(d.points[s]);
    chart->addSeries(line);
    series.append(line);
  }
  // Time: over the data, ticked at round seconds.
  auto* x = new QValueAxis();
  x->setTitleText("t (s)");
  const double t1 = d.tmax > d.tmin ? d.tmax : d.tmin + 1;
  x->setRange(d.tmin, t1);
  const widgets::NiceAxis t = widgets::niceAxis(d.tmin, t1, 8);
  widgets::applyNiceTicks(*x, t.step, t.decimals);
  // Values: round ends a little beyond the data (2 % of its span), a label on every step.
  auto* y = new QCategoryAxis();
  y->setTitleText(text.ylabel);
  const double margin = 0.02 * (d.ymax - d.ymin);
  widgets::applyNiceAxis(*y, widgets::niceAxis(d.ymin - margin, d.ymax + margin, 8));
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  for (auto* s : series) {
    s->attachAxis(x);
    s->attachAxis(y);
  }
  chart->setTitle(text.title);
  return chart;
}

}  // namespace cdhm::plot
