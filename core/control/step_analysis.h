#pragma once
// Step and tracking figures of one angle's time series (the paper's future work is settling time).
// Pure functions over sampled data; angles in any one unit (the callers use degrees).

#include <optional>
#include <vector>

namespace cdhm::control {

/// One constant-target segment [begin, end) of a time series, after a change of target.
struct StepFigures {
  double t_start_s = 0;             ///< when the target changed
  double target = 0;                ///< the new target
  double initial = 0;               ///< the actual value when it changed
  std::optional<double> rise_time_s;      ///< 10 % → 90 % of the change (none if never reached)
  std::optional<double> settling_time_s;  ///< until it stays within `band` for the rest of the segment
  double overshoot = 0;             ///< beyond the target in the direction of the change (≥ 0)
  double steady_error = 0;          ///< |mean error| over the segment's last `tail_s`
  double final_value = 0;           ///< mean actual over the last `tail_s`
};

/// Analyses every segment of constant `desired` in which the target changed by more than `band`.
/// Samples must be in time order with equal sizes. `band` is the settling band (0.2° in
/// experiments.md); `tail_s` the window of the steady error.
std::vector<StepFigures> analyseSteps(const std::vector<double>& t_s, const std::vector<double>& desired,
                                      const std::vector<double>& actual, double band, double tail_s);

/// Root-mean-square of desired − actual over samples with t ≥ `from_s`.
double rmsError(const std::vector<double>& t_s, const std::vector<double>& desired,
                const std::vector<double>& actual, double from_s = 0.0);

}  // namespace cdhm::control
