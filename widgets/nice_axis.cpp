#include "widgets/nice_axis.h"

#include <QCategoryAxis>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "widgets/number_text.h"

namespace cdhm::widgets {

int NiceAxis::intervals() const { return static_cast<int>(std::lround((max - min) / step)); }

std::vector<double> NiceAxis::ticks() const {
  std::vector<double> values;
  const double scale = std::pow(10.0, decimals);
  const int n = intervals();
  values.reserve(static_cast<std::size_t>(n) + 1);
  // Each tick from the range's start, rounded to the decimals: 0.30000000000000004 is 0.3.
  for (int k = 0; k <= n; ++k) values.push_back(std::round((min + k * step) * scale) / scale);
  return values;
}

QStringList NiceAxis::labels() const {
  QStringList texts;
  for (double v : ticks()) texts << fixedText(v, decimals);
  return texts;
}

int decimalsForStep(double step) {
  // 1, 2 or 5 × 10^k: k ≥ 0 needs none, 0.5 one, 0.02 two.
  return std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
}

NiceAxis niceAxis(double lo, double hi, int max_intervals) {
  // Two at least: a range across zero needs one step each side of it.
  max_intervals = std::max(2, max_intervals);
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0;
    hi = 1;
  }
  if (hi < lo) std::swap(lo, hi);
  // A flat line: a range around it (10 % of its size, or ±1 around zero).
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double half = lo != 0 ? 0.1 * std::abs(lo) : 1.0;
    lo -= half;
    hi += half;
  }
  const double raw = (hi - lo) / max_intervals;
  double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  // The smallest of 1, 2, 5 × 10^k (k from the raw step's) whose multiples hold [lo, hi] in at
  // most max_intervals steps; a hair of tolerance so that 1000.0000001 is still 1000.
  for (;;) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double step = m * magnitude;
      const double tol = 1e-9 * step;
      const double k0 = std::floor((lo + tol) / step), k1 = std::ceil((hi - tol) / step);
      if (k1 - k0 <= max_intervals) {
        NiceAxis a;
        a.step = step;
        a.decimals = decimalsForStep(step);
        a.min = k0 * step;
        a.max = std::max(k1, k0 + 1) * step;
        return a;
      }
    }
    magnitude *= 10;
  }
}

NiceAxis followNiceAxis(const NiceAxis& current, bool current_valid, double lo, double hi,
                        int max_intervals, double min_margin) {
  const double span = hi - lo;
  if (current_valid && lo >= current.min && hi <= current.max &&
      span > 0.25 * (current.max - current.min))
    return current;
  const double margin = std::max(min_margin, 0.05 * span);
  return niceAxis(lo - margin, hi + margin, max_intervals);
}

void applyNiceAxis(QCategoryAxis& axis, const NiceAxis& nice) {
  applyNiceLabels(axis, nice);
  if (axis.min() != nice.min || axis.max() != nice.max) axis.setRange(nice.min, nice.max);
}

void applyNiceLabels(QCategoryAxis& axis, const NiceAxis& nice) {
  const QStringList labels = nice.labels();
  if (axis.categoriesLabels() != labels || axis.startValue() != nice.min) {
    for (const QString& label : axis.categoriesLabels()) axis.remove(label);
    // Labels on the tick values; the first category starts and ends at the range's start.
    axis.setLabelsPosition(QCategoryAxis::AxisLabelsPositionOnValue);
    axis.setStartValue(nice.min);
    const std::vector<double> ticks = nice.ticks();
    for (int k = 0; k < labels.size(); ++k)
      axis.append(labels[k], ticks[static_cast<std::size_t>(k)]);
  }
}

void applyNiceTicks(QValueAxis& axis, double step, int decimals) {
  if (axis.tickType() != QValueAxis::TicksDynamic) axis.setTickType(QValueAxis::TicksDynamic);
  if (axis.tickAnchor() != 0.0) axis.setTickAnchor(0.0);
  if (axis.tickInterval() != step) axis.setTickInterval(step);
  const QString format = QStringLiteral("%.%1f").arg(decimals);
  if (axis.labelFormat() != format) axis.setLabelFormat(format);
}

}  // namespace cdhm::widgets
