#include "core/model/motor_current.h"

#include <algorithm>
#include <numbers>

namespace cdhm::model {
namespace {

// Newtons per ampere without losses.
double forcePerAmp(const MotorParams& p) { return p.current.torque_constant_Nm_A * 2.0 * std::numbers::pi * p.gear_ratio / p.lead_m; }

// The blend s ∈ [−1, 1] and the load's factor: 1/η driving (s = 1), η driven (s = −1), 1 at rest.
double motion(double velocity_m_s) { return std::clamp(velocity_m_s / kRestSpeedMs, -1.0, 1.0); }
double lossFactor(const MotorParams& p, double s) {
  const double eta = p.current.efficiency;
  return s >= 0 ? 1.0 + s * (1.0 / eta - 1.0) : 1.0 + s * (1.0 - eta);
}

}  // namespace

double currentForTension(const MotorParams& p, double tension_N, double velocity_m_s) {
  const double s = motion(velocity_m_s);
  return tension_N * lossFactor(p, s) / forcePerAmp(p) + 1e-3 * p.current.friction_mA * s;
}

double tensionForCurrent(const MotorParams& p, double current_A, double velocity_m_s) {
  const double s = motion(velocity_m_s);
  return (current_A - 1e-3 * p.current.friction_mA * s) * forcePerAmp(p) / lossFactor(p, s);
}

}  // namespace cdhm::model
