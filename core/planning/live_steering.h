#pragma once
// Steering live (follow the leader, issue 15; shared/design/environment.md "Steering live"): each
// control cycle the operator's command — a feed speed and the curvature of the tip's path in the
// tip frame, per metre of feed — moves the feed reference, grows the leader at the tip
// (leader_path.h) and places the body on the leader by tip following (tip_following_planner.h).
// Feeding back retraces the leader; feeding in again after backing out grows it anew from where the
// tip is.
//
// Limits that explain themselves:
// - a curvature beyond what the joints can follow is clamped to the planar limit 2·sin(θ_soft/2)/p
//   (path_check.h: consecutive equal chords of a circle turn by 2·asin(κp/2)), less 0.1 % so that a
//   full command never ends on the limit by rounding; each episode of clamping is counted;
// - a feed that would take a cable beyond its travel (less kCableMargin_m kept for the controller's
//   corrections), a joint beyond its soft limit, a joint centre off the leader by more than
//   kLeaveLeader_m (joint 1 cannot leave the feed axis) is not taken: every cycle a probe plans the
//   feed one braking distance (v²/2a + one cycle + kProbeMargin_m) ahead, and when the probe fails
//   the feed brakes at its acceleration limit and stops short, with the reason ("cable 7 would need
//   +48.3 mm of motor travel, …"); toward an end of the feed's stroke, which is known, the speed is
//   capped by √(2a·d) so that it arrives there exactly and stops, with that as the reason. A
//   direction stopped by the probe stays blocked
//   until the command changes (the feed reversed or let go, or the curvature changed by more than
//   2 % of its limit). Independently of the probe, a step whose own plan fails is never taken: the
//   feed holds where it is. So no setpoint beyond the limits leaves this class (a property test over
//   10⁴ random command sequences, live_steering_test.cpp).
//
// Everything after construction is real-time safe (no allocation, no blocking): the control thread
// steps it. One thread at a time.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "core/model/arm_model.h"
#include "core/model/kinematics.h"
#include "core/planning/leader_path.h"
#include "core/planning/path_execution.h"
#include "core/planning/tip_following_planner.h"

namespace cdhm::planning {

/// What the operator (or a script) asks for. Held until the next command.
struct SteerCommand {
  double feed_m_s = 0;         ///< feed speed, signed: > 0 feeds in
  double yaw_rad_per_m = 0;    ///< curvature toward the tip frame's +y (the sense of α)
  double pitch_rad_per_m = 0;  ///< curvature toward the tip frame's +z (the sense of β)
};

/// Why the feed stopped.
enum class SteerStopKind : std::uint8_t { kNone, kCableTravel, kJointLimit, kLeavesLeader, kFeedStroke, kLeaderFull };
const char* steerStopKindName(SteerStopKind k);

/// One stop of the feed, with its reason as a sentence.
struct SteerStop {
  SteerStopKind kind = SteerStopKind::kNone;
  double feed_m = 0;  ///< feed reference when it was decided
  int direction = 0;  ///< +1 feeding in, −1 feeding back
  std::array<char, 200> reason{};
};

class LiveSteering {
 public:
  /// Cable margin kept for the controller's corrections, in m.
  static constexpr double kCableMargin_m = 0.002;
  /// A planned joint centre further than this from the leader stops the feed, in m.
  static constexpr double kLeaveLeader_m = 0.001;
  /// Beyond the braking distance, how far ahead the probe plans, in m.
  static constexpr double kProbeMargin_m = 0.002;
  /// A stop of the same kind in the same direction within this much feed of the last one, with the
  /// operator still pushing that way, is the same stop (a stick moving at the limit), in m.
  static constexpr double kSameStop_m = 0.005;

  /// For `arm` (kept by reference: it must outlive this). `path_initial_m`: the cable path lengths
  /// L(θ_0) the motors' travel is measured from (the latch of the pretension; motor travel of a
  /// plan is L(θ_0) − L(θ)). Allocates everything it will need.
  LiveSteering(const model::ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& path_initial_m);

  /// A new reference L(θ_0) for the motors' travel (after a new latch), from the next begin() on.
  /// @note real-time safe (same size: no allocation).
  void setCableReference(const Eigen::Ref<const Eigen::VectorXd>& path_initial_m) { m_path_initial_m = path_initial_m; }
  /// Whether begin() has succeeded (and no failed begin since).
  bool active() const { return m_active; }
  /// The cable travel limits the steering keeps to (the motors' less kCableMargin_m), in m.
  double cableLimitLow() const { return m_arm.motors.travel_min_m + kCableMargin_m; }
  double cableLimitHigh() const { return m_arm.motors.travel_max_m - kCableMargin_m; }

