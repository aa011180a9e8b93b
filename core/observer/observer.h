#pragma once
// The state observer (issue 30, design/observer.md, docs/observer.md): every control cycle, beside
// the controller, on what every arm gives (motor encoders, joint sensors, feed) and the arm model.
//  - Fused joint angles: the motors' motion through the cable equations (Δθ_m = −(JᵀKJ)⁻¹JᵀK·Δl,
//    the cables' stretch taken as constant over a cycle) corrected toward the potentiometers by a
//    first-order complementary filter: the motors' resolution where the arm moves, the sensors'
//    absolute reference over time_constant_s.
//  - The tip from the fused angles; each cable's tension from its elongation since the latch,
//    T̂_j = T_j(latch) + k_j·(Δl_j − (L_j(θ_0) − L_j(θ̂))), never below 0.
//  - The external generalized force: what the cables (−Jᵀ·T̂), gravity, the joints' viscous
//    damping and the links' inertia (a generalized-momentum observer, De Luca's: no acceleration
//    is differentiated; the rates an α-β filter's on the sensors) do not explain, less the dry
//    friction the model bounds it by (each axis: joint_friction + μ_pin·r_pin·Σ T̂ of the cables
//    passing that joint).
//  - Isolation: that residual is explained, weighted by its noise (the fused angles' through
//    JᵀKJ, the rates' through the inertia M, the friction), by one force normal to one link (2
//    unknowns, the link's contact Jacobian at its tube's middle), by one cable's lost
//    tension (break or slip: 1 unknown along that cable's path Jacobian), or by one sensor's offset
//    (1 unknown along that axis's column of the cables' joint stiffness JᵀKJ). The hypothesis that
//    explains it best names the event; a sensor is left to the consistency monitor.
// Eigen + std, and core/env for the known solids; real-time safe once constructed: update()
// allocates nothing (observer_test), but for the clearance query of a contact once decided.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/model/arm_model.h"
#include "core/model/event_ring.h"
#include "core/model/kinematics.h"

namespace cdhm::env {
struct Environment;
class Clearance;
struct ArmBody;
struct ClearanceResult;
}  // namespace cdhm::env

namespace cdhm::observer {

/// Tuning that is not the arm file's (the defaults are measured on the simulated arm, docs/observer.md).
struct ObserverTuning {
  double fusion_time_constant_s = 0.2;  ///< the sensors' weight in the fused angles: dt / this per cycle
  double max_deviation_sigma = 3.0;       ///< the fused angles stay within this many of the sensors' noise of them
  double residual_time_constant_s = 0.02;  ///< the momentum observer's 1/K
  double noise_floor_Nm = 0.005;         ///< each axis's residual noise at least this
  double angle_noise_rad = 1.0e-4;       ///< the fused angles' noise (the residual's through JᵀKJ)
  double detect_chi2 = 30.0;             ///< whitened residual beyond the axes' count by this: something to explain
  double explained_fraction = 0.9;        ///< or a hypothesis explains this share of the whitened residual
  int persist_cycles = 2;                ///< a hypothesis must hold this many cycles in a row
  int sensor_persist_cycles = 30;        ///< a sensor's, only reported, this many (the motions' own transients are shorter)
  double expected_distance_m = 0.002;    ///< a known solid within this of the link: an expected contact
  /// A cable's lost tension (its residual's lag undone) beyond this share of its estimate: a break
  /// (measured, docs/observer.md: breaks 0.78-0.97, 2 mm slips 0.58-0.62, and 0.92 for cable 14's,
  /// whose true tension the slip took to 0 N for 40 ms).
  double break_fraction = 0.7;
  double min_slip_m = 0.001;             ///< a cable is named for no less loss than this slip's (half the issue's 2 mm)
  bool dynamics = true;                  ///< the links' inertia in the residual (the momentum observer)
  double rate_acceleration_rad_s2 = 1.0;   ///< the joints' acceleration the rate filter tracks (its α-β gains)
};

/// One thing the observer decided (fixed size: queued without allocation).
struct ObserverEvent {
  enum class Kind : std::uint8_t { kContact, kCableBreak, kCableSlip, kOverTension, kSensor };
  Kind kind = Kind::kContact;
  double t_s = 0;
  int link = 0;      ///< kContact: 1-based link
  int cable = -1;    ///< cable events: 0-based cable
  int sensor = -1;   ///< kSensor: index 2·(joint−1) + axis
  double force_N = 0;  ///< kContact: |F|; cable events: the tension lost or (kOverTension) reached
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< kContact: F / |F| in the base frame
  double slip_mm = 0;  ///< kCableSlip: the lengthening that explains the lost tension
  bool expected = false;  ///< kContact: a known solid is within expected_distance_m of the link
  bool holds = false;     ///< the arm holds for it (observer.on_contact, always for cable events)
  std::array<char, 120> text{};  ///< English, for the event log and tests
};

const char* eventKindName(ObserverEvent::Kind kind);

/// What the observer knows after a cycle (sized once).
struct ObserverEstimate {
  bool valid = false;              ///< latched and updated at least once
  Eigen::VectorXd angles_rad;      ///< fused [α1, β1, …]
  Eigen::Vector3d tip_m = Eigen::Vector3d::Zero();
  Eigen::VectorXd tension_N;       ///< per cable
  Eigen::VectorXd ext_torque_Nm;   ///< per axis, beyond the friction bound (0 within it)
  Eigen::VectorXd residual_Nm;     ///< per axis, before the friction bound
  Eigen::VectorXd friction_Nm;     ///< each axis's dry-friction bound this cycle
  double chi2 = 0;                 ///< the residual whitened by its noise, squared (about the axes' count when all is explained)
  int contact_link = 0;            ///< the link the present contact is on (0: none)
  double contact_force_N = 0;
  Eigen::Vector3d contact_direction = Eigen::Vector3d::Zero();  ///< of the force on the link, base frame
  Eigen::Vector3d contact_point_m = Eigen::Vector3d::Zero();    ///< where it is taken to act (the tube's middle)
  /// The present contact was decided as expected (a known solid at that link, ±1): false while
  /// it is still a candidate or was decided unexpected.
  bool contact_expected = false;
};

class Observer {
 public:
  Observer(const model::ArmModel& arm, const model::ObserverParams& params, const ObserverTuning& tuning = {});
  ~Observer();
  Observer(const Observer&) = delete;
  Observer& operator=(const Observer&) = delete;

