// cdhm-plot: plots columns of a telemetry CSV (experiments.md) against t_s and saves a PNG, for
// docs/experiments.md and reviews. Runs offscreen; Qt Charts on the raster engine.
//
//   cdhm-plot TELEMETRY.csv --out FILE.png --columns alpha_des_deg_1,alpha_deg_1
//             [--title TEXT] [--ylabel TEXT] [--size 1000x500] [--from-s T] [--to-s T]
//
// Exit status 0, 2 for bad input (a message names the argument, file, line or column), 1 otherwise.

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QCommandLineParser>
#include <QFile>
#include <QLineSeries>
#include <QPixmap>
#include <QTextStream>
#include <QValueAxis>
#include <cmath>
#include <cstdio>

namespace {

int fail(const QString& message) {
  std::fprintf(stderr, "cdhm-plot: %s\n", qPrintable(message));
  return 2;
}

}  // namespace

int main(int argc, char* argv[]) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QCommandLineParser parser;
  parser.setApplicationDescription("Plots telemetry CSV columns against t_s into a PNG.");
  parser.addHelpOption();
  parser.addPositionalArgument("TELEMETRY.csv", "A telemetry file written by cdhm run.");
  parser.addOption({"out", "PNG file to write.", "FILE"});
  parser.addOption({"columns", "Comma-separated column names to plot.", "LIST"});
  parser.addOption({"title", "Chart title.", "TEXT"});
  parser.addOption({"ylabel", "Y axis label (with its unit).", "TEXT"});
  parser.addOption({"size", "Image size WxH in pixels (default 1000x500).", "WxH"});
  parser.addOption({"from-s", "Plot from this time on.", "T"});
  parser.addOption({"to-s", "Plot up to this time.", "T"});
  if (!parser.parse(QApplication::arguments())) return fail(parser.errorText());
  if (parser.isSet("help")) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return 0;
  }
  if (parser.positionalArguments().size() != 1) return fail("expects exactly one TELEMETRY.csv");
  if (!parser.isSet("out")) return fail("missing --out FILE.png");
  if (!parser.isSet("columns")) return fail("missing --columns LIST");
  int width = 1000, height = 500;
  if (parser.isSet("size")) {
    const QStringList wh = parser.value("size").split('x');
    bool okw = false, okh = false;
    if (wh.size() == 2) {
      width = wh[0].toInt(&okw);
      height = wh[1].toInt(&okh);
    }
    if (!okw || !okh || width < 100 || height < 100 || width > 8000 || height > 8000)
      return fail("--size: expected WxH between 100 and 8000 pixels, got \"" + parser.value("size") + "\"");
  }
  auto timeOption = [&](const char* name, double fallback, bool& ok) {
    ok = true;
    return parser.isSet(name) ? parser.value(name).toDouble(&ok) : fallback;
  };
  bool ok_from = true, ok_to = true;
  const double from_s = timeOption("from-s", -1e300, ok_from), to_s = timeOption("to-s", 1e300, ok_to);
  if (!ok_from) return fail("--from-s: not a number");
  if (!ok_to) return fail("--to-s: not a number");

  const QString path = parser.positionalArguments().first();
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly | QIODevice::Text)) return fail(path + ": cannot be read: " + file.errorString());
  QTextStream in(&file);
  const QStringList header = in.readLine().split(',');
  if (header.isEmpty() || header[0] != "t_s") return fail(path + ": line 1: not a telemetry header (first column t_s)");
  const QStringList wanted = parser.value("columns").split(',');
  QList<int> index;
  QList<QLineSeries*> series;
  auto* chart = new QChart();
  for (const QString& name : wanted) {
    const int k = static_cast<int>(header.indexOf(name.trimmed()));
    if (k < 0) {
      delete chart;
      return fail("--columns: \"" + name + "\" is not a column of " + path);
    }
    index.append(k);
    auto* s = new QLineSeries(chart);  // the chart's child: an early return deletes it with the chart
    s->setName(name.trimmed());
    series.append(s);
  }
  // Read the rows; collect each series into a vector and hand it over with one replace().
  QList<QList<QPointF>> points(series.size());
  double ymin = 1e300, ymax = -1e300, tmin = 1e300, tmax = -1e300;
  int line_no = 1;
  while (!in.atEnd()) {
    const QStringList cells = in.readLine().split(',');
    ++line_no;
    if (cells.size() != header.size()) {
      delete chart;
      return fail(path + ": line " + QString::number(line_no) + ": " + QString::number(cells.size()) +
                  " columns, the header has " + QString::number(header.size()));
    }
    bool ok = false;
    const double t = cells[0].toDouble(&ok);
    if (!ok) {
      delete chart;
      return fail(path + ": line " + QString::number(line_no) + ", column 1: not a number");
    }
    if (t < from_s || t > to_s) continue;
    for (int s = 0; s < series.size(); ++s) {
      const double v = cells[index[s]].toDouble(&ok);
      if (!ok) continue;  // empty cells (e.g. tension on hardware) are gaps, not errors
      points[s].append({t, v});
      ymin = std::min(ymin, v);
      ymax = std::max(ymax, v);
    }
    tmin = std::min(tmin, t);
    tmax = std::max(tmax, t);
  }
  if (tmax < tmin) {
    delete chart;
    return fail(path + ": no rows in the time range");
  }
  for (int s = 0; s < series.size(); ++s) {
    series[s]->replace(points[s]);
    chart->addSeries(series[s]);
  }
  auto* x = new QValueAxis();
  x->setTitleText("t (s)");
  x->setRange(tmin, tmax);
  auto* y = new QValueAxis();
  y->setTitleText(parser.value("ylabel"));
  const double pad = std::max(1e-9, 0.05 * (ymax - ymin));
  y->setRange(ymin - pad, ymax + pad);
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  for (auto* s : series) {
    s->attachAxis(x);
    s->attachAxis(y);
  }
  chart->setTitle(parser.value("title"));
  QChartView view(chart);
  view.setRenderHint(QPainter::Antialiasing);
  view.resize(width, height);
  const QPixmap pixmap = view.grab();
  if (!pixmap.save(parser.value("out"), "PNG")) return fail(parser.value("out") + ": cannot be written");
  return 0;
}
