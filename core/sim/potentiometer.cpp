#include "core/sim/potentiometer.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cdhm::sim {

Potentiometer::Potentiometer(model::SensorCalibration truth, double cutoff_hz, double noise_counts,
                             int max_count)
    : m_truth(truth), m_cutoff_hz(cutoff_hz), m_noise(noise_counts), m_max(max_count) {}

void Potentiometer::reset(double angle_rad) { m_filtered_deg = angle_rad * 180.0 / std::numbers::pi; }

void Potentiometer::track(double angle_rad, double dt_s) {
  // Exact discretisation of the first-order filter for a constant input over dt.
  const double a = 1.0 - std::exp(-2.0 * std::numbers::pi * m_cutoff_hz * dt_s);
  m_filtered_deg += a * (angle_rad * 180.0 / std::numbers::pi - m_filtered_deg);
}

int Potentiometer::sample(std::mt19937& rng) {
  const double analogue = m_truth.offset_counts + m_truth.gain_counts_per_deg * m_filtered_deg + m_noise * m_gauss(rng);
  return static_cast<int>(std::clamp(std::lround(analogue), 0L, static_cast<long>(m_max)));
}

}  // namespace cdhm::sim
