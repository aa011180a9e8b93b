#pragma once
// The Arm on the in-process simulated arm (core/sim): the console's default and the tests'.

#include <memory>

#include "core/hw/arm.h"
#include "core/model/kinematics.h"
#include "core/sim/arm_simulator.h"

namespace cdhm::sim {

/// Reading at time t advances the physics to t first, so lockstep (t = simulated time) and
/// real-time pacing (t = wall-clock time since start) are the same code.
class SimulatedArm : public hw::Arm {
 public:
  /// `environment` (may be null) is kept: the arm touches its solids.
  explicit SimulatedArm(const model::ArmModel& model, std::shared_ptr<const env::Environment> environment = nullptr);
  bool connect(std::string& error) override;
  void read(double t_s, hw::ArmReading& out) override;
  void write(double t_s, const hw::ArmCommand& command) override;
  const hw::ArmTruth* truth() const override { return &m_truth; }
  hw::ArmCapabilities capabilities() const override { return {.measures_tension = true, .ground_truth = true}; }
  void startExperimentClock(double t_s) override { m_sim.setFaultOrigin(t_s); }
  sim::ArmSimulator& simulator() { return m_sim; }

 private:
  const model::ArmModel& m_arm;
  std::shared_ptr<const env::Environment> m_env;
  sim::ArmSimulator m_sim;
  hw::ArmTruth m_truth;
  model::ArmPose m_pose;
};

}  // namespace cdhm::sim
