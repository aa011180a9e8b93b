#pragma once
// The arm's rigid-body physics on MuJoCo with elastic one-way cables (docs/simulation.md).

#include <Eigen/Core>
#include <vector>

#include "core/env/environment.h"
#include "core/model/arm_model.h"
#include "core/sim/mujoco_model.h"

namespace cdhm::sim {

/// MuJoCo integrates the links (mass, inertia, gravity, joint damping, dry friction, limits); the
/// cables are computed here from the analytic path lengths and Jacobian of core/model and applied
/// as generalized forces, τ = −J_Lᵀ·T. A cable's stretch is δ_j = L_j(θ) − L_j(0) + l_j, with l_j
/// its motor's pull-in from the assembled state (δ = 0 for the straight arm at l = 0); its tension
/// is T_j = max(0, k_j·δ_j + c_j·δ̇_j) when δ_j > 0, else exactly 0 (slack).
/// Cable load presses the cross pins: each joint axis gets a dry friction of
/// joint_friction + μ_pin · r_pin · Σ T over the cables passing that joint, updated every step.
/// Not thread-safe; one owner.
class ArmPhysics {
 public:
  /// With an environment the links touch its solids (mjcf_builder.h); contacts() counts them.
  explicit ArmPhysics(const model::ArmModel& model, const env::Environment* environment = nullptr);

  /// Puts the arm at rest at `angles_rad` and `feed_m`, time 0.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m);

  /// One physics step (timestep()) with motor pull-ins `pull_m` and their rates, and the feed position
  /// and velocity (the slide is moved kinematically). Allocation-free.
  void step(const Eigen::Ref<const Eigen::VectorXd>& pull_m,
            const Eigen::Ref<const Eigen::VectorXd>& pull_rate_m_s, double feed_m,
            double feed_rate_m_s);

  /// Recomputes tensions for the present state and pull-ins without stepping (for reporting).
  void updateCables(const Eigen::Ref<const Eigen::VectorXd>& pull_m,
                    const Eigen::Ref<const Eigen::VectorXd>& pull_rate_m_s);

  /// Where MuJoCo found the state blowing up ("Nan, Inf or huge value in QACC": it then resets its
  /// data by itself, and the arm would start again straight and at rest as if nothing happened):
  /// the time of the step that did (s) and MuJoCo's DOF index, else a time < 0. The physics stops
  /// there, at the last good state: a run on it reports the instability, not what followed.
  double unstableAt() const { return m_unstable_at_s; }
  int unstableDof() const { return m_unstable_dof; }

  /// The physics step: sim.timestep_s cut into substeps() equal steps (1, 2, 4, …) until one
  /// step grows no mode about the straight pose more than kMaxGrowth-fold. The growth is the
  /// spectral radius of one step's linear map of (θ, θ̇): MuJoCo's Euler with the joints' damping
  /// implicit, the cables' stiffness Jᵀ diag(k) J and their Kelvin–Voigt damping explicit (as
  /// step() applies them), M from MuJoCo. The pins' dry friction and the one-way cables, which
  /// the linear map leaves out, absorb a mild growth: measured (docs/arms.md) the shipped arm
  /// (1.10 at 1 ms) and arms at 1.77 and 1.98 gave the results of a 0.25 ms step to 0.02°, one at
  /// 2.87 too; at 4.1 and 17 the runs went wrong without MuJoCo noticing.
  int substeps() const { return m_substeps; }
  double growthPerStep() const { return m_growth; }  ///< at sim.timestep_s itself
  static constexpr double kMaxGrowth = 2.0;
  /// More substeps than this and the arm is refused (std::invalid_argument, both steps named).
  static constexpr int kMostSubsteps = 64;

