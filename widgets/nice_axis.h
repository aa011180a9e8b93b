#pragma once
// Round axes for the charts (the live chart, cdhm-plot): a range whose ends are whole multiples of
// a step of 1, 2 or 5 × 10^k, ticked at every step (0, 500, 1000 mm; 5, 10, 15 °), instead of Qt
// Charts' default of five ticks spread evenly over whatever range is set (1469.5, 2280.8, 3092.1).
// The arithmetic is pure; the two apply functions put a result on a Qt Charts axis.

#include <QString>
#include <QStringList>
#include <vector>

class QCategoryAxis;
class QValueAxis;

namespace cdhm::widgets {

/// A range [min, max] that is `intervals` steps of `step` long, both ends multiples of `step`.
struct NiceAxis {
  double min = 0, max = 1, step = 0.2;
  int decimals = 1;  ///< decimals that write every multiple of `step` exactly
  int intervals() const;
  /// The tick values min, min + step, …, max (each rounded to `decimals`).
  std::vector<double> ticks() const;
  /// The ticks as the axis writes them (never "-0.0": number_text.h).
  QStringList labels() const;
  bool operator==(const NiceAxis& o) const = default;
};

/// The nice step (1, 2 or 5 × 10^k) for about `span / max_intervals`: the smallest one with which
/// [lo, hi] fits in at most `max_intervals` steps between multiples of it.
NiceAxis niceAxis(double lo, double hi, int max_intervals = 6);

/// For an axis that follows live data: `current` while the data's [lo, hi] lies inside it and
/// spans more than a quarter of it (the range does not move with every new sample), else the nice
/// axis of [lo, hi] widened by 5 % of its span and at least `min_margin` on each side (room to
/// move before the next change). `current_valid` false: a first range.
NiceAxis followNiceAxis(const NiceAxis& current, bool current_valid, double lo, double hi,
                        int max_intervals, double min_margin);

/// Decimals that write every multiple of `step` (a 1/2/5 × 10^k step) exactly.
int decimalsForStep(double step);

/// Puts `nice` on `axis`: its range, and a label on every tick (a category per tick, labels on
/// the values). Changes nothing when the axis already shows `nice` (no relayout per frame).
void applyNiceAxis(QCategoryAxis& axis, const NiceAxis& nice);
/// The labels of `nice` alone, the axis' range left as it is (a zoomed range: its own labels).
void applyNiceLabels(QCategoryAxis& axis, const NiceAxis& nice);

/// Ticks of `axis` at every multiple of `step` (dynamic ticks anchored at 0, labels with
/// `decimals`), whatever its range: for a time axis whose range scrolls. Only what changed is set.
void applyNiceTicks(QValueAxis& axis, double step, int decimals);

}  // namespace cdhm::widgets
