#pragma once
// Steering live in the control thread (issue 15): the loop's third motion source beside the target
// sequence and the path (architecture.md: whatever moves the arm over time runs in the cycle), in
// one of three modes: follow the leader (live_steering.h), tip pointing or Cartesian jog
// (tip_motion.h). Commands: kSteerBegin starts a mode from the present joint targets and the
// measured feed (refused unless the arm runs and nothing else moves it; while steering, another
// mode is taken only at rest); kSteerInput is the operator's command now (the
// console sends it on every change and at 20 Hz while the dead-man is held); kSteerEnd releases and
// ends once the feed is at rest. An input asking for motion that is not repeated within
// kInputTimeout_s (the console froze, a gamepad went away) releases the dead-man: the feed brakes to
// a stop and holds. A stop of the
// arm (Hold, a fault, E-STOP) ends steering in the cycle that holds the motors.
//
// Everything but construction is real-time safe: the loop's thread calls it.

#include <Eigen/Core>
#include <cstdint>

#include "core/model/arm_model.h"
#include "core/planning/live_steering.h"
#include "core/planning/tip_motion.h"
#include "core/runtime/arm_snapshot.h"
#include "core/runtime/control_cycle.h"

namespace cdhm::runtime {

class SteerSource {
 public:
  /// Without a new input for this long, the steering is released.
  static constexpr double kInputTimeout_s = 0.3;

  SteerSource(const model::ArmModel& arm, double period_s);

  using Mode = ArmSnapshot::SteerState::Mode;
  bool active() const { return m_active; }
  /// Active with the feed or the tip moving (switching to another motion is refused then).
  bool moving() const;

  /// kSteerBegin in `mode`. `busy`: why another source forbids it (nullptr when none does).
  void begin(ControlCycle& cycle, const char* busy, Mode mode = Mode::kFollow);
  /// kSteerInput: `command` for follow the leader, `tip` for pointing and jog.
  void input(const planning::SteerCommand& command, const Eigen::Vector3d& tip = Eigen::Vector3d::Zero());
  /// kSteerEnd (the operator's): released now, ended at rest.
  void end(const char* cause);
  /// A refusal of another command because of steering (counted, said in the snapshot).
  void refuse(const char* why);
  /// The cycle that stopped the arm: ends at once (the cycle holds the motors and the feed).
  void halt(const char* cause);

  /// One cycle while Running: the joint targets into `targets` and the cycle, the feed setpoint.
  void step(ControlCycle& cycle, Eigen::VectorXd& targets);
  /// The snapshot's steer state; the leader's points only when `with_leader` (they cost ~10 µs).
  void publish(ArmSnapshot::SteerState& out, bool with_leader);

 private:
  void finish(const char* cause);
  void say(std::array<char, 200>& where, const char* text);

  const model::ArmModel& m_arm;
  planning::LiveSteering m_steering;
  planning::TipMotion m_tip;
  Mode m_mode = Mode::kFollow;
  Eigen::Vector3d m_tip_input = Eigen::Vector3d::Zero();
  Eigen::VectorXd m_lengths;
  double m_period_s = 0;
  long m_timeout_cycles = 0, m_since_input = 0;
  bool m_active = false, m_ending = false;
  planning::SteerCommand m_input;
  ArmSnapshot::SteerState m_state;  // counters and reasons; the rest is filled in publish()
  int m_stops_seen = 0, m_clamps_seen = 0;
};

}  // namespace cdhm::runtime
