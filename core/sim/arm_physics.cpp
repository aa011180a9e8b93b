#include "core/sim/arm_physics.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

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
  chooseTimestep();
  // The environment's pieces (group 2, mjcf_builder.cpp) and the geoms that touch them.
  const mjModel* mm = m_mj.model();
  m_geom_solid.assign(static_cast<std::size_t>(mm->ngeom), -1);
  m_geom_link.assign(static_cast<std::size_t>(mm->ngeom), -1);
  for (int g = 0; g < mm->ngeom; ++g) {
    // mjcf_builder.cpp names the solids' geoms "env<k>" or "env<k>_<piece>", the links' bodies "link<i>".
    const char* name = mj_id2name(mm, mjOBJ_GEOM, g);
    if (name && std::strncmp(name, "env", 3) == 0) m_geom_solid[static_cast<std::size_t>(g)] = std::atoi(name + 3);
    const char* body = mj_id2name(mm, mjOBJ_BODY, mm->geom_bodyid[g]);
    if (body && std::strncmp(body, "link", 4) == 0) m_geom_link[static_cast<std::size_t>(g)] = std::atoi(body + 4);
  }
  m_broken.assign(static_cast<std::size_t>(c), false);
  m_slip.setZero(c);
  m_push.setZero(3, model.joints() + 1);
  m_link_body.resize(static_cast<std::size_t>(model.joints() + 1));
  for (int i = 0; i <= model.joints(); ++i)
    m_link_body[static_cast<std::size_t>(i)] = mj_name2id(mm, mjOBJ_BODY, ("link" + std::to_string(i)).c_str());
  for (int g = 0; g < mm->ngeom; ++g) {
    if (mm->geom_group[g] == 2) {
      m_env_geoms.push_back(g);
      m_env_conaffinity.push_back(mm->geom_conaffinity[g]);
    } else if (mm->geom_contype[g] != 0) {
      m_link_geoms.push_back(g);
    }
  }
  reset(Eigen::VectorXd::Zero(n), model.feed.travel_min_m);
}

namespace {
// Distance from a box geom to the axis of a capsule geom sampled every ≤ 20 mm (MuJoCo's row-major
// frames): at most `spacing`/2 more than the true distance to the segment (the distance to a box is
// convex along the segment, with slope at most 1).
double boxToCapsuleAxis(const mjModel* m, const mjData* d, int box, int capsule, double& spacing) {
  using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  const Eigen::Map<const Eigen::Vector3d> centre(d->geom_xpos + 3 * box), half(m->geom_size + 3 * box);
  const Eigen::Map<const RowMajor3> R(d->geom_xmat + 9 * box), Rc(d->geom_xmat + 9 * capsule);
  const Eigen::Map<const Eigen::Vector3d> mid(d->geom_xpos + 3 * capsule);
  const Eigen::Vector3d axis = Rc.col(2);  // a capsule lies along its frame's z
  const double half_length = m->geom_size[3 * capsule + 1];
  const int n = 1 + int(std::ceil(2 * half_length / 0.02));
  spacing = n > 1 ? 2 * half_length / (n - 1) : 0.0;
  double best = 1e300;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d p = mid + axis * (n > 1 ? -half_length + spacing * k : 0.0);
    const Eigen::Vector3d q = R.transpose() * (p - centre);
    best = std::min(best, (q.cwiseAbs() - half).cwiseMax(0.0).norm());
  }
  return best;
}
}  // namespace

void ArmPhysics::cullEnvironment() {
  m_steps_since_cull = 0;
  if (m_env_geoms.empty()) return;
  mjModel* m = m_mj.model();
  const mjData* d = m_mj.data();
  m_active_env_geoms = 0;
  for (std::size_t k = 0; k < m_env_geoms.size(); ++k) {
    const int g = m_env_geoms[k];
    const Eigen::Map<const Eigen::Vector3d> c(d->geom_xpos + 3 * g);
    bool near = false;
    for (const int l : m_link_geoms) {
      // Their bounding spheres first (MuJoCo's own test, with the margin).
      const double reach = m->geom_rbound[g] + m->geom_rbound[l] + kCullMarginM;
      if ((c - Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * l)).squaredNorm() >= reach * reach) continue;
      // A wall piece or a box against the capsule itself: a pipe's pieces round a link that keeps
      // to the bore are all further than the margin (their bounding spheres are not).
      if (m->geom_type[g] == mjGEOM_BOX && m->geom_type[l] == mjGEOM_CAPSULE) {
        double spacing = 0;
        const double gap = boxToCapsuleAxis(m, d, g, l, spacing) - m->geom_size[3 * l];
        if (gap >= kCullMarginM + 0.5 * spacing) continue;
      }
      near = true;
      break;
    }
    m->geom_conaffinity[g] = near ? m_env_conaffinity[k] : 0;
    m_active_env_geoms += near;
  }
}

