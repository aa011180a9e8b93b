#include "core/runtime/arm_snapshot.h"

namespace cdhm::runtime {

ArmSnapshot::ArmSnapshot(const model::ArmModel& arm)
    : desired_rad(Eigen::VectorXd::Zero(arm.angles())),
      angles_rad(Eigen::VectorXd::Zero(arm.angles())),
      motor_m(Eigen::VectorXd::Zero(arm.cables())),
      eps_m(Eigen::VectorXd::Zero(arm.cables())),
      tension_N(Eigen::VectorXd::Zero(arm.cables())),
      roles(arm.cables(), control::CableRole::kPuller) {
  consistency.implied_rad.setZero(arm.angles());
  consistency.residual_rad.setZero(arm.angles());
  consistency.status.assign(arm.angles(), control::SensorStatus::kOk);
  observer.tension_N.setZero(arm.cables());
}

void ArmSnapshot::takeTelemetry(const CycleRecord& r) {
  const int n = r.angles, m = r.cables;
  t_s = r.t_s;
  state = r.state;
  desired_rad = Eigen::Map<const Eigen::VectorXd>(r.desired_rad.data(), n);
  angles_rad = Eigen::Map<const Eigen::VectorXd>(r.angles_rad.data(), n);
  motor_m = Eigen::Map<const Eigen::VectorXd>(r.motor_m.data(), m);
  eps_m = Eigen::Map<const Eigen::VectorXd>(r.eps_m.data(), m);
  tension_N = Eigen::Map<const Eigen::VectorXd>(r.tension_N.data(), m);
  for (int j = 0; j < m; ++j) roles[j] = r.role[j] == 'P' ? control::CableRole::kPuller : control::CableRole::kFollower;
  feed_m = r.feed_m;
  tip_m = Eigen::Vector3d(r.tip_m[0], r.tip_m[1], r.tip_m[2]);
  const CycleRecord::Estimate& e = r.est;
  observer.valid = e.valid;
  observer.tension_N = Eigen::Map<const Eigen::VectorXd>(e.tension_N.data(), m);
  observer.tip_m = Eigen::Vector3d(e.tip_m[0], e.tip_m[1], e.tip_m[2]);
  observer.contact_link = e.contact_link;
  observer.contact_force_N = e.contact_force_N;
  observer.contact_direction = Eigen::Vector3d(e.contact_direction[0], e.contact_direction[1], e.contact_direction[2]);
  observer.contact_point_m = Eigen::Vector3d(e.contact_point_m[0], e.contact_point_m[1], e.contact_point_m[2]);
  observer.contact_expected = e.contact_expected;
  observer.events = e.events;
}

}  // namespace cdhm::runtime
