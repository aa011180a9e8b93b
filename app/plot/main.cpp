// cdhm-plot: plots columns of a telemetry CSV (experiments.md), or numbers of an MCAP recording's
// messages (docs/mcap.md), against t_s and saves a PNG, for docs/experiments.md and reviews. Runs
// offscreen; Qt Charts on the raster engine.
//
//   cdhm-plot TELEMETRY.csv --out FILE.png --columns alpha_des_deg_1,alpha_deg_1
//             [--title TEXT] [--ylabel TEXT] [--size 1000x500] [--from-s T] [--to-s T]
//   cdhm-plot RECORDING.mcap --topic /arm/joints --columns measured_rad[0],desired_rad[0] --out FILE.png
//
// Exit status 0, 2 for bad input (a message names the argument, file, line or column), 1 otherwise.

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QCommandLineParser>
#include <QFile>
#include <QPixmap>
#include <QTextStream>
#include <cmath>
#include <cstdio>

#include "core/io/build_version.h"
#include "core/record/mcap_recording.h"
#include "mcap_columns.h"
#include "plot_chart.h"

namespace {

int fail(const QString& message) {
  std::fprintf(stderr, "cdhm-plot: %s\n", qPrintable(message));
  return 2;
}

struct Options {
  QString path, out, title, ylabel, topic;
  QStringList columns;
  int width = 1000, height = 500;
  double from_s = -1e300, to_s = 1e300;
};

// The command line into `o`. False with the message (`error` empty: --help was printed).
bool parseOptions(QCommandLineParser& parser, Options& o, QString& error) {
  parser.setApplicationDescription("Plots telemetry CSV columns against t_s into a PNG.");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("TELEMETRY.csv", "A telemetry file written by cdhm run, or an MCAP recording (with --topic).");
  parser.addOption({"topic", "With an MCAP file: the topic whose messages to plot; --columns are JSON paths (measured_rad[0]).", "TOPIC"});
  parser.addOption({"out", "PNG file to write.", "FILE"});
  parser.addOption({"columns", "Comma-separated column names to plot.", "LIST"});
  parser.addOption({"title", "Chart title.", "TEXT"});
  parser.addOption({"ylabel", "Y axis label (with its unit).", "TEXT"});
  parser.addOption({"size", "Image size WxH in pixels (default 1000x500).", "WxH"});
  parser.addOption({"from-s", "Plot from this time on.", "T"});
  parser.addOption({"to-s", "Plot up to this time.", "T"});
  if (!parser.parse(QApplication::arguments())) return error = parser.errorText(), false;
  if (parser.isSet("help")) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return false;
  }
  if (parser.positionalArguments().size() != 1) return error = "expects exactly one TELEMETRY.csv", false;
  if (!parser.isSet("out")) return error = "missing --out FILE.png", false;
  if (!parser.isSet("columns")) return error = "missing --columns LIST", false;
  if (parser.isSet("size")) {
    const QStringList wh = parser.value("size").split('x');
    bool okw = false, okh = false;
    if (wh.size() == 2) {
      o.width = wh[0].toInt(&okw);
      o.height = wh[1].toInt(&okh);
    }
    if (!okw || !okh || o.width < 100 || o.height < 100 || o.width > 8000 || o.height > 8000)
      return error = "--size: expected WxH between 100 and 8000 pixels, got \"" + parser.value("size") + "\"", false;
  }
  bool ok = true;
  if (parser.isSet("from-s")) o.from_s = parser.value("from-s").toDouble(&ok);
  if (!ok) return error = "--from-s: not a number", false;
  if (parser.isSet("to-s")) o.to_s = parser.value("to-s").toDouble(&ok);
  if (!ok) return error = "--to-s: not a number", false;
  o.path = parser.positionalArguments().first();
  o.out = parser.value("out");
  o.title = parser.value("title");
  o.ylabel = parser.value("ylabel");
  o.columns = parser.value("columns").split(',');
  o.topic = parser.value("topic");
  return true;
}

