#include "core/runtime/control_cycle.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/env/fixture.h"

namespace cdhm::runtime {

const char* stateName(State s) {
  switch (s) {
    case State::kDisconnected: return "Disconnected";
    case State::kConnected: return "Connected";
    case State::kPretensioning: return "Pretensioning";
    case State::kReady: return "Ready";
    case State::kRunning: return "Running";
    case State::kHolding: return "Holding";
    case State::kFault: return "Fault";
    case State::kEStopped: return "EStopped";
  }
  return "?";
}

ControlCycle::ControlCycle(const model::ArmModel& model, hw::Arm& arm)
    : m_arm(model), m_hw(arm), m_capabilities(arm.capabilities()), m_controller(model, model.controller), m_reading(model), m_command(model),
      m_desired(Eigen::VectorXd::Zero(model.angles())), m_hold_angles(Eigen::VectorXd::Zero(model.angles())),
      m_consistency(model), m_eps_model(Eigen::VectorXd::Zero(model.cables())),
      m_theta0(Eigen::VectorXd::Zero(model.angles())), m_observer(model, model.observer) {
  assert(m_capabilities.ground_truth == (arm.truth() != nullptr) && "Arm::capabilities() disagrees with truth()");
  m_controller.setPretensionRate(control::pretensionRatePerS(m_capabilities.tension_lag_s));
}

bool ControlCycle::connect(std::string& error) {
  if (m_state != State::kDisconnected) return false;
  if (!m_hw.connect(error)) return false;
  transition(State::kConnected, "arm connected");
  return true;
}

bool ControlCycle::beginPretension() {
  if (m_state != State::kConnected && m_state != State::kReady) return false;
  // Without tension feedback the pretension law would pull every cable for its whole timeout.
  if (!m_capabilities.measures_tension) return false;
  m_pretension_started = -1;
  m_pretension_ok_since = -1;
  // The pose held while pretensioning is the one asked for now; targets set meanwhile wait.
  m_pretension_pose = m_desired;
  transition(State::kPretensioning, "operator: pretension");
  return true;
}

bool ControlCycle::latchWithoutPretension() {
  if (m_state != State::kConnected) return false;
  m_latch_pending = true;  // done right after the next read, on fresh measurements
  return true;
}

bool ControlCycle::start() {
  if ((m_state == State::kConnected && m_latch_pending) || m_state == State::kPretensioning) {
    m_start_pending = true;  // right after the pending latch or the pretension
    return true;
  }
  if (m_state != State::kReady && m_state != State::kHolding) return false;
  m_controller.resync(m_reading.motor_m);
  noteCall(m_in_step ? 'R' : 'r');
  m_consistency.restart();
  m_fixture_reset = true;
  m_observer.acceptPresentContact();  // the operator has seen it: only a new contact holds again
  transition(State::kRunning, "operator: start");
  return true;
}

bool ControlCycle::hold() {
  if (m_state != State::kRunning) return false;
  transition(State::kHolding, "operator: hold");
  holdMotors();
  return true;
}

void ControlCycle::emergencyStop() {
  transition(State::kEStopped, "E-STOP");
  m_latch_pending = m_start_pending = false;
  holdMotors();
}

bool ControlCycle::acknowledge() {
  if (m_state != State::kFault && m_state != State::kEStopped) return false;
  if (m_state == State::kFault && m_fault.reconnect) return false;  // it would fault again at once
  m_fault = {};
  m_fault_t_s = -1;
  m_controller.resync(m_reading.motor_m);
  noteCall(m_in_step ? 'R' : 'r');
  // Whatever was asked before the stop is gone: the targets are the pose the arm holds now.
  desiredToPose();
  transition(m_controller.latched() ? State::kReady : State::kConnected, "operator: acknowledge");
  return true;
}

int ControlCycle::setDesired(const Eigen::Ref<const Eigen::VectorXd>& desired_rad) {
  if (!acceptsTargets()) return 0;
  m_pose_pending = false;  // asked after the stop: it stands
  int clamped = 0;
  const double lim = m_controller.params().soft_limit_rad;
  for (int k = 0; k < m_arm.angles(); ++k) {
    const double v = std::clamp(desired_rad[k], -lim, lim);
    if (v != desired_rad[k]) ++clamped;
    m_desired[k] = v;
  }
  return clamped;
}

void ControlCycle::setFeedSetpoint(double feed_m) {
  if (!acceptsTargets()) return;
  m_command.feed_setpoint_m = m_feed_target = std::clamp(feed_m, m_arm.feed.travel_min_m, m_arm.feed.travel_max_m);
}

void ControlCycle::transition(State to, const char* cause) {
  // Kept for the control thread to hand over (no allocation: a fixed ring, oldest dropped).
  Transition& t = m_transitions.push();
  t.from = m_state;
  t.to = to;
  t.t_s = m_reading.t_s;
  std::snprintf(t.cause.data(), t.cause.size(), "%s", cause);
  if (to == State::kHolding || to == State::kFault || to == State::kEStopped) ++m_stops;
  m_state = to;
}

void ControlCycle::noteCall(char call) {
  // Kept in a fixed buffer (no allocation); a step with more calls than that is marked '!'.
  if (m_calls_count + 1 < m_calls_pending.size()) m_calls_pending[m_calls_count++] = call;
  else m_calls_pending[m_calls_pending.size() - 2] = '!';
}

void ControlCycle::holdMotors() {
  // Hold = every motor's setpoint at its measured position: cable tension is kept; the feed stops
  // where it is; the desired angles become the measured pose (no target from before the stop is
  // left to move to after it). Between steps, the next read refreshes all three to what it
  // measures (the motors may still be moving now), unless a target is set in between.
  m_command.motor_setpoint_m = m_reading.motor_m;
  m_command.feed_setpoint_m = m_feed_target = m_reading.feed_m;
  desiredToPose();
  m_hold_pending = true;
}

void ControlCycle::desiredToPose() {
  const double lim = m_controller.params().soft_limit_rad;
  m_desired = m_reading.angles_rad.cwiseMax(-lim).cwiseMin(lim);
  m_pose_pending = !m_in_step;  // between steps the reading is the last cycle's: take the next one
}

void ControlCycle::step(double t_s, double dt_s) {
  if (m_state == State::kDisconnected) return;
  m_hw.read(t_s, m_reading);
  m_in_step = true;
  m_controller_desired = &m_desired;
  if (m_first_read) {
    // Until the first command, the motors hold where they are.
    m_command.motor_setpoint_m = m_reading.motor_m;
    m_command.feed_setpoint_m = m_feed_target = m_reading.feed_m;
    m_first_read = false;
  }
  if (m_reading.fault.active() && m_state != State::kFault) {
    m_fault = m_reading.fault;
    m_fault_t_s = t_s;
    transition(State::kFault, m_fault.text.data());
    holdMotors();
  }
  if (m_hold_pending) {
    m_command.motor_setpoint_m = m_reading.motor_m;
    m_command.feed_setpoint_m = m_feed_target = m_reading.feed_m;
    m_hold_pending = false;
  }
  if (m_pose_pending) desiredToPose();
  if (m_latch_pending) latchPending();
  stepObserver(t_s, dt_s);
  switch (m_state) {
    case State::kPretensioning: stepPretension(t_s, dt_s); break;
    case State::kRunning: stepRunning(t_s, dt_s); break;
    default:
      // Connected, Ready, Holding, Fault, EStopped: the setpoints stay where they were put.
      break;
  }
  m_hw.write(t_s, m_command);
  // This step's controller calls, with those made since the step before; then start afresh.
  m_calls = m_calls_pending;
  m_calls[m_calls_count] = '\0';
  m_calls_pending.fill('\0');
  m_calls_count = 0;
  m_in_step = false;
}

void ControlCycle::latchPending() {
  m_latch_pending = false;
  if (m_state == State::kConnected) latchInitialStatus("initial status latched without pretension");
  m_start_pending = false;
}

void ControlCycle::stepObserver(double t_s, double dt_s) {
  if (!m_observer.latched() || m_state == State::kPretensioning || m_state == State::kConnected) {
    m_observer.update(t_s, dt_s, m_reading.angles_rad, m_reading.motor_m, m_reading.feed_m, nullptr);  // the latch's mean
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  m_observer.update(t_s, dt_s, m_reading.angles_rad, m_reading.motor_m, m_reading.feed_m,
                    m_capabilities.measures_tension ? &m_reading.tension_N : nullptr);
  m_observer_cost_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  // What the observer decided holds the arm in this cycle, before the controller runs: a contact
  // like Hold (the operator may start again), a cable like a fault (acknowledge first).
  observer::ObserverEvent e;
  while (m_observer.takeEvent(m_observer_seen, e)) {
    if (!e.holds) continue;
    const bool contact = e.kind == observer::ObserverEvent::Kind::kContact;
    if (contact && m_state == State::kRunning) {
      transition(State::kHolding, e.text.data());
      holdMotors();
      ++m_observer_stops;
    } else if (!contact && m_state != State::kFault && m_state != State::kEStopped) {
      m_fault = {};
      m_fault.kind = hw::ArmFault::Kind::kOther;
      std::snprintf(m_fault.text.data(), m_fault.text.size(), "%s", e.text.data());
      m_fault_t_s = t_s;
      transition(State::kFault, m_fault.text.data());
      holdMotors();
      ++m_observer_stops;
    }
  }
}

void ControlCycle::latchInitialStatus(const char* cause) {
  m_controller.latch(m_reading.angles_rad, m_reading.motor_m);
  // The observer's initial status: each cable's tension measured where the arm measures it, else
  // the pretension's target (a CAN arm: an estimate until its drives' current says more).
  if (m_capabilities.measures_tension)
    m_observer.latch(m_reading.angles_rad, m_reading.motor_m, m_reading.tension_N, m_capabilities.tension_from_current);
  else m_observer.latch(m_reading.angles_rad, m_reading.motor_m, m_arm.cable.pretension_N);
  m_theta0 = m_reading.angles_rad;  // for the sensor-consistency monitor
  noteCall('L');
  m_command.motor_setpoint_m = m_reading.motor_m;
  transition(State::kReady, cause);
  if (m_start_pending) start();
}

void ControlCycle::stepPretension(double t_s, double dt_s) {
  if (m_pretension_started < 0) {
    // Provisional initial status; the angle loop holds the present targets meanwhile.
    m_pretension_started = t_s;
    m_controller.latch(m_reading.angles_rad, m_reading.motor_m);
    m_theta0 = m_reading.angles_rad;  // for the sensor-consistency monitor
    noteCall('L');
  }
  const double worst = m_controller.updatePretension(dt_s, m_reading.angles_rad, m_pretension_pose, m_reading.motor_m,
                                                     m_reading.tension_N, m_arm.cable.pretension_N);
  noteCall('T');
  m_controller_desired = &m_pretension_pose;
  m_command.motor_setpoint_m = m_controller.setpoints();
  // Done when every joint's mean tension is within 2 % of the target for 0.3 s.
  // Settled: within 2 % of the target, or (tension read from the drives' currents) within four of
  // the reading's σ, the worst of 36 noisy cables.
  if (worst < std::max(0.02 * m_arm.cable.pretension_N, 4.0 * m_capabilities.tension_sigma_N)) {
    if (m_pretension_ok_since < 0) m_pretension_ok_since = t_s;
    if (t_s - m_pretension_ok_since >= 0.3) {
      latchInitialStatus("pretension reached; initial status latched");
      m_start_pending = false;
    }
  } else {
    m_pretension_ok_since = -1;
  }
  if (m_state == State::kPretensioning && t_s - m_pretension_started > kPretensionTimeoutS) {
    m_fault.kind = hw::ArmFault::Kind::kOther;
    // With the tensions then: a chain that buckles under its pretension swings them apart.
    std::snprintf(m_fault.text.data(), m_fault.text.size(), "pretension did not reach %.0f N within %.0f s (the cables at %.0f-%.0f N)",
                  m_arm.cable.pretension_N, kPretensionTimeoutS, m_reading.tension_N.minCoeff(), m_reading.tension_N.maxCoeff());
    transition(State::kFault, m_fault.text.data());
    m_start_pending = false;
    holdMotors();
  }
}

void ControlCycle::admitThroughFixture(double dt_s) {
  if (m_fixture_reset) {
    m_fixture->reset(m_reading.angles_rad, m_reading.feed_m);
    m_fixture_reset = false;
  }
  // Refused: the arm stays at the last admitted configuration, under control (not frozen where
  // the motors are: the joints would drift on by the servos' lag).
  m_fixture->admit(m_desired, m_feed_target, dt_s);
  m_command.feed_setpoint_m = m_fixture->feed();
  m_controller_desired = &m_fixture->angles();
}

void ControlCycle::stepRunning(double t_s, double dt_s) {
  if (m_fixture) admitThroughFixture(dt_s);
  m_controller.update(dt_s, m_reading.angles_rad, *m_controller_desired, m_reading.motor_m);
  noteCall('U');
  m_command.motor_setpoint_m = m_controller.setpoints();
  // The motors' implied angles against the sensors: the stretch model is the feedforward's
  // ε_ff at the reference under puller-follower-ff, else ε_d (docs/sensor-consistency.md).
  // Under the other laws that model is too coarse to judge by: residuals only.
  const bool ff = m_controller.params().type == model::ControllerType::kPullerFollowerFf;
  if (ff) m_eps_model = m_controller.feedforwardStretch();
  else m_eps_model.setConstant(m_controller.params().eps_desired_m);
  m_consistency.update(t_s, m_reading.angles_rad, m_reading.sensor_counts, m_controller.motorActuation(),
                       m_controller.initialPaths(), m_eps_model, m_theta0, ff);
  // A stuck sensor leaves its axis without feedback: the angle loop would drive that joint on
  // (on the simulated arm to 32° within 0.9 s, docs/sensor-consistency.md). Hold the arm at
  // once, in this cycle; the drift warnings stay warnings.
  control::SensorWarning w;
  while (m_consistency.takeWarning(m_consistency_seen, w)) {
    if (w.kind != control::SensorWarning::Kind::kStuck || m_state != State::kRunning) continue;
    m_fault.kind = hw::ArmFault::Kind::kSensor;
    std::snprintf(m_fault.text.data(), m_fault.text.size(), "sensor %.110s", w.text.data());  // truncated to fit
    transition(State::kFault, m_fault.text.data());
    holdMotors();
  }
}

}  // namespace cdhm::runtime