  double time() const { return m_mj.data()->time; }
  double timestep() const { return m_mj.model()->opt.timestep; }
  const Eigen::VectorXd& angles() const { return m_angles; }       ///< true [α1, β1, …] rad
  const Eigen::VectorXd& velocities() const { return m_rates; }    ///< rad/s
  const Eigen::VectorXd& tensions() const { return m_tension; }    ///< N, ≥ 0
  const Eigen::VectorXd& stretches() const { return m_stretch; }   ///< δ_j, m (negative: slack)
  const Eigen::VectorXd& pathLengths() const { return m_path; }    ///< L_j(θ), m
  double feed() const;
  /// Contacts between the links and the environment's solids after the last step, and the sum of
  /// their normal forces (N). 0 without an environment.
  int contacts() const { return m_mj.data()->ncon; }
  double contactForce() const;
  /// The normal force of every contact summed per link (index 0: the base tube, i: link i), and
  /// for each link the solid (index into the environment's solids) pressing it hardest, −1 for
  /// none. Sized once for the arm; allocation-free.
  void linkContactForces(Eigen::Ref<Eigen::VectorXd> force_N, std::vector<int>& solid) const;
  /// linkContactForces' `solid` of a link whose largest force is a push (sim.pushes): ArmTruth's.
  static constexpr int kPushSolid = -2;

  /// Faults (design/observer.md `sim.faults`): from now on cable `cable` (0-based) carries no
  /// force, or its anchor has moved by `slip_m` more, lengthening it.
  void breakCable(int cable) { m_broken[static_cast<std::size_t>(cable)] = true; }
  void slipCable(int cable, double slip_m) { m_slip[cable] += slip_m; }
  /// Forces (base frame, N) on the links' centres of mass from the next step on (sim.pushes),
  /// counted with the links' contact forces: cleared, then added.
  void clearPushes() { m_push.setZero(); }
  void addPush(int link, const Eigen::Vector3d& force_N) { m_push.col(link) += force_N; }
  bool cableBroken(int cable) const { return m_broken[static_cast<std::size_t>(cable)]; }
  const MujocoModel& mujoco() const { return m_mj; }
  /// The environment's pieces (geoms) the links may touch now: the rest are set aside (below).
  int activeEnvironmentGeoms() const { return m_active_env_geoms; }

  /// How often the pieces near the links are chosen again (steps), and the room they are chosen
  /// with (m): 10 steps (of 1 ms on the shipped arm: fewer ms where the step is cut), 20 mm.
  static constexpr int kCullSteps = 10;
  static constexpr double kCullMarginM = 0.02;

 private:
  void readState();
  void chooseTimestep();
  // MuJoCo 2.2 has no midphase: every step it tests each link against each of the environment's
  // pieces (pipe-elbow's wall is 432) by their bounding spheres and, where those meet (a link in a
  // pipe meets every long stave round it), by the exact box–capsule test; that cost the control
  // thread more than the rest of the physics (the pipe-elbow run: 33 s; with no piece at all, 9 s).
  // Every kCullSteps steps a piece further than kCullMarginM from every link (bounding spheres,
  // then for boxes the capsule's axis sampled every 20 mm) is set aside (conaffinity 0, which
  // MuJoCo filters before any geometry): nothing on the arm moves 20 mm in 10 ms, and MuJoCo makes
  // a contact only at a distance of 0 (no geom margin), so the contacts are the same.
  void cullEnvironment();
  std::vector<int> m_env_geoms, m_link_geoms;
  std::vector<int> m_geom_solid, m_geom_link;  // per geom: its solid (environment index) or link, else −1
  std::vector<bool> m_broken;
  Eigen::VectorXd m_slip;
  Eigen::Matrix3Xd m_push;      // per link (0: the base tube)
  std::vector<int> m_link_body;  // per link, its MuJoCo body
  mutable Eigen::VectorXd m_link_best;  // linkContactForces' largest single contact per link (sized once)
  std::vector<int> m_env_conaffinity;
  int m_steps_since_cull = 0, m_active_env_geoms = 0;
  double m_unstable_at_s = -1.0;
  double m_growth = 0.0;
  int m_substeps = 1;
  int m_unstable_dof = -1;
  const model::ArmModel& m_arm;
  MujocoModel m_mj;
  std::vector<int> m_qpos, m_dof;  // per angle index [α1, β1, …]
  int m_feed_qpos = 0, m_feed_dof = 0;
  Eigen::VectorXd m_path0, m_angles, m_rates, m_path, m_stretch, m_tension, m_torque, m_damping;
  Eigen::MatrixXd m_jacobian;
  std::vector<double> m_joint_load;
};

}  // namespace cdhm::sim