  /// Starts steering from the arm's shape `angles_rad` at feed `feed_m` (the leader becomes its
  /// backbone), at rest, with a zero command. False, with the reason, when that shape is itself
  /// beyond a limit (then nothing changes). @note real-time safe.
  bool begin(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m, SteerStop& why);

  /// The command from now on: the feed speed limited to the feed's maximum, the curvature clamped
  /// (counted). @note real-time safe.
  void setCommand(const SteerCommand& command);
  /// Releasing the dead-man: the same as a zero command (the feed brakes to a stop and holds).
  void release() { setCommand(SteerCommand{}); }

  /// One cycle: moves the feed reference by dt under the command and the limits, grows or retraces
  /// the leader, and writes the joint targets and the feed setpoint. @note real-time safe.
  void step(double dt_s, Eigen::Ref<Eigen::VectorXd> desired_rad, double& feed_setpoint_m);

  /// The command after clamping, and whether its curvature is clamped now.
  const SteerCommand& command() const { return m_applied; }
  bool curvatureClamped() const { return m_clamped_now; }
  /// Episodes of clamping since begin().
  int clampCount() const { return m_clamps; }
  /// The curvature limit, in rad/m (the planar limit less 0.1 %).
  double curvatureLimit() const { return m_curvature_limit; }

  double feed() const { return m_feed_m; }
  double feedSpeed() const { return m_speed_m_s; }
  double feedAccel() const { return m_accel; }
  /// Where steering began.
  double feedAtBegin() const { return m_begin_feed_m; }
  /// Stops since begin() (the same stop met again while the operator keeps pushing counts once),
  /// and the last one (kind kNone before any).
  int stopCount() const { return m_stops; }
  const SteerStop& lastStop() const { return m_last_stop; }
  /// +1 / −1 while that feed direction is blocked by a stop, else 0.
  int blockedDirection() const { return m_blocked; }

  /// The plan of the present setpoint and the leader it is on.
  const TipFollowingPlan& plan() const { return m_plan; }
  const LeaderPath& leader() const { return m_leader; }
  const TipFollowingChain& chain() const { return m_chain; }
  /// Motor travel L(θ_0) − L(θ) of every cable at the present plan, in m.
  const Eigen::VectorXd& cableTravel() const { return m_pull; }

  /// The shape `angles_rad` makes at `feed_m` against the leader (joint centres and the tip, each
  /// searched near its target). @note real-time safe; one thread at a time.
  PathDeviation deviation(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m) const;

 private:
  // Whether the plan `p` at feed `feed_m` is within every limit; otherwise `why` says which.
  bool check(const TipFollowingPlan& p, double feed_m, SteerStop& why);
  // Records a stop; stopFor also blocks its direction.
  void note(const SteerStop& why);
  void stopFor(const SteerStop& why);

  const model::ArmModel& m_arm;
  TipFollowingChain m_chain;
  LeaderPath m_leader;
  Eigen::VectorXd m_path_initial_m, m_lengths, m_pull, m_check_pull;
  TipFollowingPlan m_plan, m_candidate, m_probe;
  double m_curvature_limit = 0, m_accel = 0;
  double m_feed_m = 0, m_speed_m_s = 0, m_begin_feed_m = 0;
  SteerCommand m_applied;
  bool m_clamped_now = false, m_active = false;
  int m_clamps = 0, m_stops = 0, m_blocked = 0;
  int m_stroke_noted = 0;
  double m_last_stop_at_m = 0;  // feed reference at the last counted stop
  bool m_let_go = false;         // the command left the last stop's direction since it  // the end of the stroke last noted as a stop (its direction), until it moves away
  double m_blocked_yaw = 0, m_blocked_pitch = 0;
  SteerStop m_last_stop, m_scratch_stop;
  mutable model::ArmPose m_pose;
};

/// Whether every cable's motor travel L(θ_0) − L(θ) at `angles_rad` (L(θ_0) = `path_initial_m`) is
/// within what steering keeps to: the motors' travel less LiveSteering::kCableMargin_m. `lengths_m`
/// and `travel_m` (one entry per cable) receive L(θ) and the travel; otherwise `why` names the cable.
/// Shared by follow the leader and the tip's modes. @note real-time safe.
bool cableTravelWithinLimits(const model::ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& angles_rad,
                             const Eigen::Ref<const Eigen::VectorXd>& path_initial_m, Eigen::VectorXd& lengths_m,
                             Eigen::VectorXd& travel_m, SteerStop& why);

}  // namespace cdhm::planning
