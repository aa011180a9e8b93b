#pragma once
// Fitting one joint sensor's ADC mapping, counts = offset + gain · angle_deg, to (reference angle,
// ADC count) pairs by least squares, with outlier rejection and the checks that refuse a data set
// that cannot calibrate (docs/calibration.md). Eigen + std only.

#include <span>
#include <string>
#include <vector>

#include "core/model/arm_model.h"

namespace cdhm::calibration {

/// One pair: the joint's angle from the reference and the sensor's ADC count at that instant.
struct CalibrationPoint {
  double reference_deg = 0;
  double counts = 0;
  int pose = -1;  ///< which pose of a collection it was taken at (-1: not known)
};

/// Thresholds of the fit. The defaults suit the paper's 12-bit sensors (≈ 50 counts/°, 1 count
/// of noise: a good fit leaves ≈ 0.021° RMS).
struct FitOptions {
  int min_points = 10;                   ///< fewer (finite, off the rails) points: refused
  double min_span_deg = 5.0;             ///< reference angles spanning less: refused
  double min_gain_counts_per_deg = 1.0;  ///< |gain| below this: the counts do not follow the angle
  double outlier_k = 5.0;                ///< a point is an outlier beyond k · robust σ
  double min_sigma_counts = 0.5;         ///< floor of the robust σ (quantization alone is 0.29)
  int max_iterations = 20;               ///< of fit → reject → refit
  int max_count = 4095;                  ///< the ADC's top rail; points at 0 or here are rejected
  double max_residual_rms_deg = 0.05;    ///< above: flagged poor
  double max_rejected_fraction = 0.2;    ///< more outliers than this share: flagged poor
};

/// A point the fit left out.
struct RejectedPoint {
  int index = 0;  ///< into the points given
  CalibrationPoint point;
  double residual_counts = 0;  ///< against the final fit
  std::string reason;
};

enum class FitStatus {
  kUsable,   ///< fitted and within the thresholds
  kPoor,     ///< fitted, but flagged (see `flags`): never applied without an explicit override
  kRefused,  ///< the data cannot calibrate the sensor (see `refusal`): no mapping
};

/// The fit of one sensor.
struct SensorFit {
  int sensor = 0;  ///< index into the angle vector [α1, β1, α2, …]
  FitStatus status = FitStatus::kRefused;
  std::string refusal;             ///< why refused (status kRefused)
  std::vector<std::string> flags;  ///< why poor (status kPoor)
  model::SensorCalibration mapping;
  double gain_std_error = 0, offset_std_error = 0;  ///< 1σ standard errors of the estimates
  double residual_rms_counts = 0;
  double residual_rms_deg = 0;                ///< RMS angle error at the points used
  double max_error_deg = 0;                   ///< largest |angle error| at the points used
  double resolution_deg_per_count = 0;        ///< 1 / |gain|
  double span_min_deg = 0, span_max_deg = 0;  ///< of the points used
  int points_given = 0, points_used = 0;
  std::vector<RejectedPoint> rejected;

  bool usable() const { return status == FitStatus::kUsable; }
  /// Angle in degrees from counts through the fitted mapping.
  double angleDeg(double counts) const {
    return (counts - mapping.offset_counts) / mapping.gain_counts_per_deg;
  }
};

/// Fits sensor `sensor` to `points`:
/// 1. refuses a non-finite point (naming its index), then drops points at the ADC rails (0 or
///    max_count: the angle is beyond what the sensor reads) as rejected;
/// 2. refuses fewer than min_points, a reference span below min_span_deg, and constant counts;
/// 3. least squares on [1, angle] (Eigen), then repeatedly: robust σ = 1.4826 · median |residual|
///    of the inliers (at least min_sigma_counts), inliers = |residual| ≤ outlier_k · σ, refit,
///    until the inlier set no longer changes; every rejected point keeps its reason;
/// 4. refuses |gain| < min_gain_counts_per_deg (unplugged or stuck sensor) and too few inliers;
/// 5. flags poor a residual RMS above max_residual_rms_deg or more than max_rejected_fraction
///    of the points rejected.
SensorFit fitSensor(int sensor, std::span<const CalibrationPoint> points,
                    const FitOptions& options = {});

}  // namespace cdhm::calibration
