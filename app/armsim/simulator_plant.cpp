#include "app/armsim/simulator_plant.h"

#include <algorithm>
#include <cmath>

namespace cdhm::armsim {

SimulatorPlant::SimulatorPlant(const model::ArmModel& arm, const can::BusMap& map, const env::Environment* environment)
    : m_arm(arm), m_map(map), m_sim(arm, environment), m_enabled(map.drives.size(), false) {
  m_position.setZero(arm.cables());
  m_sim.motorPositions(m_position);
  m_setpoint = m_position;
  m_sensors.setZero(arm.angles());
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
