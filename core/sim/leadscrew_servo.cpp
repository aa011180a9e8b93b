#include "core/sim/leadscrew_servo.h"

#include <algorithm>

namespace cdhm::sim {

LeadscrewServo::LeadscrewServo(double time_constant_s, double max_speed_m_s, double travel_min_m,
                               double travel_max_m)
    : m_tau(time_constant_s), m_vmax(max_speed_m_s), m_min(travel_min_m), m_max(travel_max_m) {}

void LeadscrewServo::reset(double position_m) {
  m_position = std::clamp(position_m, m_min, m_max);
  m_velocity = 0.0;
}

void LeadscrewServo::step(double setpoint_m, double dt_s) {
  // First-order lag, saturated: v = clamp((x_sp − x)/τ, ±v_max); never beyond one step's error.
  const double error = setpoint_m - m_position;
  double v = std::clamp(error / std::max(m_tau, dt_s), -m_vmax, m_vmax);
  double next = std::clamp(m_position + v * dt_s, m_min, m_max);
  m_velocity = (next - m_position) / dt_s;
  m_position = next;
}

}  // namespace cdhm::sim
