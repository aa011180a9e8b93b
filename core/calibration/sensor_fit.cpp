#include "core/calibration/sensor_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cdhm::calibration {
namespace {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0)
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
  return m;
}

struct Line {
  double offset = 0, gain = 0, offset_se = 0, gain_se = 0;
};

// Least squares of counts = offset + gain · angle over the points `use`, with the standard errors
// from σ² (AᵀA)⁻¹. Angles are centred first so that AᵀA stays well conditioned.
Line fitLine(std::span<const CalibrationPoint> points, const std::vector<int>& use) {
  const auto n = static_cast<Eigen::Index>(use.size());
  double mean_deg = 0;
  for (int k : use) mean_deg += points[static_cast<size_t>(k)].reference_deg;
  mean_deg /= static_cast<double>(n);
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const CalibrationPoint& p = points[static_cast<size_t>(use[static_cast<size_t>(i)])];
    A(i, 0) = 1.0;
    A(i, 1) = p.reference_deg - mean_deg;
    b[i] = p.counts;
  }
  const Eigen::Vector2d x = A.colPivHouseholderQr().solve(b);
  Line l;
  l.gain = x[1];
  l.offset = x[0] - x[1] * mean_deg;
  // Standard errors of (offset, gain) at angle 0, from the centred covariance.
  const double dof = std::max<double>(1.0, static_cast<double>(n) - 2.0);
  const double s2 = (A * x - b).squaredNorm() / dof;
  const Eigen::Matrix2d cov = s2 * (A.transpose() * A).inverse();
  l.gain_se = std::sqrt(cov(1, 1));
  l.offset_se = std::sqrt(cov(0, 0) + mean_deg * mean_deg * cov(1, 1) - 2.0 * mean_deg * cov(0, 1));
  return l;
}

// A robust first line (Theil–Sen: the median of the pairwise slopes, then the median intercept)
// over at most 150 evenly spread points, so that a fifth of glitches cannot pull the first
// residuals. Pairs closer than a twentieth of the span (the samples of one pose) are skipped.
Line robustLine(std::span<const CalibrationPoint> points, const std::vector<int>& use,
                double span_deg) {
  std::vector<int> sub;
  const size_t m = std::min<size_t>(use.size(), 150);
  for (size_t i = 0; i < m; ++i) sub.push_back(use[i * use.size() / m]);
  std::vector<double> slopes;
  for (size_t i = 0; i < sub.size(); ++i)
    for (size_t j = i + 1; j < sub.size(); ++j) {
      const CalibrationPoint& a = points[static_cast<size_t>(sub[i])];
      const CalibrationPoint& b = points[static_cast<size_t>(sub[j])];
      const double d = b.reference_deg - a.reference_deg;
      if (std::abs(d) >= 0.05 * span_deg) slopes.push_back((b.counts - a.counts) / d);
    }
  Line l;
  l.gain = median(slopes);
  std::vector<double> intercepts;
  for (int k : use)
    intercepts.push_back(points[static_cast<size_t>(k)].counts -
                         l.gain * points[static_cast<size_t>(k)].reference_deg);
  l.offset = median(intercepts);
  return l;
}

SensorFit refuse(SensorFit f, std::string why) {
  f.status = FitStatus::kRefused;
  f.refusal = std::move(why);
  return f;
}

}  // namespace

