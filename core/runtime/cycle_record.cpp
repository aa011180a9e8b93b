#include "core/runtime/cycle_record.h"

#include <cstring>

#include "core/model/units.h"

namespace cdhm::runtime {

bool fitsCycleRecord(const model::ArmModel& arm) {
  return arm.angles() <= CycleRecord::kMaxAngles && arm.cables() <= CycleRecord::kMaxCables;
}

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
}

void toTelemetryRow(const CycleRecord& r, TelemetryRow& row) {
  const int n = r.angles, m = r.cables;
  if (row.desired_deg.size() != n) {
    row.desired_deg.resize(n);
    row.angle_deg.resize(n);
  }
  if (row.motor_mm.size() != m) {
    row.motor_mm.resize(m);
    row.eps_mm.resize(m);
    row.tension_N.resize(m);
    row.role.resize(m);
  }
  row.t_s = r.t_s;
  for (int k = 0; k < n; ++k) {
    row.desired_deg[k] = r.desired_rad[k] * kRadToDeg;
    row.angle_deg[k] = r.angles_rad[k] * kRadToDeg;
  }
  for (int j = 0; j < m; ++j) {
    row.motor_mm[j] = r.motor_m[j] * 1000.0;
    row.eps_mm[j] = r.eps_m[j] * 1000.0;
    row.tension_N[j] = r.tension_N[j];
    row.role[j] = r.role[j];
  }
  row.feed_mm = r.feed_m * 1000.0;
  for (int d = 0; d < 3; ++d) row.tip_mm[d] = r.tip_m[d] * 1000.0;
}

}  // namespace cdhm::runtime
