#pragma once
// Sensor-model consistency (issue 8, item 2): while the arm runs, each joint sensor's measured angle
// is compared with the angle the motors imply. The 24 implied angles q̂ are the least-squares
// solution of the 36 cable equations
//     l_jm = L_j(θ_0) − L_j(q̂) + ε_model,j
// (Eq. 9 solved for the angles, with the controller's model of each cable's stretch in place of the
// unmeasured one), by Gauss-Newton with the analytic path Jacobian. The residual per sensor is
// q_meas − q̂, filtered by a moving mean; a persistent filtered residual raises "drift", a sensor
// whose count stays within ±1 while its implied angle moves raises "stuck". The monitor only
// warns; ControlCycle holds the arm on a stuck warning (a drift is left a warning). Thresholds
// and why: docs/sensor-consistency.md.
// QtCore-free, Eigen + std; real-time safe once constructed (no allocation in update()).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/model/arm_model.h"
#include "core/model/event_ring.h"
#include "core/model/kinematics.h"

namespace cdhm::control {

/// The monitor's settings. The defaults are set from the residuals measured on the simulated arm
/// with margin (docs/sensor-consistency.md); the arm file has no section for them (yet).
struct SensorConsistencyConfig {
  double period_s = 0.01;          ///< evaluate every 10 ms of control time (1 kHz loop: every 10th cycle)
  double window_s = 0.5;           ///< moving mean of the residual over this long
  int max_iterations = 4;          ///< Gauss-Newton iterations per evaluation, at most
  double drift_threshold_deg = 0.5;  ///< |filtered residual| beyond this, for drift_persist_s: "drift"
  double drift_persist_s = 1.0;
  double clear_fraction = 0.5;     ///< a drift clears below clear_fraction · threshold ...
  double clear_persist_s = 1.0;    ///< ... held this long
  int stuck_counts = 1;            ///< a count within ±this of where it was counts as not moving
  double stuck_move_deg = 1.0;     ///< implied motion meanwhile that makes the sensor "stuck"
  int unstuck_counts = 3;          ///< a stuck warning clears once the count moves by more than this
  /// Adds to the given stretch model the least-norm stretch that balances the change of the links'
  /// gravity torque since θ_0 (which the controller's torque balance leaves to its feedback).
  bool gravity_stretch = true;
};

enum class SensorStatus : std::uint8_t { kOk = 0, kDrift = 1, kStuck = 2 };

/// A warning raised or cleared (fixed size: no allocation when queued).
struct SensorWarning {
  enum class Kind : std::uint8_t { kDrift, kStuck, kCleared };
  Kind kind = Kind::kDrift;
  int sensor = 0;            ///< index 2·(joint−1) + axis
  double t_s = 0;
  double residual_deg = 0;   ///< filtered q_meas − q̂ when raised or cleared
  double implied_move_deg = 0;  ///< kStuck: how far the implied angle moved while the count did not
  double persisted_s = 0;    ///< kDrift: how long the filtered residual was beyond the threshold
  std::array<char, 120> text{};  ///< English, for logs and tests ("joint 3 β: …")
};

/// "joint 3 β" for sensor index 5 (UTF-8).
void sensorName(int sensor, char* out, std::size_t size);

class SensorConsistency {
 public:
  SensorConsistency(const model::ArmModel& model, const SensorConsistencyConfig& config = {});

  const SensorConsistencyConfig& config() const { return m_config; }

  /// Forgets the filters and the count anchors (the statuses and raised warnings stay): call when
  /// the arm (re)starts running. The next estimate starts from the measured angles.
  void restart();

  /// One control cycle while Running: evaluates when period_s has passed since the last evaluation
  /// (returns true then). `motor_actuation_m` is l_jm since the latch, `path_initial_m` L(θ_0),
  /// `eps_model_m` the controller's model of each cable's stretch, `theta0_rad` the latched angles
  /// (for the gravity stretch). With `judge` false the residuals are computed and shown but no
  /// status changes (a stretch model too coarse to judge by: the laws other than
  /// puller-follower-ff). @note real-time safe.
  bool update(double t_s, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
              const Eigen::Ref<const Eigen::VectorXi>& counts,
              const Eigen::Ref<const Eigen::VectorXd>& motor_actuation_m,
              const Eigen::Ref<const Eigen::VectorXd>& path_initial_m,
              const Eigen::Ref<const Eigen::VectorXd>& eps_model_m,
              const Eigen::Ref<const Eigen::VectorXd>& theta0_rad, bool judge = true);

  /// The Gauss-Newton estimate alone, from `start_rad`, into implied(): the angles that best explain
  /// the motors. Returns the iterations used. @note real-time safe.
  int estimate(const Eigen::Ref<const Eigen::VectorXd>& start_rad,
               const Eigen::Ref<const Eigen::VectorXd>& motor_actuation_m,
               const Eigen::Ref<const Eigen::VectorXd>& path_initial_m,
               const Eigen::Ref<const Eigen::VectorXd>& eps_model_m);

