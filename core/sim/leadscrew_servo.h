#pragma once
// A position-servo leadscrew axis: first-order lag toward the setpoint, saturated at the speed
// limit and stopped at the travel ends. Not back-drivable: nothing but the setpoint moves it.

namespace cdhm::sim {

class LeadscrewServo {
 public:
  LeadscrewServo() = default;
  LeadscrewServo(double time_constant_s, double max_speed_m_s, double travel_min_m, double travel_max_m);

  /// Advances by dt toward `setpoint_m`. Real-time safe.
  void step(double setpoint_m, double dt_s);
  /// Places the axis at rest (power-on position).
  void reset(double position_m);

  double position() const { return m_position; }  ///< m
  double velocity() const { return m_velocity; }  ///< m/s

 private:
  double m_tau = 0.02, m_vmax = 0.01, m_min = -1, m_max = 1;
  double m_position = 0, m_velocity = 0;
};

}  // namespace cdhm::sim