SensorFit fitSensor(int sensor, std::span<const CalibrationPoint> points, const FitOptions& o) {
  SensorFit f;
  f.sensor = sensor;
  f.points_given = static_cast<int>(points.size());
  // 1. Every point must be a number.
  for (size_t k = 0; k < points.size(); ++k) {
    if (!std::isfinite(points[k].reference_deg))
      return refuse(f, "point " + std::to_string(k + 1) +
                           ": the reference angle is not a number (" +
                           fmt("%g", points[k].reference_deg) + ")");
    if (!std::isfinite(points[k].counts))
      return refuse(f, "point " + std::to_string(k + 1) + ": the count is not a number (" +
                           fmt("%g", points[k].counts) + ")");
  }
  // 2. Enough points, over enough of the range, and counts that move at all.
  if (f.points_given < o.min_points)
    return refuse(f, "too few points: " + std::to_string(f.points_given) + " (at least " +
                         std::to_string(o.min_points) + " needed)");
  const auto [lo, hi] = std::minmax_element(
      points.begin(), points.end(),
      [](const auto& a, const auto& b) { return a.reference_deg < b.reference_deg; });
  if (hi->reference_deg - lo->reference_deg < o.min_span_deg)
    return refuse(f, "the reference angles span only " +
                         fmt("%.3g", hi->reference_deg - lo->reference_deg) + "° (at least " +
                         fmt("%g", o.min_span_deg) + "° needed): move the joint across its range");
  const bool constant = std::all_of(points.begin(), points.end(),
                                    [&](const auto& p) { return p.counts == points[0].counts; });
  if (constant)
    return refuse(f, "the counts do not change (all " + std::to_string(f.points_given) +
                         " points read " + fmt("%g", points[0].counts) +
                         ") while the reference spans " +
                         fmt("%.3g", hi->reference_deg - lo->reference_deg) +
                         "°: the sensor is unplugged or stuck");
  // Points at the ADC rails say only that the angle is beyond the sensor's range.
  std::vector<int> candidates;
  std::vector<RejectedPoint> rails;
  for (size_t k = 0; k < points.size(); ++k) {
    const double c = points[k].counts;
    if (o.max_count > 0 && (c <= 0.0 || c >= o.max_count)) {
      rails.push_back({static_cast<int>(k), points[k], 0.0,
                       "at the ADC rail (" + fmt("%g", c) +
                           " counts): the angle is beyond what the sensor reads"});
    } else {
      candidates.push_back(static_cast<int>(k));
    }
  }
  if (static_cast<int>(candidates.size()) < o.min_points)
    return refuse(f, "only " + std::to_string(candidates.size()) + " of " +
                         std::to_string(f.points_given) +
                         " points are off the ADC rails (at least " + std::to_string(o.min_points) +
                         " needed): the sensor is saturated, unplugged or shorted");

  // 3. A robust first line; then fit, reject beyond k robust σ, refit, until the inliers no longer
  // change.
  std::vector<int> inliers = candidates;
  Line line = robustLine(points, candidates, hi->reference_deg - lo->reference_deg);
  double sigma = o.min_sigma_counts;
  std::vector<double> residual(points.size(), 0.0);
  for (int it = 0; it < o.max_iterations; ++it) {
    if (static_cast<int>(inliers.size()) < 2) break;
    if (it > 0) line = fitLine(points, inliers);
    for (int k : candidates)
      residual[static_cast<size_t>(k)] =
          points[static_cast<size_t>(k)].counts -
          (line.offset + line.gain * points[static_cast<size_t>(k)].reference_deg);
    std::vector<double> abs_in;
    for (int k : inliers) abs_in.push_back(std::abs(residual[static_cast<size_t>(k)]));
    sigma = std::max(o.min_sigma_counts, 1.4826 * median(abs_in));
    std::vector<int> next;
    for (int k : candidates)
      if (std::abs(residual[static_cast<size_t>(k)]) <= o.outlier_k * sigma) next.push_back(k);
    if (next == inliers) break;
    inliers = std::move(next);
  }
  if (static_cast<int>(inliers.size()) >= 2) {
    line = fitLine(points, inliers);
    for (int k : candidates)
      residual[static_cast<size_t>(k)] =
          points[static_cast<size_t>(k)].counts -
          (line.offset + line.gain * points[static_cast<size_t>(k)].reference_deg);
  }
  f.mapping = {line.gain, line.offset};
  f.gain_std_error = line.gain_se;
  f.offset_std_error = line.offset_se;

  // Every rejected point with its reason: the rails, then the outliers in input order.
  f.rejected = rails;
  {
    std::vector<bool> in(points.size(), false);
    for (int k : inliers) in[static_cast<size_t>(k)] = true;
    for (int k : candidates) {
      if (in[static_cast<size_t>(k)]) continue;
      const double r = residual[static_cast<size_t>(k)];
      std::string why = "outlier: residual " + fmt("%+.1f", r) + " counts";
      if (std::abs(line.gain) > 0) why += " (" + fmt("%+.3f", r / std::abs(line.gain)) + "°)";
      why += " beyond " + fmt("%g", o.outlier_k) + " x robust sigma (" + fmt("%.2f", sigma) +
             " counts)";
      f.rejected.push_back({k, points[static_cast<size_t>(k)], r, why});
    }
    std::sort(f.rejected.begin(), f.rejected.end(),
              [](const auto& a, const auto& b) { return a.index < b.index; });
  }
  f.points_used = static_cast<int>(inliers.size());

  // 4. A sensor whose counts do not follow the angle cannot be calibrated.
  if (!(std::abs(line.gain) >= o.min_gain_counts_per_deg))
    return refuse(f, "the counts do not follow the angle (gain " + fmt("%.3g", line.gain) +
                         " counts/°, at least " + fmt("%g", o.min_gain_counts_per_deg) +
                         " needed): the sensor is unplugged or stuck");
  if (f.points_used < o.min_points)
    return refuse(f, "only " + std::to_string(f.points_used) +
                         " points left after rejecting outliers (at least " +
                         std::to_string(o.min_points) + " needed)");
  double ss = 0, max_abs = 0, span_lo = 1e300, span_hi = -1e300;
  for (int k : inliers) {
    const double r = residual[static_cast<size_t>(k)];
    ss += r * r;
    max_abs = std::max(max_abs, std::abs(r));
    span_lo = std::min(span_lo, points[static_cast<size_t>(k)].reference_deg);
    span_hi = std::max(span_hi, points[static_cast<size_t>(k)].reference_deg);
  }
  f.span_min_deg = span_lo;
  f.span_max_deg = span_hi;
  if (span_hi - span_lo < o.min_span_deg)
    return refuse(f, "the points left after rejecting outliers span only " +
                         fmt("%.3g", span_hi - span_lo) + "° (at least " +
                         fmt("%g", o.min_span_deg) + "° needed)");
  const double g = std::abs(line.gain);
  f.residual_rms_counts = std::sqrt(ss / f.points_used);
  f.residual_rms_deg = f.residual_rms_counts / g;
  f.max_error_deg = max_abs / g;
  f.resolution_deg_per_count = 1.0 / g;

  // 5. Fitted; poor if the fit leaves too much or had to leave out too much.
  if (f.residual_rms_deg > o.max_residual_rms_deg)
    f.flags.push_back("residual RMS " + fmt("%.3f", f.residual_rms_deg) + "° above the " +
                      fmt("%g", o.max_residual_rms_deg) + "° threshold");
  const double rejected_share = static_cast<double>(f.rejected.size()) / f.points_given;
  if (rejected_share > o.max_rejected_fraction)
    f.flags.push_back(fmt("%.0f", 100.0 * rejected_share) +
                      " % of the points rejected (more than " +
                      fmt("%.0f", 100.0 * o.max_rejected_fraction) + " %)");
  f.status = f.flags.empty() ? FitStatus::kUsable : FitStatus::kPoor;
  return f;
}

}  // namespace cdhm::calibration
