#include "app/armsim/simulator_plant.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cdhm::armsim {

SimulatorPlant::SimulatorPlant(const model::ArmModel& arm, const can::BusMap& map, const env::Environment* environment)
    : m_arm(arm), m_map(map), m_sim(arm, environment), m_enabled(map.drives.size(), false) {
  m_position.setZero(arm.cables());
  m_sim.motorPositions(m_position);
  m_setpoint = m_position;
  m_sensors.setZero(arm.angles());
  m_current_A.setZero(arm.cables());
  m_feed_setpoint = m_sim.feedPosition();
}

double SimulatorPlant::countsPerMetre(int drive) const {
  return m_map.drives[static_cast<std::size_t>(drive)].isFeed() ? m_arm.feed.counts_per_m
                                                                : m_arm.motors.countsPerMetre();
}

void SimulatorPlant::advanceAndSample(double t_s, std::vector<std::int32_t>& drive_counts,
                                      std::vector<std::uint16_t>& sensor_counts) {
  m_sim.setMotorSetpoints(m_setpoint);
  m_sim.setFeedSetpoint(m_feed_setpoint);
  m_sim.advanceTo(t_s);
  m_sim.motorPositions(m_position);
  for (std::size_t i = 0; i < m_map.drives.size(); ++i) {
    const can::DriveSpec& d = m_map.drives[i];
    const double m = d.isFeed() ? m_sim.feedPosition() : m_position[d.cable];
    drive_counts[i] =
        static_cast<std::int32_t>(std::llround(m * countsPerMetre(static_cast<int>(i))));
  }
  m_sim.motorCurrents(m_current_A);
  if (m_truth) {
    std::fprintf(m_truth, "%.4f", t_s);
    for (int j = 0; j < m_arm.cables(); ++j) std::fprintf(m_truth, ",%.3f", m_sim.physics().tensions()[j]);
    for (int k = 0; k < m_arm.angles(); ++k) std::fprintf(m_truth, ",%.4f", m_sim.physics().angles()[k] * 180.0 / std::numbers::pi);
    for (int j = 0; j < m_arm.cables(); ++j) std::fprintf(m_truth, ",%.0f", 1e3 * m_current_A[j]);
    std::fputc('\n', m_truth);
    if (++m_truth_rows % 10 == 0) std::fflush(m_truth);
  }
  m_sim.sampleSensors(m_sensors);
  for (std::size_t k = 0;
       k < sensor_counts.size() && static_cast<Eigen::Index>(k) < m_sensors.size(); ++k)
    sensor_counts[k] =
        static_cast<std::uint16_t>(std::clamp(m_sensors[static_cast<Eigen::Index>(k)], 0, 0xFFFF));
}

void SimulatorPlant::actuate(int drive, bool enabled, std::int32_t demand_counts) {
  const can::DriveSpec& d = m_map.drives[static_cast<std::size_t>(drive)];
  const double cpm = countsPerMetre(drive);
  const bool was = m_enabled[static_cast<std::size_t>(drive)];
  m_enabled[static_cast<std::size_t>(drive)] = enabled;
  if (enabled) {
    (d.isFeed() ? m_feed_setpoint : m_setpoint[d.cable]) = demand_counts / cpm;
  } else if (was) {
    // Disabled: the motor holds where it is now.
    if (d.isFeed()) {
      m_feed_setpoint = m_sim.feedPosition();
    } else {
      m_sim.motorPositions(m_position);
      m_setpoint[d.cable] = m_position[d.cable];
    }
  }
}

void SimulatorPlant::writeTruthTo(std::FILE* file) {
  m_truth = file;
  if (!m_truth) return;
  std::fputs("t_s", m_truth);
  for (int j = 1; j <= m_arm.cables(); ++j) std::fprintf(m_truth, ",tension_N_%d", j);
  for (int i = 1; i <= m_arm.joints(); ++i) std::fprintf(m_truth, ",alpha_deg_%d,beta_deg_%d", i, i);
  for (int j = 1; j <= m_arm.cables(); ++j) std::fprintf(m_truth, ",current_mA_%d", j);
  std::fputc('\n', m_truth);
  std::fflush(m_truth);
}

std::int16_t SimulatorPlant::motorCurrent_mA(int drive) const {
  const can::DriveSpec& d = m_map.drives[static_cast<std::size_t>(drive)];
  if (d.isFeed()) return 0;
  return static_cast<std::int16_t>(std::clamp(std::lround(1e3 * m_current_A[d.cable]), -32768L, 32767L));
}

bool SimulatorPlant::blocked(int drive) const {
  if (!m_map.drives[static_cast<std::size_t>(drive)].isFeed() || !m_enabled[static_cast<std::size_t>(drive)])
    return false;
  const double x = m_sim.feedPosition(), tol = 1e-4;
  return (m_feed_setpoint < m_arm.feed.travel_min_m - tol && x <= m_arm.feed.travel_min_m + tol) ||
         (m_feed_setpoint > m_arm.feed.travel_max_m + tol && x >= m_arm.feed.travel_max_m - tol);
}

std::uint8_t SimulatorPlant::limitSwitches(int drive) const {
  if (!m_map.drives[static_cast<std::size_t>(drive)].isFeed()) return 0;
  const double x = m_sim.feedPosition();
  return static_cast<std::uint8_t>((x <= m_arm.feed.travel_min_m + 0.001 ? 1 : 0) |
                                   (x >= m_arm.feed.travel_max_m - 0.001 ? 2 : 0));
}

}  // namespace cdhm::armsim
