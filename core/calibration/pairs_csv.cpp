#include "core/calibration/pairs_csv.h"

#include <QFile>
#include <QStringList>
#include <QTextStream>
#include <cmath>
#include <stdexcept>

#include "core/io/json_reader.h"

namespace cdhm::calibration {

namespace {
const char* const kHeader = "joint,axis,reference_deg,counts";
}

ArmPoints readPairsCsv(const std::string& path, int joints) {
  QFile f(QString::fromStdString(path));
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text))
    throw io::InputError(path, "", "cannot be read: " + f.errorString().toStdString());
  ArmPoints points(static_cast<size_t>(2 * joints));
  QTextStream in(&f);
  bool header = false;
  for (int line_no = 1; !in.atEnd(); ++line_no) {
    const QString line = in.readLine().trimmed();
    if (line.isEmpty() || line.startsWith('#')) continue;
    const std::string where = "line " + std::to_string(line_no);
    const QStringList cols = line.split(',');
    if (!header) {
      QStringList names;
      for (const QString& c : cols) names << c.trimmed();
      if (names.join(',') != kHeader)
        throw io::InputError(path, where,
                             std::string("must be the header \"") + kHeader + "\", got \"" +
                                 line.toStdString() + "\"");
      header = true;
      continue;
    }
    if (cols.size() != 4)
      throw io::InputError(
          path, where,
          "must have 4 columns (" + std::string(kHeader) + "), got " + std::to_string(cols.size()));
    bool ok = false;
    const int joint = cols[0].trimmed().toInt(&ok);
    if (!ok || joint < 1 || joint > joints)
      throw io::InputError(path, where,
                           "joint: must be a joint of this arm (1.." + std::to_string(joints) +
                               "), got \"" + cols[0].trimmed().toStdString() + "\"");
    const QString axis = cols[1].trimmed();
    if (axis != "alpha" && axis != "beta")
      throw io::InputError(path, where,
                           "axis: must be alpha or beta, got \"" + axis.toStdString() + "\"");
    const model::Axis ax = axis == "beta" ? model::Axis::kBeta : model::Axis::kAlpha;
    const int index = 2 * (joint - 1) + (ax == model::Axis::kBeta ? 1 : 0);
    // The values: finite numbers, or the line and the sensor are named.
    auto value = [&](int col, const char* name) {
      bool good = false;
      const double v = cols[col].trimmed().toDouble(&good);
      if (!good || !std::isfinite(v))
        throw io::InputError(path, where,
                             io::sensorName(joint, ax) + ": " + name +
                                 " must be a finite number, got \"" +
                                 cols[col].trimmed().toStdString() + "\"");
      return v;
    };
    CalibrationPoint p;
    p.reference_deg = value(2, "reference_deg");
    p.counts = value(3, "counts");
    points[static_cast<size_t>(index)].push_back(p);
  }
  if (!header)
    throw io::InputError(path, "",
                         std::string("is empty: expected the header \"") + kHeader + "\"");
  return points;
}

void writePairsCsv(const std::string& path, const ArmPoints& points) {
  QFile f(QString::fromStdString(path));
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text))
    throw std::runtime_error(path + ": cannot be written: " + f.errorString().toStdString());
  QTextStream out(&f);
  out << kHeader << "\n";
  for (size_t k = 0; k < points.size(); ++k) {
    const int joint = static_cast<int>(k) / 2 + 1;
    const char* axis = k % 2 ? "beta" : "alpha";
    for (const CalibrationPoint& p : points[k])
      out << joint << "," << axis << "," << QString::number(p.reference_deg, 'g', 12) << ","
          << QString::number(p.counts, 'g', 12) << "\n";
  }
  out.flush();
  if (f.error() != QFileDevice::NoError)
    throw std::runtime_error(path + ": cannot be written: " + f.errorString().toStdString());
}

}  // namespace cdhm::calibration
