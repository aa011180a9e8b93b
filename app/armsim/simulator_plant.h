#pragma once
// The simulated arm of core/sim as the plant of emulated CAN nodes: the drives' encoders are its
// motor and feed positions in counts (the arm file's counts per metre), the boards' channels its
// potentiometers' ADC counts, the cable drives' currents its cables' tensions through the motors
// (motors.current); an enabled drive's demand becomes the motor setpoint, a disabled drive holds
// its motor where it is (its holding brake).

#include <Eigen/Core>
#include <cstdio>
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
  /// A cable drive's motor current: its cable's true tension through the simulated motor
  /// (ArmSimulator::motorCurrents); the feed's: none modelled (0) unless held against a stop.
  std::int16_t motorCurrent_mA(int drive) const override;

  sim::ArmSimulator& simulator() { return m_sim; }
  /// Writes the truth to `file` (kept open by the caller) from now on, a CSV row per SYNC cycle:
  /// t_s, tension_N_1.. (true), angle_deg_1.. ([α1, β1, …], true), current_mA_1.. (what the
  /// drives read); flushed every tenth row, so a test reads it while the run goes on.
  void writeTruthTo(std::FILE* file);
  /// Counts per metre of drive `drive` (a cable's or the feed's).
  double countsPerMetre(int drive) const;

 private:
  const model::ArmModel& m_arm;
  const can::BusMap& m_map;
  sim::ArmSimulator m_sim;
  Eigen::VectorXd m_position, m_setpoint, m_current_A;
  Eigen::VectorXi m_sensors;
  double m_feed_setpoint = 0;
  std::vector<bool> m_enabled;
  std::FILE* m_truth = nullptr;
  long m_truth_rows = 0;
};

}  // namespace cdhm::armsim
