#include "core/sim/arm_simulator.h"

#include <algorithm>
#include <cmath>

#include "core/model/motor_current.h"

namespace cdhm::sim {
namespace {
constexpr double kTensionGainPerS = 15.0;  // integral rate of the current-mode tension servo
}

ArmSimulator::ArmSimulator(const model::ArmModel& model, const env::Environment* environment)
    : m_arm(model), m_physics(m_arm, environment) {
  const model::MotorParams& mp = m_arm.motors;
  // The simulator's motor frame is the assembled arm; leave room for the pretension pull-in.
  const double pre_max = m_arm.cable.max_tension_N / *std::min_element(m_arm.cable_stiffness_N_m.begin(), m_arm.cable_stiffness_N_m.end());
  m_motors.assign(m_arm.cables(), LeadscrewServo(mp.servo_time_constant_s, mp.max_speed_m_s,
                                                 mp.travel_min_m, mp.travel_max_m + pre_max));
  m_feed = LeadscrewServo(m_arm.feed.servo_time_constant_s, m_arm.feed.max_speed_m_s,
                          m_arm.feed.travel_min_m, m_arm.feed.travel_max_m);
  // True sensor mappings: the arm file's calibration, perturbed with the seed when asked.
  m_rng.seed(m_arm.sim.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < m_arm.angles(); ++k) {
    model::SensorCalibration truth = m_arm.sensors.calibration[k];
    truth.gain_counts_per_deg *= 1.0 + m_arm.sim.sensor_gain_spread * gauss(m_rng);
    truth.offset_counts += m_arm.sim.sensor_offset_spread_counts * gauss(m_rng);
    m_pots.emplace_back(truth, m_arm.sensors.filter_cutoff_hz, m_arm.sensors.noise_counts, m_arm.sensors.maxCount());
  }
  // True motors: motors.current with each figure spread by sim.motor_spread (their own stream).
  m_current_rng.seed(m_arm.sim.seed ^ 0x6078u);
  m_motor_truth.assign(static_cast<std::size_t>(m_arm.cables()), mp);
  for (model::MotorParams& t : m_motor_truth) {
    const double s = m_arm.sim.motor_spread;
    t.current.torque_constant_Nm_A *= 1.0 + s * gauss(m_current_rng);
    t.current.efficiency = std::clamp(t.current.efficiency * (1.0 + s * gauss(m_current_rng)), 0.05, 0.98);
    t.current.friction_mA = std::max(0.0, t.current.friction_mA * (1.0 + s * gauss(m_current_rng)));
  }
  m_current_sum.setZero(m_arm.cables());
  m_setpoint.setZero(m_arm.cables());
  m_pull.setZero(m_arm.cables());
  m_pull_rate.setZero(m_arm.cables());
  reset();
}

void ArmSimulator::reset() {
  m_physics.reset(Eigen::VectorXd::Zero(m_arm.angles()), m_arm.feed.travel_min_m);
  for (int j = 0; j < m_arm.cables(); ++j) {
    const double pre = m_arm.cable.pretension_N / m_arm.cable_stiffness_N_m[j];
    m_motors[j].reset(pre);
    m_setpoint[j] = pre;
    m_pull[j] = pre;
  }
  m_pull_rate.setZero();
  m_feed.reset(m_arm.feed.travel_min_m);
  m_feed_setpoint = m_arm.feed.travel_min_m;
  for (auto& p : m_pots) p.reset(0.0);
  m_tension_mode = false;
  m_steps = 0;
  m_current_sum.setZero();
  m_current_steps = 0;
  m_physics.updateCables(m_pull, m_pull_rate);
}

void ArmSimulator::setMotorSetpoints(const Eigen::Ref<const Eigen::VectorXd>& setpoint_m) {
  if (!m_tension_mode) m_setpoint = setpoint_m;
}

void ArmSimulator::setFeedSetpoint(double setpoint_m) { m_feed_setpoint = setpoint_m; }

void ArmSimulator::setTensionMode(bool enabled, double target_N) {
  if (!enabled && m_tension_mode) {
    for (int j = 0; j < m_arm.cables(); ++j) m_setpoint[j] = m_motors[j].position();
  }
  m_tension_mode = enabled;
  m_tension_target = target_N;
}

void ArmSimulator::advanceTo(double t_s) {
  const double dt = m_physics.timestep();
  // Whole steps on an integer counter, so that time does not drift with rounding.
  const long target_steps = std::lround(t_s / dt);
  while (m_steps < target_steps) {
    if (m_tension_mode) {
      // Current mode: the motor runs at a speed proportional to the tension error (N → m via k_j).
      const Eigen::VectorXd& T = m_physics.tensions();
      for (int j = 0; j < m_arm.cables(); ++j)
        m_setpoint[j] = m_motors[j].position() + m_arm.motors.servo_time_constant_s * kTensionGainPerS *
                                                     (m_tension_target - T[j]) / m_arm.cable_stiffness_N_m[j];
    }
    for (int j = 0; j < m_arm.cables(); ++j) {
      m_motors[j].step(m_setpoint[j], dt);
      m_pull[j] = m_motors[j].position();
      m_pull_rate[j] = m_motors[j].velocity();
    }
    m_feed.step(m_feed_setpoint, dt);
    // sim.faults due by this step's start.
    while (m_fault_origin >= 0 && m_next_fault < m_arm.sim.faults.size() &&
           m_fault_origin + m_arm.sim.faults[m_next_fault].t_s <= m_steps * dt + 0.5 * dt) {
      const model::CableFaultSpec& f = m_arm.sim.faults[m_next_fault++];
      if (f.kind == model::CableFaultSpec::Kind::kBreak) m_physics.breakCable(f.cable);
      else m_physics.slipCable(f.cable, f.slip_m);
    }
    if (m_fault_origin >= 0 && !m_arm.sim.pushes.empty()) {  // sim.pushes: ramped up, held, released
      const double t = m_steps * dt - m_fault_origin;
      m_physics.clearPushes();
      for (const model::PushSpec& p : m_arm.sim.pushes) {
        const double since = t - p.t_s;
        if (since > 0 && since <= p.ramp_s + p.hold_s) m_physics.addPush(p.link, std::min(1.0, since / p.ramp_s) * p.force_N);
      }
    }
    m_physics.step(m_pull, m_pull_rate, m_feed.position(), m_feed.velocity());
    const Eigen::VectorXd& q = m_physics.angles();
    for (int k = 0; k < m_arm.angles(); ++k) m_pots[k].track(q[k], dt);
    if (m_currents_on) accumulateCurrents();
    ++m_steps;
  }
}

void ArmSimulator::sampleSensors(Eigen::Ref<Eigen::VectorXi> counts) {
  for (int k = 0; k < m_arm.angles(); ++k) counts[k] = m_pots[k].sample(m_rng);
}

void ArmSimulator::motorPositions(Eigen::Ref<Eigen::VectorXd> position_m) const {
  const double cpm = m_arm.motors.countsPerMetre();
  for (int j = 0; j < m_arm.cables(); ++j) position_m[j] = std::round(m_motors[j].position() * cpm) / cpm;
}

void ArmSimulator::motorCurrents(Eigen::Ref<Eigen::VectorXd> current_A) {
  if (!m_arm.motors.has_current) {
    current_A.setZero();
    return;
  }
  m_currents_on = true;  // from now on each physics step adds to the next reading's average
  if (m_current_steps == 0) accumulateCurrents();  // no step since the last reading: this instant
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int j = 0; j < m_arm.cables(); ++j) {
    const double mA = 1e3 * m_current_sum[j] / static_cast<double>(m_current_steps) +
                      m_motor_truth[static_cast<std::size_t>(j)].current.noise_mA * gauss(m_current_rng);
    current_A[j] = 1e-3 * std::round(mA);
  }
  m_current_sum.setZero();
  m_current_steps = 0;
}

void ArmSimulator::accumulateCurrents() {
  const Eigen::VectorXd& T = m_physics.tensions();
  for (int j = 0; j < m_arm.cables(); ++j)
    m_current_sum[j] += model::currentForTension(m_motor_truth[static_cast<std::size_t>(j)], T[j], m_motors[j].velocity());
  ++m_current_steps;
}

double ArmSimulator::feedPosition() const {
  const double cpm = m_arm.feed.counts_per_m;
  return std::round(m_feed.position() * cpm) / cpm;
}

}  // namespace cdhm::sim
