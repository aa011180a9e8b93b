#include "core/runtime/cycle_record.h"

#include <cstring>

#include "core/model/units.h"

namespace cdhm::runtime {

bool fitsCycleRecord(const model::ArmModel& arm) {
  return arm.angles() <= CycleRecord::kMaxAngles && arm.cables() <= CycleRecord::kMaxCables;
}

namespace {

void captureEstimate(CycleRecord::Estimate& e, const observer::Observer& obs) {
  const observer::ObserverEstimate& o = obs.estimate();
  e.valid = o.valid;
  e.events = obs.eventCount();
  if (!o.valid) return;
  for (int j = 0; j < o.tension_N.size(); ++j) e.tension_N[j] = o.tension_N[j];
  for (int k = 0; k < o.ext_torque_Nm.size(); ++k) e.ext_torque_Nm[k] = o.ext_torque_Nm[k];
  for (int d = 0; d < 3; ++d) {
    e.tip_m[d] = o.tip_m[d];
    e.contact_direction[d] = o.contact_direction[d];
    e.contact_point_m[d] = o.contact_point_m[d];
  }
  e.contact_link = o.contact_link;
  e.contact_force_N = o.contact_force_N;
  e.contact_expected = o.contact_expected;
}

}  // namespace

void captureCycle(CycleRecord& r, double t_s, const ControlCycle& control, const model::ArmPose& pose,
                  std::uint64_t cycle) {
  const control::CableController& c = control.controller();
  const hw::ArmReading& rd = control.reading();
  const Eigen::VectorXd& desired = control.desired();
  const Eigen::VectorXd& ctl_desired = control.controllerDesired();
  const Eigen::VectorXd& motor = c.motorActuation();
  const Eigen::VectorXd& eps = c.elongations();
  const Eigen::VectorXd& setpoint = control.command().motor_setpoint_m;
  const Eigen::VectorXd& zero = c.motorZero();
  const int n = static_cast<int>(desired.size()), m = static_cast<int>(c.setpoints().size());
  r.angles = n;
  r.cables = m;
  r.t_s = t_s;
  for (int k = 0; k < n; ++k) {
    r.desired_rad[k] = desired[k];
    r.angles_rad[k] = rd.angles_rad[k];
    r.ctl_desired_rad[k] = ctl_desired[k];
    r.sensor_counts[k] = k < rd.sensor_counts.size() ? rd.sensor_counts[k] : 0;
  }
  for (int j = 0; j < m; ++j) {
    r.motor_m[j] = motor[j];
    r.eps_m[j] = eps[j];
    r.tension_N[j] = rd.tension_N[j];
    r.role[j] = c.roles()[j] == control::CableRole::kPuller ? 'P' : 'F';
    r.ctl_motor_m[j] = rd.motor_m[j];
    r.setpoint_m[j] = setpoint[j];
    r.cmd_m[j] = setpoint[j] - zero[j];
  }
  r.feed_m = rd.feed_m;
  for (int d = 0; d < 3; ++d) r.tip_m[d] = pose.tip_m[d];
  r.has_truth = control.hasTruth();
  r.cycle = cycle;
  r.state = control.state();
  std::memcpy(r.calls.data(), control.controllerCalls(), r.calls.size() - 1);
  r.calls.back() = '\0';
  r.params = c.params();
  captureEstimate(r.est, control.observer());
}

}  // namespace cdhm::runtime
