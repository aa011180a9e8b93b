#include "widgets/number_text.h"

namespace cdhm::widgets {

QString fixedText(double value, int decimals) {
  QString text = QString::number(value, 'f', decimals);
  // "-0.0", "-0.00", "-0": the value rounded to zero at these decimals; it is written as zero.
  if (text.startsWith(QLatin1Char('-'))) {
    bool all_zero = true;
    for (qsizetype k = 1; k < text.size() && all_zero; ++k)
      all_zero = text[k] == QLatin1Char('0') || text[k] == QLatin1Char('.');
    if (all_zero) text.remove(0, 1);
  }
  return text;
}

}  // namespace cdhm::widgets
