#include "core/planning/feed_profile.h"

#include <cmath>
#include <stdexcept>

namespace cdhm::planning {

FeedProfile::FeedProfile(double start_m, double end_m, double max_speed_m_s, double max_accel_m_s2)
    : m_start_m(start_m), m_end_m(end_m), m_accel_m_s2(max_accel_m_s2) {
  if (!std::isfinite(start_m) || !std::isfinite(end_m))
    throw std::invalid_argument("FeedProfile: start and end must be finite");
  if (!(max_speed_m_s > 0.0) || !std::isfinite(max_speed_m_s) || !(max_accel_m_s2 > 0.0) ||
      !std::isfinite(max_accel_m_s2))
    throw std::invalid_argument(
        "FeedProfile: speed and acceleration limits must be finite and > 0");
  const double distance = std::abs(end_m - start_m);
  m_direction = end_m >= start_m ? 1.0 : -1.0;
  // Trapezoid if the two ramps to full speed fit into the distance, else a triangle.
  const double ramps_distance = max_speed_m_s * max_speed_m_s / max_accel_m_s2;
  if (distance >= ramps_distance) {
    m_peak_speed_m_s = max_speed_m_s;
    m_ramp_s = max_speed_m_s / max_accel_m_s2;
    m_cruise_s = (distance - ramps_distance) / max_speed_m_s;
  } else {
    m_peak_speed_m_s = std::sqrt(distance * max_accel_m_s2);
    m_ramp_s = m_peak_speed_m_s / max_accel_m_s2;
    m_cruise_s = 0.0;
  }
  m_duration_s = 2.0 * m_ramp_s + m_cruise_s;
}

double FeedProfile::position(double t_s) const {
  if (t_s <= 0.0) return m_start_m;
  if (t_s >= m_duration_s) return m_end_m;
  const double a = m_accel_m_s2, v = m_peak_speed_m_s;
  double travelled;
  if (t_s < m_ramp_s) {
    travelled = 0.5 * a * t_s * t_s;
  } else if (t_s < m_ramp_s + m_cruise_s) {
    travelled = 0.5 * v * m_ramp_s + v * (t_s - m_ramp_s);
  } else {
    const double left = m_duration_s - t_s;  // time to go: braking mirrors the start
    travelled = std::abs(m_end_m - m_start_m) - 0.5 * a * left * left;
  }
  return m_start_m + m_direction * travelled;
}

double FeedProfile::velocity(double t_s) const {
  if (t_s <= 0.0 || t_s >= m_duration_s) return 0.0;
  double speed;
  if (t_s < m_ramp_s)
    speed = m_accel_m_s2 * t_s;
  else if (t_s < m_ramp_s + m_cruise_s)
    speed = m_peak_speed_m_s;
  else
    speed = m_accel_m_s2 * (m_duration_s - t_s);
  return m_direction * speed;
}

double FeedProfile::acceleration(double t_s) const {
  if (t_s <= 0.0 || t_s >= m_duration_s) return 0.0;
  if (t_s < m_ramp_s) return m_direction * m_accel_m_s2;
  if (t_s < m_ramp_s + m_cruise_s) return 0.0;
  return -m_direction * m_accel_m_s2;
}

}  // namespace cdhm::planning
