#pragma once
// Moving the tip directly (issue 15), the two modes beside follow the leader (live_steering.h):
// - pointing: the feed fixed, the tip's direction turned at the commanded yaw and pitch rates (rad/s,
//   in the tip frame: yaw toward its +y, pitch toward its +z) by the distal joints alone (the last
//   kPointingJoints); every other joint is held exactly;
// - Cartesian jog: the tip moved along x, y and z of the base frame at the commanded velocity by
//   resolved rate over every joint and the feed: each cycle a damped least-squares step toward the
//   tip's target (its last target plus v·dt, so the model does not drift), weighted so that the
//   motion goes where it changes the body least: the feed first, then the distal joints, the
//   base-side ones last (their cost grows kJogWeightRatio-fold per joint toward the base). The body
//   keeps its shape as far as the redundancy allows.
// The commanded velocity or rate is reached at an acceleration limit (the feed's for the jog), so
// the feed never steps. A step that would take a joint beyond 98 % of its soft limit, a cable beyond
// its travel less LiveSteering::kCableMargin_m, or the feed beyond its stroke is not taken: the tip
// stops (the target is where the tip is) with the reason, until the command changes.
//
// After construction everything is real-time safe (no allocation); one thread at a time.

#include <Eigen/Core>
#include <cstdint>

#include "core/model/arm_model.h"
#include "core/model/kinematics.h"
#include "core/planning/live_steering.h"

namespace cdhm::planning {

class TipMotion {
 public:
  enum class Mode : std::uint8_t { kPoint, kJog };
  static constexpr int kPointingJoints = 3;
  static constexpr double kMaxJogSpeed_m_s = 0.02;
  static constexpr double kMaxTurnRate_rad_s = 0.3;
  static constexpr double kTurnAccel_rad_s2 = 1.5;
  static constexpr double kJogWeightRatio = 4.0;
  /// Joints are kept within this fraction of their soft limit.
  static constexpr double kLimitFraction = 0.98;

  /// For `arm` (kept by reference); the motors' travel counts from L(θ_0) = `path_initial_m`.
  TipMotion(const model::ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& path_initial_m);
  void setCableReference(const Eigen::Ref<const Eigen::VectorXd>& path_initial_m) { m_path_initial_m = path_initial_m; }

  /// Starts `mode` from `angles_rad` at `feed_m`, at rest. False with the reason when that shape is
  /// beyond a limit. @note real-time safe.
  bool begin(Mode mode, const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m, SteerStop& why);
  /// Jog: the tip's velocity in the base frame (m/s, its length limited to kMaxJogSpeed_m_s).
  /// Pointing: (0, yaw rate, pitch rate) in rad/s (limited to kMaxTurnRate_rad_s).
  void setCommand(const Eigen::Vector3d& command);
  void release() { setCommand(Eigen::Vector3d::Zero()); }
  /// One cycle: the joint targets and the feed setpoint. @note real-time safe.
  void step(double dt_s, Eigen::Ref<Eigen::VectorXd> desired_rad, double& feed_setpoint_m);

  Mode mode() const { return m_mode; }
  bool active() const { return m_active; }
  /// Whether the tip moves now (the commanded velocity or rate not yet ramped down to zero).
  bool moving() const { return m_rate.squaredNorm() > 0.0; }
  const Eigen::Vector3d& command() const { return m_command; }
  /// The tip (P_{N+1} plus the end-effector offset) and the distal direction at the setpoint.
  const Eigen::Vector3d& tip() const { return m_pose.tip_m; }
  Eigen::Vector3d direction() const { return m_pose.link_rotation.back().col(0); }
  const Eigen::VectorXd& angles() const { return m_q; }
  double feed() const { return m_feed_m; }
  /// Motor travel L(θ_0) − L(θ) of every cable at the setpoint, in m; the feed's speed now, m/s.
  const Eigen::VectorXd& cableTravel() const { return m_pull; }
  double feedSpeed() const { return m_feed_speed_m_s; }
  int stopCount() const { return m_stops; }
  const SteerStop& lastStop() const { return m_last_stop; }
  bool blocked() const { return m_blocked; }

 private:
  bool check(const Eigen::VectorXd& q, double feed_m, SteerStop& why);
  void stepJog(double dt_s);
  void stepPoint(double dt_s);
  void stopFor(const SteerStop& why);

  const model::ArmModel& m_arm;
  Mode m_mode = Mode::kJog;
  bool m_active = false, m_blocked = false;
  Eigen::VectorXd m_path_initial_m, m_lengths, m_pull, m_check_pull, m_q, m_q_next, m_dq, m_w;
  double m_feed_speed_m_s = 0;
  Eigen::MatrixXd m_Jp, m_Jd, m_JW;
  model::ArmPose m_pose;
  double m_feed_m = 0, m_feed_next_m = 0;
  Eigen::Vector3d m_command = Eigen::Vector3d::Zero(), m_rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_target_tip = Eigen::Vector3d::Zero(), m_target_dir = Eigen::Vector3d::UnitX();
  Eigen::Vector3d m_last_stop_tip = Eigen::Vector3d::Zero();
  int m_stops = 0;
  SteerStop m_last_stop, m_scratch;
};

}  // namespace cdhm::planning
