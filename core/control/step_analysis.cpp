#include "core/control/step_analysis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cdhm::control {

std::vector<StepFigures> analyseSteps(const std::vector<double>& t, const std::vector<double>& desired,
                                      const std::vector<double>& actual, double band, double tail_s) {
  if (t.size() != desired.size() || t.size() != actual.size())
    throw std::invalid_argument("analyseSteps: time, desired and actual must have equal sizes");
  std::vector<StepFigures> out;
  const size_t n = t.size();
  size_t begin = 0;
  while (begin < n) {
    // The segment of constant target starting at `begin`.
    size_t end = begin + 1;
    while (end < n && desired[end] == desired[begin]) ++end;
    const double previous_target = begin > 0 ? desired[begin - 1] : actual[begin];
    const double change = desired[begin] - previous_target;
    if (begin > 0 && std::abs(change) > band) {
      StepFigures f;
      f.t_start_s = t[begin];
      f.target = desired[begin];
      f.initial = actual[begin];
      const double sign = change > 0 ? 1.0 : -1.0;
      const double span = f.target - f.initial;
      // Rise time 10 % → 90 % of the change actually required.
      std::optional<double> t10, t90;
      double peak = -1e300;
      for (size_t k = begin; k < end; ++k) {
        const double progress = span != 0.0 ? (actual[k] - f.initial) / span : 1.0;
        if (!t10 && progress >= 0.1) t10 = t[k];
        if (!t90 && progress >= 0.9) t90 = t[k];
        peak = std::max(peak, sign * (actual[k] - f.target));
      }
      if (t10 && t90) f.rise_time_s = *t90 - *t10;
      f.overshoot = std::max(0.0, peak);
      // Settling: the last sample outside the band, then in it to the end of the segment.
      size_t last_out = end;
      for (size_t k = end; k-- > begin;) {
        if (std::abs(actual[k] - f.target) > band) {
          last_out = k;
          break;
        }
      }
      if (last_out == end) f.settling_time_s = 0.0;
      else if (last_out + 1 < end) f.settling_time_s = t[last_out + 1] - f.t_start_s;
      // Steady error and final value over the tail of the segment.
      const double tail_from = t[end - 1] - tail_s;
      double sum = 0;
      int count = 0;
      for (size_t k = begin; k < end; ++k)
        if (t[k] >= tail_from) {
          sum += actual[k];
          ++count;
        }
      f.final_value = count ? sum / count : actual[end - 1];
      f.steady_error = std::abs(f.final_value - f.target);
      out.push_back(f);
    }
    begin = end;
  }
  return out;
}

double rmsError(const std::vector<double>& t, const std::vector<double>& desired,
                const std::vector<double>& actual, double from_s) {
  double sum = 0;
  size_t count = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < from_s) continue;
    const double e = desired[k] - actual[k];
    sum += e * e;
    ++count;
  }
  return count ? std::sqrt(sum / count) : 0.0;
}

}  // namespace cdhm::control
