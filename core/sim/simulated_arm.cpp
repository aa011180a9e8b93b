#include "core/sim/simulated_arm.h"

#include <cstdio>
#include <stdexcept>

#include "core/model/kinematics.h"
#include "core/sim/simulated_arm_factory.h"

static_assert(cdhm::sim::ArmPhysics::kPushSolid == cdhm::hw::ArmTruth::kPushed, "one mark for a pushed link");

namespace cdhm::sim {

hw::ArmFactory simulatedArmFactory(std::shared_ptr<const env::Environment> environment) {
  return [environment](const model::ArmModel& m) -> std::unique_ptr<hw::Arm> {
    return std::make_unique<SimulatedArm>(m, environment);
  };
}

std::string simulationRefusal(const model::ArmModel& arm) {
  try {
    const ArmPhysics physics(arm);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

SimulatedArm::SimulatedArm(const model::ArmModel& model, std::shared_ptr<const env::Environment> environment)
    : m_arm(model), m_env(std::move(environment)), m_sim(model, m_env.get()) {
  m_truth.angles_rad.setZero(model.angles());
  m_truth.tension_N.setZero(model.cables());
  m_truth.stretch_m.setZero(model.cables());
  m_truth.angle_rates_rad_s.setZero(model.angles());
  for (int s = 0; s < model.angles(); ++s) m_truth.sensors.push_back(m_sim.sensorTruth(s));
  m_truth.link_contact_force_N.setZero(model.joints() + 1);
  m_truth.link_contact_solid.assign(static_cast<std::size_t>(model.joints() + 1), -1);
  m_pose.resize(model.joints());
}

bool SimulatedArm::connect(std::string&) { return true; }

void SimulatedArm::read(double t_s, hw::ArmReading& out) {
  m_sim.advanceTo(t_s);
  out.t_s = t_s;
  m_sim.sampleSensors(out.sensor_counts);
  // Counts to angles through the arm file's calibration, as the real sensor boards' readings are.
  for (int k = 0; k < m_arm.angles(); ++k)
    out.angles_rad[k] = model::countsToAngleRad(m_arm.sensors.calibration[k], out.sensor_counts[k]);
  m_sim.motorPositions(out.motor_m);
  out.feed_m = m_sim.feedPosition();
  out.tension_N = m_sim.physics().tensions();
  out.fault = {};
  if (m_sim.physics().unstableAt() >= 0.0) {
    // Latched: a simulation that blew up is not an arm any more (connect anew).
    out.fault.kind = hw::ArmFault::Kind::kOther;
    out.fault.reconnect = true;
    std::snprintf(out.fault.text.data(), out.fault.text.size(),
                  "simulation unstable at %.3f s (MuJoCo: bad acceleration, DOF %d) on a %g s physics step",
                  m_sim.physics().unstableAt(), m_sim.physics().unstableDof(), m_sim.physics().timestep());
  }
  m_truth.angles_rad = m_sim.physics().angles();
  m_truth.tension_N = m_sim.physics().tensions();
  m_truth.stretch_m = m_sim.physics().stretches();
  m_truth.angle_rates_rad_s = m_sim.physics().velocities();
  m_truth.contacts = m_sim.physics().contacts();
  m_truth.contact_force_N = m_truth.contacts > 0 ? m_sim.physics().contactForce() : 0.0;
  m_sim.physics().linkContactForces(m_truth.link_contact_force_N, m_truth.link_contact_solid);
  m_truth.feed_m = m_sim.physics().feed();
  model::forwardKinematics(m_arm, m_truth.angles_rad, m_truth.feed_m, m_pose);
  m_truth.tip_m = m_pose.tip_m;
}

void SimulatedArm::write(double, const hw::ArmCommand& command) {
  m_sim.setMotorSetpoints(command.motor_setpoint_m);
  m_sim.setFeedSetpoint(command.feed_setpoint_m);
}

}  // namespace cdhm::sim