  /// The least-norm stretch (m) whose tensions balance the change of the links' gravity torque
  /// between `theta0_rad` and `angles_rad`: J(θ)ᵀ·K·δ = Q_g(θ) − Q_g(θ_0), δ = K⁻¹·J(JᵀJ)⁻¹·(…),
  /// with Q_g = −∂V/∂θ of the link masses at their centres (z up, standard gravity). Into
  /// gravityStretch(). @note real-time safe.
  void computeGravityStretch(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad,
                             const Eigen::Ref<const Eigen::VectorXd>& angles_rad);
  const Eigen::VectorXd& gravityStretch() const { return m_gravity_eps; }

  /// q̂ of the last evaluation (rad).
  const Eigen::VectorXd& implied() const { return m_implied; }
  /// q_meas − q̂ of the last evaluation (rad).
  const Eigen::VectorXd& residual() const { return m_residual; }
  /// Its moving mean over window_s (rad; the mean of what is there until the window is full).
  const Eigen::VectorXd& filteredResidual() const { return m_filtered; }
  const std::vector<SensorStatus>& status() const { return m_status; }
  /// Whether at least one evaluation has been made since construction.
  bool valid() const { return m_evaluations > 0; }
  std::uint64_t evaluations() const { return m_evaluations; }
  /// RMS of the cable equations' residual at q̂ (m): how well any angles explain the motors.
  double fitRms() const { return m_fit_rms; }

  /// The warning numbered `next` (from 0), if there is one; advances `next`. Skips ahead past
  /// warnings overwritten in the 64-entry ring.
  bool takeWarning(std::uint64_t& next, SensorWarning& out) const { return m_warnings.take(next, out); }
  std::uint64_t warningCount() const { return m_warnings.count(); }

 private:
  void judge(double t_s);
  void judgeStuck(double t_s, const Eigen::Ref<const Eigen::VectorXi>& counts);
  /// Q_g(θ) = −∂V/∂θ into `out` (forward differences of the links' potential energy).
  void gravityTorque(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, Eigen::Ref<Eigen::VectorXd> out);
  /// computeGravityStretch() with Q_g(θ_0) as last computed.
  void gravityStretchAt(const Eigen::Ref<const Eigen::VectorXd>& angles_rad);
  /// The links' potential energy at θ; keeps the chain's frames (m_pose) and the partial sums
  /// before each joint (m_potential_before) for potentialFrom().
  double potential(const Eigen::Ref<const Eigen::VectorXd>& angles_rad);
  /// The same at `angles_rad`, which equal potential()'s last angles before joint `joint`
  /// (0-based): the chain from that joint on, from the frames and partial sum kept there. The same
  /// arithmetic as the whole chain, so the same bits.
  double potentialFrom(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, int joint);
  void raise(SensorWarning::Kind kind, int sensor, double t_s, double residual_deg, double move_deg);

  const model::ArmModel& m_arm;
  SensorConsistencyConfig m_config;
  int m_window = 1;  ///< evaluations in the moving mean
  double m_last_eval_s = -1e300;
  bool m_have_estimate = false;
  std::uint64_t m_evaluations = 0;
  double m_fit_rms = 0;
  // Gauss-Newton (preallocated).
  Eigen::VectorXd m_implied, m_target, m_path, m_cable_residual, m_gradient, m_delta;
  Eigen::MatrixXd m_jac, m_normal;
  Eigen::LDLT<Eigen::MatrixXd> m_ldlt;
  /// m_path, m_jac, m_normal and m_ldlt are L, J, JᵀJ and its factors at m_factored_at (set by the
  /// gravity stretch, taken by the first Gauss-Newton iteration).
  Eigen::VectorXd m_factored_at;
  bool m_factored = false;
  // Gravity stretch (preallocated).
  Eigen::VectorXd m_gravity_eps, m_eps_total, m_q_work, m_torque, m_torque0, m_torque_rhs;
  model::ArmPose m_pose;
  std::vector<double> m_potential_before;  ///< Σ of the heights of links 0..i−1 (index i)
  // Residuals and their moving mean: a ring of m_window evaluations per sensor.
  Eigen::VectorXd m_residual, m_filtered, m_sum;
  Eigen::MatrixXd m_ring;  ///< angles × window
  int m_ring_pos = 0, m_ring_fill = 0;
  // Per sensor.
  std::vector<SensorStatus> m_status;
  std::vector<double> m_over_since, m_under_since, m_anchor_implied;
  std::vector<int> m_anchor_count;
  std::vector<bool> m_anchor_valid;
  model::EventRing<SensorWarning, 64> m_warnings;
};

}  // namespace cdhm::control