namespace {

// The largest |eigenvalue| of one physics step's map of (x, v) about the straight pose: MuJoCo's
// Euler, v⁺ = v + h·(M + h·D)⁻¹·(−K·x − (C + D)·v), x⁺ = x + h·v⁺ (the joints' damping D implicit,
// the cables' C explicit: ArmPhysics applies it as a force).
double stepGrowth(const Eigen::MatrixXd& M, const Eigen::MatrixXd& K, const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                  double h) {
  const int n = static_cast<int>(M.rows());
  const Eigen::MatrixXd A = (M + h * D).inverse() * h;
  Eigen::MatrixXd step(2 * n, 2 * n);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd dv_dx = -A * K, dv_dv = I - A * (C + D);
  step.topLeftCorner(n, n) = I + h * dv_dx;
  step.topRightCorner(n, n) = h * dv_dv;
  step.bottomLeftCorner(n, n) = dv_dx;
  step.bottomRightCorner(n, n) = dv_dv;
  return Eigen::EigenSolver<Eigen::MatrixXd>(step, false).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

void ArmPhysics::chooseTimestep() {
  mjModel* m = m_mj.model();
  mjData* d = m_mj.data();
  const int n = m_arm.angles(), nv = m->nv;
  mj_resetData(m, d);
  mj_forward(m, d);
  std::vector<mjtNum> full(static_cast<std::size_t>(nv) * static_cast<std::size_t>(nv));
  mj_fullM(m, full.data(), d->qM);
  Eigen::MatrixXd M(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) M(a, b) = full[static_cast<std::size_t>(m_dof[a]) * static_cast<std::size_t>(nv) + static_cast<std::size_t>(m_dof[b])];
  Eigen::VectorXd length(m_arm.cables());
  Eigen::MatrixXd J(m_arm.cables(), n);
  model::cablePathJacobian(m_arm, Eigen::VectorXd::Zero(n), length, J);
  const Eigen::VectorXd k = Eigen::Map<const Eigen::VectorXd>(m_arm.cable_stiffness_N_m.data(), m_arm.cables());
  const Eigen::MatrixXd K = J.transpose() * k.asDiagonal() * J;
  const Eigen::MatrixXd C = m_arm.cable.damping_time_s * K;
  const Eigen::MatrixXd D = Eigen::MatrixXd::Identity(n, n) * m_arm.links.joint_damping_N_m_s;
  const double h = m_arm.sim.timestep_s;
  m_growth = stepGrowth(M, K, C, D, h);
  m_substeps = 1;
  double growth = m_growth;
  while (growth > kMaxGrowth) {
    m_substeps *= 2;
    if (m_substeps > kMostSubsteps) {
      char why[240];
      std::snprintf(why, sizeof why,
                    "sim.timestep_s: even %g s (%g s in %d steps) grows the stiffest cable-link mode %.2f-fold a step, "
                    "above %.0f: the cables are too stiff or the links too light to simulate",
                    h / kMostSubsteps, h, kMostSubsteps, growth, kMaxGrowth);
      throw std::invalid_argument(why);
    }
    growth = stepGrowth(M, K, C, D, h / m_substeps);
  }
  m->opt.timestep = h / m_substeps;
  mj_resetData(m, d);  // as MuJoCo made it: the run starts from reset() alone
}

void ArmPhysics::reset(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m) {
  mjModel* m = m_mj.model();
  mjData* d = m_mj.data();
  mj_resetData(m, d);
  m_unstable_at_s = -1.0;
  m_unstable_dof = -1;
  for (int k = 0; k < m_arm.angles(); ++k) d->qpos[m_qpos[k]] = angles_rad[k];
  d->qpos[m_feed_qpos] = feed_m;
  mj_forward(m, d);
  readState();
  cullEnvironment();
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

void ArmPhysics::linkContactForces(Eigen::Ref<Eigen::VectorXd> force_N, std::vector<int>& solid) const {
  force_N.setZero();
  std::fill(solid.begin(), solid.end(), -1);
  m_link_best.setZero(force_N.size());
  const mjData* d = m_mj.data();
  mjtNum f[6];
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int l1 = m_geom_link[static_cast<std::size_t>(con.geom1)], l2 = m_geom_link[static_cast<std::size_t>(con.geom2)];
    const int link = l1 >= 0 ? l1 : l2;
    const int s = l1 >= 0 ? m_geom_solid[static_cast<std::size_t>(con.geom2)] : m_geom_solid[static_cast<std::size_t>(con.geom1)];
    if (link < 0 || link >= force_N.size()) continue;
    mj_contactForce(m_mj.model(), d, c, f);
    if (f[0] > m_link_best[link] || solid[static_cast<std::size_t>(link)] < 0) {  // the solid of its largest contact
      m_link_best[link] = f[0];
      solid[static_cast<std::size_t>(link)] = s;
    }
    force_N[link] += f[0];
  }
  for (int l = 0; l < force_N.size() && l < m_push.cols(); ++l) {
    const double push = m_push.col(l).norm();
    if (push <= 0) continue;
    if (push > m_link_best[l]) solid[static_cast<std::size_t>(l)] = kPushSolid;
    force_N[l] += push;
  }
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
  m_stretch = m_path - m_path0 + pull_m - m_slip;
  for (int j = 0; j < m_arm.cables(); ++j) {
    if (m_stretch[j] <= 0.0 || m_broken[static_cast<std::size_t>(j)]) {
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
  for (int l = 0; l < m_push.cols(); ++l) {  // at the body's centre of mass (xfrc_applied: force, then torque)
    const int body = m_link_body[static_cast<std::size_t>(l)];
    if (body >= 0)
      for (int a = 0; a < 3; ++a) d->xfrc_applied[6 * body + a] = m_push(a, l);
  }
  // The leadscrew feed is not back-drivable: it is placed, not pushed.
  d->qpos[m_feed_qpos] = feed_m;
  d->qvel[m_feed_dof] = feed_rate_m_s;
  if (m_unstable_at_s >= 0.0) return;  // stopped where it blew up
  if (++m_steps_since_cull >= kCullSteps) cullEnvironment();  // geom_xpos of the last step
  const double t_before = d->time;
  const int bad_before = d->warning[mjWARN_BADQACC].number;
  mj_step(m, d);
  if (d->warning[mjWARN_BADQACC].number != bad_before) {
    m_unstable_at_s = t_before;
    m_unstable_dof = d->warning[mjWARN_BADQACC].lastinfo;
    return;  // MuJoCo has reset the data: keep the last good state
  }
  readState();
}

}  // namespace cdhm::sim
