#pragma once
// A joint-angle potentiometer through its amplifier, the board's low-pass filter and a 12-bit ADC.

#include <random>

#include "core/model/arm_model.h"

namespace cdhm::sim {

/// counts = round(offset + gain · filtered angle [deg] + noise), clamped to the ADC range. The
/// filter is first order at the board's cutoff, run at the physics rate; the noise is Gaussian,
/// added at the sample instant (the SYNC).
class Potentiometer {
 public:
  Potentiometer() = default;
  Potentiometer(model::SensorCalibration truth, double cutoff_hz, double noise_counts, int max_count);

  /// Advances the analogue filter by dt with the true angle. Real-time safe.
  void track(double angle_rad, double dt_s);
  /// Resets the filter to a settled `angle_rad`.
  void reset(double angle_rad);
  /// One ADC conversion.
  int sample(std::mt19937& rng);

  const model::SensorCalibration& truth() const { return m_truth; }

 private:
  model::SensorCalibration m_truth;
  double m_cutoff_hz = 40, m_noise = 1;
  int m_max = 4095;
  double m_filtered_deg = 0;
  std::normal_distribution<double> m_gauss{0.0, 1.0};
};

}  // namespace cdhm::sim
