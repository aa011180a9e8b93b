#pragma once
// The simulated arm: MuJoCo physics with elastic cables, 36 leadscrew servos, the feed actuator
// and 24 potentiometers, on simulated time. Deterministic for a seed. docs/simulation.md.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "core/model/arm_model.h"
#include "core/sim/arm_physics.h"
#include "core/sim/leadscrew_servo.h"
#include "core/sim/potentiometer.h"

namespace cdhm::sim {

/// The whole simulated arm. The caller sets setpoints and advances time; sensors and encoders are
/// read at the instants the caller chooses (the SYNC). Not thread-safe; one owner.
class ArmSimulator {
 public:
  /// Builds the model; the sensors' true calibration is the arm file's, perturbed by
  /// sim.sensor_gain_spread / sensor_offset_spread_counts with the seed. Starts at reset().
  /// With an environment the links touch its solids (contacts with friction, ArmPhysics).
  explicit ArmSimulator(const model::ArmModel& model, const env::Environment* environment = nullptr);

  /// The straight arm at rest at time 0 as assembled: every cable pulled in by pretension_N / k_j,
  /// the feed at the start of its travel; the servos hold there.
  void reset();

  /// Position setpoints of the cable motors (m of pull-in, in the simulator's absolute frame).
  void setMotorSetpoints(const Eigen::Ref<const Eigen::VectorXd>& setpoint_m);
  /// Position setpoint of the linear actuator (m).
  void setFeedSetpoint(double setpoint_m);
  /// Current (tension) mode, the paper's pretension: each motor servos its cable to `target_N`.
  /// Switching back to position mode holds each motor where it is.
  void setTensionMode(bool enabled, double target_N);

  /// Steps the physics until the simulated time reaches `t_s` (rounded to whole steps).
  void advanceTo(double t_s);

  /// ADC counts of the 2N potentiometers, index [α1, β1, …] (one conversion each, now).
  void sampleSensors(Eigen::Ref<Eigen::VectorXi> counts);
  /// Encoder positions of the cable motors, quantized to counts, in metres.
  void motorPositions(Eigen::Ref<Eigen::VectorXd> position_m) const;
  /// Encoder position of the feed, quantized, in metres.
  double feedPosition() const;
  /// What each cable drive's current sensor reads now (A, positive pulling in, quantized to the
  /// EPOS2's 1 mA): the true tension through the truth's motors (motors.current spread by
  /// sim.motor_spread, core/model/motor_current.h) at the servo's speed, averaged over the physics
  /// steps since the last call (a drive's reading is its current loop's average, not one instant
  /// of the servo's sawtooth speed), plus the reading's noise. Zero without motors.current. Draws
  /// the noise and starts the next average: call once per reading. The physics steps average
  /// nothing until the first call (the in-process simulated arm, reading its true tension, never
  /// asks).
  void motorCurrents(Eigen::Ref<Eigen::VectorXd> current_A);
  /// Cable motor `cable`'s true speed (m/s, positive pulling in).
  double motorVelocity(int cable) const { return m_motors[static_cast<std::size_t>(cable)].velocity(); }
  /// The truth's motors (motors.current perturbed by sim.motor_spread), for tests.
  const model::MotorParams& motorTruth(int cable) const { return m_motor_truth[static_cast<std::size_t>(cable)]; }

  double time() const { return m_physics.time(); }
  /// sim.faults (design/observer.md) are played at origin + their t_s of simulated time; none
  /// before it is set (the experiment runner sets it where the experiment's clock starts).
  void setFaultOrigin(double t_s) { m_fault_origin = t_s; }
  const ArmPhysics& physics() const { return m_physics; }
  const model::SensorCalibration& sensorTruth(int index) const { return m_pots[index].truth(); }
  const model::ArmModel& model() const { return m_arm; }

 private:
  void accumulateCurrents();  // one physics step's currents into m_current_sum

  model::ArmModel m_arm;
  ArmPhysics m_physics;
  std::vector<LeadscrewServo> m_motors;
  LeadscrewServo m_feed;
  std::vector<Potentiometer> m_pots;
  std::mt19937 m_rng;
  std::vector<model::MotorParams> m_motor_truth;  // per cable
  std::mt19937 m_current_rng;  // apart from m_rng: the sensors' sequence stays what it was
  Eigen::VectorXd m_current_sum;  // A·steps since the last motorCurrents()
  long m_current_steps = 0;
  bool m_currents_on = false;  // asked for once (cdhm-armsim's drives): the steps average them
  Eigen::VectorXd m_setpoint, m_pull, m_pull_rate;
  double m_feed_setpoint = 0;
  bool m_tension_mode = false;
  double m_tension_target = 0;
  long m_steps = 0;
  double m_fault_origin = -1;  // < 0: not set
  std::size_t m_next_fault = 0;  // into m_arm.sim.faults
};

}  // namespace cdhm::sim
