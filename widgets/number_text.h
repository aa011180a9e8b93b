#pragma once
// Numbers as the panels write them: fixed decimals, never a negative zero ("-0.0" for a tiny
// negative value rounded away is "0.0": nothing on screen is below zero that reads as zero).

#include <QString>

namespace cdhm::widgets {

/// `value` with `decimals` decimals ('f'), without the minus sign where every written digit is
/// zero. NaN and infinities as QString::number writes them.
QString fixedText(double value, int decimals);

/// fixedText(value, 1): the gauges, readouts and overlays that show one decimal.
inline QString oneDecimal(double value) { return fixedText(value, 1); }

}  // namespace cdhm::widgets