  /// The known solids (the environment file; may be null): a contact where one lies within
  /// expected_distance_m of the link is expected. Not real-time.
  void setEnvironment(std::shared_ptr<const env::Environment> environment);
  const model::ObserverParams& params() const { return m_params; }
  void setParams(const model::ObserverParams& params) { m_params = params; }

  /// The initial status (ControlCycle's latch): the angles, the motors and each cable's tension
  /// then (the arm's measurement where it has one, else the pretension target). Forgets every
  /// fault and contact. With `balance` (a tension read from the drives' currents, a few newtons
  /// off each cable) the first update changes them as little as makes them hold the resting arm,
  /// as for the guess below. @note real-time safe.
  void latch(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, const Eigen::Ref<const Eigen::VectorXd>& motor_m,
             const Eigen::Ref<const Eigen::VectorXd>& tension_N, bool balance = false);
  /// The same for an arm that measures no tension: every cable at `tension_N` (the pretension's
  /// target), changed by the first update as little as makes them hold the resting arm against
  /// gravity (the guess would otherwise stand in the residual as an external torque).
  void latch(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, const Eigen::Ref<const Eigen::VectorXd>& motor_m,
             double tension_N);
  bool latched() const { return m_latched; }
  /// The contact present now is known to the operator (Start after a hold): only a new one (another
  /// link, or threshold more force) is decided again. @note real-time safe.
  void acceptPresentContact();

  /// One cycle: the sensors' angles, the motors' positions, the feed; `measured_tension_N` the
  /// arm's own tension measurement or nullptr. Decides events (takeEvent). @note real-time safe.
  void update(double t_s, double dt_s, const Eigen::Ref<const Eigen::VectorXd>& sensor_angles_rad,
              const Eigen::Ref<const Eigen::VectorXd>& motor_m, double feed_m, const Eigen::VectorXd* measured_tension_N);

  const ObserverEstimate& estimate() const { return m_est; }
  /// The event numbered `next` (from 0), if there is one; advances `next` (64-entry ring).
  bool takeEvent(std::uint64_t& next, ObserverEvent& out) const { return m_events.take(next, out); }
  std::uint64_t eventCount() const { return m_events.count(); }
  /// Whether cable `cable` is known broken (its tension estimate is 0 from then on).
  bool cableBroken(int cable) const { return m_broken[static_cast<std::size_t>(cable)]; }
  /// The world direction of every joint axis at the last update (for tests).
  const Eigen::Matrix3Xd& axes() const { return m_axis; }

  /// The contact Jacobian of a point p on link `link` (1-based): row k is w_k × (p − o_k), so the
  /// torque on axis k of a force F at p is row(k)·F (and p's velocity is Σ row(k)·θ̇_k). Rows of
  /// the axes beyond the link are zero. Into `out` (2N × 3).
  void contactJacobian(int link, const Eigen::Vector3d& point, Eigen::Ref<Eigen::MatrixXd> out) const;
  /// The generalized gravity force Q_g at the last update's angles (for tests).
  const Eigen::VectorXd& gravityTorque() const { return m_gravity; }

