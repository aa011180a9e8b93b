#include "core/sim/arm_physics.h"

#include <string>

#include "core/model/kinematics.h"
#include "core/sim/mjcf_builder.h"

namespace cdhm::sim {

ArmPhysics::ArmPhysics(const model::ArmModel& model, const env::Environment* environment)
    : m_arm(model), m_mj(buildArmMjcf(model, MjcfOptions{.environment = environment})), m_joint_load(model.joints(), 0.0) {
  const int n = model.angles(), c = model.cables();
  for (int i = 1; i <= model.joints(); ++i) {
    for (const char* axis : {"alpha", "beta"}) {
      const std::string name = axis + std::to_string(i);
      m_qpos.push_back(m_mj.qposAddress(name.c_str()));
      m_dof.push_back(m_mj.dofAddress(name.c_str()));
    }
  }
  m_feed_qpos = m_mj.qposAddress("feed");
  m_feed_dof = m_mj.dofAddress("feed");
  m_path0.resize(c);
  model::cablePathLengths(model, Eigen::VectorXd::Zero(n), m_path0);
  m_angles.setZero(n);
  m_rates.setZero(n);
  m_path = m_path0;
  m_stretch.setZero(c);
  m_tension.setZero(c);
  m_torque.setZero(n);
  // Kelvin–Voigt damping of each cable, c_j = k_j · τ_d.
  m_damping.resize(c);
  for (int j = 0; j < c; ++j) m_damping[j] = model.cable_stiffness_N_m[j] * model.cable.damping_time_s;
  m_jacobian.setZero(c, n);
  reset(Eigen::VectorXd::Zero(n), model.feed.travel_min_m);
}

void ArmPhysics::reset(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m) {
  mjModel* m = m_mj.model();
  mjData* d = m_mj.data();
  mj_resetData(m, d);
  for (int k = 0; k < m_arm.angles(); ++k) d->qpos[m_qpos[k]] = angles_rad[k];
  d->qpos[m_feed_qpos] = feed_m;
  mj_forward(m, d);
  readState();
}

double ArmPhysics::feed() const { return m_mj.data()->qpos[m_feed_qpos]; }

double ArmPhysics::contactForce() const {
  double sum = 0;
  mjtNum f[6];
  for (int c = 0; c < m_mj.data()->ncon; ++c) {
    mj_contactForce(m_mj.model(), m_mj.data(), c, f);
    sum += f[0];  // the normal force, in the contact's frame
  }
  return sum;
}

void ArmPhysics::readState() {
  const mjData* d = m_mj.data();
  for (int k = 0; k < m_arm.angles(); ++k) {
    m_angles[k] = d->qpos[m_qpos[k]];
    m_rates[k] = d->qvel[m_dof[k]];
  }
}

void ArmPhysics::updateCables(const Eigen::Ref<const Eigen::VectorXd>& pull_m,
                              const Eigen::Ref<const Eigen::VectorXd>& pull_rate_m_s) {
  model::cablePathJacobian(m_arm, m_angles, m_path, m_jacobian);
  // Stretch and its rate; a slack cable carries exactly nothing, and never pushes.
  m_stretch = m_path - m_path0 + pull_m;
  for (int j = 0; j < m_arm.cables(); ++j) {
    if (m_stretch[j] <= 0.0) {
      m_tension[j] = 0.0;
      continue;
    }
    const double rate = m_jacobian.row(j).dot(m_rates) + pull_rate_m_s[j];
    const double t = m_arm.cable_stiffness_N_m[j] * m_stretch[j] + m_damping[j] * rate;
    m_tension[j] = t > 0.0 ? t : 0.0;
  }
}

void ArmPhysics::step(const Eigen::Ref<const Eigen::VectorXd>& pull_m,
                      const Eigen::Ref<const Eigen::VectorXd>& pull_rate_m_s, double feed_m,
                      double feed_rate_m_s) {
  mjModel* m = m_mj.model();
  mjData* d = m_mj.data();
  updateCables(pull_m, pull_rate_m_s);
  // τ = −J_Lᵀ T: tension shortens the cable's path.
  m_torque.noalias() = -m_jacobian.transpose() * m_tension;
  // Pin friction grows with the load of every cable passing the joint (cable j passes 1..J(j)).
  std::fill(m_joint_load.begin(), m_joint_load.end(), 0.0);
  for (int j = 0; j < m_arm.cables(); ++j) m_joint_load[m_arm.cable_joint[j] - 1] += m_tension[j];
  double load = 0.0;
  const double mu_r = m_arm.links.pin_friction_coefficient * m_arm.links.pin_radius_m;
  for (int i = m_arm.joints() - 1; i >= 0; --i) {
    load += m_joint_load[i];  // cables anchored at joint i or beyond
    const double friction = m_arm.links.joint_friction_N_m + mu_r * load;
    m->dof_frictionloss[m_dof[2 * i]] = friction;
    m->dof_frictionloss[m_dof[2 * i + 1]] = friction;
  }
  for (int k = 0; k < m_arm.angles(); ++k) d->qfrc_applied[m_dof[k]] = m_torque[k];
  // The leadscrew feed is not back-drivable: it is placed, not pushed.
  d->qpos[m_feed_qpos] = feed_m;
  d->qvel[m_feed_dof] = feed_rate_m_s;
  mj_step(m, d);
  readState();
}

}  // namespace cdhm::sim
