#pragma once
// A trapezoidal feed motion: from rest at f_start to rest at f_end, accelerating and braking at the
// acceleration limit and cruising at the speed limit (a triangle when the distance is too short to
// reach it). Time t = 0 is the start; before it the feed is at f_start, after duration() at f_end.

namespace cdhm::planning {

class FeedProfile {
 public:
  /// Throws std::invalid_argument unless the positions are finite and both limits finite and > 0.
  FeedProfile(double start_m, double end_m, double max_speed_m_s, double max_accel_m_s2);

  /// Feed position at time `t_s`, in m.
  double position(double t_s) const;
  /// Feed speed at `t_s` (signed, negative when end < start), in m/s.
  double velocity(double t_s) const;
  /// Feed acceleration at `t_s` (signed), in m/s².
  double acceleration(double t_s) const;
  /// Total time from start to end, in s (0 when start = end).
  double duration() const { return m_duration_s; }
  /// Highest speed reached, in m/s (≤ the speed limit).
  double peakSpeed() const { return m_peak_speed_m_s; }
  double start() const { return m_start_m; }
  double end() const { return m_end_m; }

 private:
  double m_start_m = 0;
  double m_end_m = 0;
  double m_direction = 1;   // +1 or −1
  double m_accel_m_s2 = 0;  // the limit
  double m_peak_speed_m_s = 0;
  double m_ramp_s = 0;    // duration of each of the two ramps
  double m_cruise_s = 0;  // duration at peak speed
  double m_duration_s = 0;
};

}  // namespace cdhm::planning
