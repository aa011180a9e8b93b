#pragma once
// The simulated arm of core/sim as the plant of emulated CAN nodes: the drives' encoders are its
// motor and feed positions in counts (the arm file's counts per metre), the boards' channels its
// potentiometers' ADC counts; an enabled drive's demand becomes the motor setpoint, a disabled
// drive holds its motor where it is (a leadscrew is not back-drivable).

#include <Eigen/Core>
#include <vector>

#include "core/can/bus_map.h"
#include "core/can/emulation/node_set.h"
#include "core/model/arm_model.h"
#include "core/sim/arm_simulator.h"

namespace cdhm::armsim {

class SimulatorPlant : public can::emulation::Plant {
 public:
  /// With an environment (kept by the caller) the simulated links touch its solids.
  SimulatorPlant(const model::ArmModel& arm, const can::BusMap& map, const env::Environment* environment = nullptr);

  void advanceAndSample(double t_s, std::vector<std::int32_t>& drive_counts,
                        std::vector<std::uint16_t>& sensor_counts) override;
  void actuate(int drive, bool enabled, std::int32_t demand_counts) override;
  /// The feed held against the end of its travel (the leadscrew servo stops there).
  bool blocked(int drive) const override;
  /// The feed's limit switches: closed within 1 mm of either end of the travel.
  std::uint8_t limitSwitches(int drive) const override;

  sim::ArmSimulator& simulator() { return m_sim; }
  /// Counts per metre of drive `drive` (a cable's or the feed's).
  double countsPerMetre(int drive) const;

 private:
  const model::ArmModel& m_arm;
  const can::BusMap& m_map;
  sim::ArmSimulator m_sim;
  Eigen::VectorXd m_position, m_setpoint;
  Eigen::VectorXi m_sensors;
  double m_feed_setpoint = 0;
  std::vector<bool> m_enabled;
};

}  // namespace cdhm::armsim