 private:
  void latchAt(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, const Eigen::Ref<const Eigen::VectorXd>& motor_m);
  void balanceLatchTensions();
  void fuse(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& sensor_angles_rad, const Eigen::Ref<const Eigen::VectorXd>& motor_m);
  void rates(double dt_s, const Eigen::Ref<const Eigen::VectorXd>& sensor_angles_rad);
  void kinematics(double feed_m);
  void tensions();
  void residual(double dt_s);
  void inertia();
  /// One hypothesis for the residual: what, which link/cable/sensor, the whitened squared residual
  /// it leaves (with its unknowns' cost), a contact's force, a cable's lost tension or a sensor's offset.
  struct Hypothesis {
    enum Kind { kNone = -1, kContact = 0, kCable = 1, kSensor = 2 };
    Kind kind = kNone;
    int index = -1;
    double cost = 0;
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    double scalar = 0;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< a contact's point on its link
  };
  /// Σ's factor and the whitened residual into m_e; its squared norm.
  double whiten();
  Hypothesis bestHypothesis(double total);
  void isolate(double t_s);
  void decide(double t_s, const Hypothesis& h);
  /// Cable `cable`'s lost tension fitted to the residual with its lag undone (N).
  double unlaggedLoss(int cable);
  bool expectedAt(int link);

  const model::ArmModel& m_arm;
  model::ObserverParams m_params;
  ObserverTuning m_tuning;
  std::shared_ptr<const env::Environment> m_env;
  std::unique_ptr<env::Clearance> m_clearance;
  std::unique_ptr<env::ArmBody> m_body;
  std::unique_ptr<env::ClearanceResult> m_clear_result;
  model::ArmPose m_clear_pose;

  bool m_latched = false, m_first = true;
  ObserverEstimate m_est;
  // Latch.
  Eigen::VectorXd m_avg;  // the sensors' mean before the latch
  double m_avg_time_s = -1;  // how long m_avg has averaged (< 0: nothing yet)
  bool m_balance_latch = false;
  double m_sensor_noise_rad = 0;
  Eigen::VectorXd m_theta0, m_motor0, m_tension0, m_path0, m_slip_N;
  std::vector<bool> m_broken;
  // Fusion.
  Eigen::VectorXd m_motor_prev, m_dmotor, m_dtheta;
  // The joints' rates: an α-β filter on the sensors (the fused angles follow the sensors' counts
  // where the motors' prediction runs off; their differences are too noisy for the momentum).
  Eigen::VectorXd m_rate_angle, m_rates;
  double m_rate_alpha = 0, m_rate_beta = 0, m_rate_dt_s = 0;
  Eigen::MatrixXd m_kj, m_normal;
  Eigen::LDLT<Eigen::MatrixXd> m_ldlt;
  // Kinematics at the fused angles.
  model::ArmPose m_pose;
  Eigen::VectorXd m_path, m_gravity, m_cable_torque;
  Eigen::MatrixXd m_jac;         // ∂L/∂θ at θ̂
  Eigen::Matrix3Xd m_axis, m_origin, m_com;  // per axis; m_com per link (1..N at index i−1)
  // Momentum observer.
  Eigen::VectorXd m_momentum, m_momentum0, m_integral, m_r;
  Eigen::VectorXd m_r_prev, m_r_now;  // the last cycle's residual; unlaggedLoss's scratch
  double m_lag_gain = 1.0;
  Eigen::MatrixXd m_inertia;      // M(θ̂), 2N × 2N
  Eigen::Matrix3Xd m_jv, m_jw;    // one link's velocity Jacobian and I·J_ω (3 × 2N)
  // Residual, noise, isolation.
  Eigen::VectorXd m_excess, m_e;
  Eigen::MatrixXd m_sigma, m_cj2, m_wj, m_ws;
  Eigen::LLT<Eigen::MatrixXd> m_llt;
  Eigen::MatrixXd m_cj;          // one link's contact Jacobian (2N × 3)
  Eigen::MatrixXd m_cj_ends;     // every link's whitened contact columns at its tube's two ends (2N × 4N)
  int m_candidate_kind = -1, m_candidate_index = -1;
  int m_candidate_cycles = 0;  // the same hypothesis decidable this many cycles in a row
  int m_quiet_cycles = 0;      // nothing to explain this many cycles in a row (a contact is then over)
  int m_settle_cycles = 0;     // cycles left after a cable event in which nothing is decided
  // The contact accepted by the operator (acceptPresentContact) and the one last reported.
  int m_accepted_link = 0;
  double m_accepted_force = 0;
  int m_reported_link = 0;
  double m_reported_force = 0;
  bool m_reported_expected = false;
  std::vector<bool> m_over_reported;
  model::EventRing<ObserverEvent, 64> m_events;
};

}  // namespace cdhm::observer