// The wanted columns of the telemetry CSV against t_s within the time range.
using Data = cdhm::plot::PlotData;

bool readColumns(const Options& o, Data& d, QString& error) {
  QFile file(o.path);
  if (!file.open(QIODevice::ReadOnly | QIODevice::Text))
    return error = o.path + ": cannot be read: " + file.errorString(), false;
  QTextStream in(&file);
  const QStringList header = in.readLine().split(',');
  if (header.isEmpty() || header[0] != "t_s")
    return error = o.path + ": line 1: not a telemetry header (first column t_s)", false;
  QList<int> index;
  for (const QString& name : o.columns) {
    const int k = static_cast<int>(header.indexOf(name.trimmed()));
    if (k < 0) return error = "--columns: \"" + name + "\" is not a column of " + o.path, false;
    index.append(k);
  }
  d.points.resize(index.size());
  int line_no = 1;
  while (!in.atEnd()) {
    const QStringList cells = in.readLine().split(',');
    ++line_no;
    if (cells.size() != header.size())
      return error = o.path + ": line " + QString::number(line_no) + ": " + QString::number(cells.size()) +
                     " columns, the header has " + QString::number(header.size()),
             false;
    bool ok = false;
    const double t = cells[0].toDouble(&ok);
    if (!ok) return error = o.path + ": line " + QString::number(line_no) + ", column 1: not a number", false;
    if (t < o.from_s || t > o.to_s) continue;
    for (int s = 0; s < index.size(); ++s) {
      const double v = cells[index[s]].toDouble(&ok);
      if (!ok) continue;  // empty cells (e.g. tension on hardware) are gaps, not errors
      d.points[s].append({t, v});
      d.ymin = std::min(d.ymin, v);
      d.ymax = std::max(d.ymax, v);
    }
    d.tmin = std::min(d.tmin, t);
    d.tmax = std::max(d.tmax, t);
  }
  if (d.tmax < d.tmin) return error = o.path + ": no rows in the time range", false;
  return true;
}

// The chart of `d` (plot_chart.h), as a PNG.
bool savePlot(const Options& o, const Data& d) {
  QChartView view(cdhm::plot::makePlotChart(d, {o.title, o.ylabel, o.columns}));  // owns the chart
  view.setRenderHint(QPainter::Antialiasing);
  view.resize(o.width, o.height);
  return view.grab().save(o.out, "PNG");
}

}  // namespace

int main(int argc, char* argv[]) {
  for (int i = 1; i < argc; ++i)  // --version before the application, whatever its platform
    if (QByteArray(argv[i]) == "--version" || QByteArray(argv[i]) == "-v") return std::printf("cdhm-plot %s\n", cdhm::io::buildVersion()) < 0;
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QApplication::setApplicationVersion(cdhm::io::buildVersion());
  QCommandLineParser parser;
  Options o;
  QString error;
  if (!parseOptions(parser, o, error)) return error.isEmpty() ? 0 : fail(error);
  Data d;
  if (cdhm::record::isMcapFile(o.path.toStdString())) {
    if (o.topic.isEmpty()) return fail(o.path + " is an MCAP file: give --topic");
    if (!readMcapColumns(o.path, o.topic, o.columns, o.from_s, o.to_s, d.points, error)) return fail(error);
    for (const auto& series : d.points)
      for (const QPointF& p : series) {
        d.ymin = std::min(d.ymin, p.y());
        d.ymax = std::max(d.ymax, p.y());
        d.tmin = std::min(d.tmin, p.x());
        d.tmax = std::max(d.tmax, p.x());
      }
    if (d.tmax < d.tmin) return fail(o.path + ": no messages in the time range");
  } else if (!o.topic.isEmpty()) {
    return fail("--topic: " + o.path + " is not an MCAP file");
  } else if (!readColumns(o, d, error)) {
    return fail(error);
  }
  if (!savePlot(o, d)) return fail(o.out + ": cannot be written");
  return 0;
}
