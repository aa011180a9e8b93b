#pragma once
// What the control thread tells other threads each cycle (a plain value), and what they ask of it.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/control/cable_controller.h"
#include "core/model/arm_model.h"
#include "core/env/clearance.h"
#include "core/hw/arm.h"
#include "core/runtime/control_cycle.h"
#include "core/runtime/cycle_record.h"
#include "core/planning/target_sequence.h"
#include "core/planning/live_steering.h"
#include "core/planning/path_execution.h"
#include "core/planning/tip_motion.h"

namespace cdhm::runtime {

/// Loop timing figures, over a sliding window of recent cycles.
struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;        ///< cycles that started after their deadline had passed
  double period_s = 0;               ///< nominal period
  double achieved_rate_hz = 0;       ///< cycles per second of the window
  double jitter_p50_s = 0, jitter_p99_s = 0, jitter_max_s = 0;  ///< |start − deadline|
  double cycle_time_max_s = 0;       ///< longest read → update → write of the window
  bool realtime_priority = false;    ///< the thread runs under SCHED_FIFO
};

/// The newest state of the arm, for the GUI, the recorder and tests. Sized once; copying between
/// two sized snapshots does not allocate.
struct ArmSnapshot {
  double t_s = 0;
  State state = State::kDisconnected;
  Eigen::VectorXd desired_rad, angles_rad;  ///< [α1, β1, …]
  Eigen::VectorXd motor_m;                  ///< l_jm since the initial status (m)
  Eigen::VectorXd eps_m;                    ///< ε_j (m)
  Eigen::VectorXd tension_N;                ///< simulated truth, or the drives' estimate
  std::vector<control::CableRole> roles;
  double feed_m = 0;
  Eigen::Vector3d tip_m = Eigen::Vector3d::Zero();  ///< from the measured angles (Eq. 8)
  hw::ArmFault fault;
  /// While Fault with a fault that stopped the readings (ArmFault::staleData): the control time
  /// since which the measured values are the last ones received; -1 while they are live.
  double stale_since_s = -1;
  LoopStats loop;
  /// The path being traced (ControlLoop::setPath), if any.
  struct PathState {
    bool loaded = false;
    planning::PathPhase phase = planning::PathPhase::kIdle;
    double progress = 0;           ///< 0..1 of the feed range
    double tip_s_m = 0;            ///< arc length of the tip's target
    double feed_ref_m = 0;         ///< the feed reference
    double tip_error_m = 0;        ///< the measured tip's distance from the path
    double max_center_error_m = 0;  ///< the worst joint centre's distance from the path
    int worst_joint = 0;
    std::uint32_t refusals = 0;    ///< counts refused starts (over every path); `refusal` is the latest reason
    std::array<char, 200> refusal{};
  } path;
  /// Sensor-model consistency (sensor_consistency.h), while Running: the angles the motors imply
  /// (rad), the filtered residual measured − implied per sensor (rad) and each sensor's status.
  /// `valid` is false until the first evaluation; the values then stay the last ones.
  struct Consistency {
    bool valid = false;
    Eigen::VectorXd implied_rad, residual_rad;
    std::vector<control::SensorStatus> status;
  } consistency;
  /// The target sequence the control thread runs (a preset or the generator: Command
  /// kSequenceStart), and how the last one ended. A stop (Hold, a fault, E-STOP) cancels it in the
  /// cycle that holds the motors.
  struct SequenceState {
    enum class End : std::uint8_t { kNone, kDone, kCancelled, kRefused };
    bool active = false;
    std::array<char, 24> name{};   ///< the running one's, or the last one's
    double elapsed_s = 0;          ///< control time since its start (at its end, for the last one)
    double duration_s = 0;         ///< infinity for a sine that runs until stopped
    std::uint32_t ended = 0;       ///< counts ends (done, cancelled or refused) over the session
    End last_end = End::kNone;
    std::array<char, 160> last_cause{};  ///< why the last one was cancelled or refused
  } targets_sequence;
  /// Steering live (steer_source.h): the newest input, what the steering made of it, its limits and
  /// stops, and the leader for drawing.
  struct SteerState {
    static constexpr int kLeaderPoints = 320;
    static constexpr int kHeadingPoints = 9;
    /// Follow the leader (live_steering.h), or tip pointing and Cartesian jog (tip_motion.h).
    enum class Mode : std::uint8_t { kFollow, kPoint, kJog };
    bool active = false;
    bool moving = false;              ///< the feed or the tip moves (modes switch only at rest)
    Mode mode = Mode::kFollow;
    bool input_timed_out = false;     ///< no input for SteerSource::kInputTimeout_s: released
    planning::SteerCommand input;     ///< the newest input, as given (follow the leader)
    Eigen::Vector3d tip_input = Eigen::Vector3d::Zero();  ///< pointing: (0, yaw, pitch) rad/s; jog: m/s in B
    Eigen::Vector3d tip_m = Eigen::Vector3d::Zero();      ///< the tip at the setpoint (pointing, jog)
    Eigen::Vector3d tip_direction = Eigen::Vector3d::UnitX();
    planning::SteerCommand applied;   ///< after the feed's speed limit and the curvature clamp
    bool clamped = false;             ///< the curvature is clamped now
    std::uint32_t clamps = 0;         ///< episodes of clamping over the session
    double curvature_limit_per_m = 0;
    double feed_ref_m = 0, feed_speed_m_s = 0, feed_begin_m = 0;
    int blocked = 0;                  ///< +1 / −1: that feed direction stopped by a limit
    std::uint32_t stops = 0;          ///< stops of the feed over the session; `last_stop` says why
    std::array<char, 200> last_stop{};
    int tightest_cable = 0;           ///< 1-based: the cable nearest its travel limit
    double cable_travel_m = 0;        ///< its motor travel now (signed)
    double cable_limit_m = 0;         ///< the steering's limit on that side (travel less the margin)
    double leader_length_m = 0, grown_m = 0;
    std::uint32_t refusals = 0;       ///< refused begins and commands; `refusal` is the latest reason
    std::array<char, 200> refusal{};
    std::uint32_t ended = 0;          ///< ends over the session; `end_cause` is the latest
    std::array<char, 160> end_cause{};
    int leader_points = 0;            ///< the leader from s = 0 to its end, evenly spaced
    std::array<Eigen::Vector3d, kLeaderPoints> leader{};
    std::array<Eigen::Vector3d, kHeadingPoints> heading{};  ///< where the tip is heading: 80 mm on
  } steer;
  /// The environment (docs/environments.md): the measured body's clearance this cycle and the
  /// virtual fixture's state. `valid` false without an environment.
  struct ClearanceState {
    bool valid = false;
    env::ClearanceResult now;        ///< the measured body's: least distance, part, solid, points
    double margin_m = 0;
    std::uint64_t fixture_stops = 0;  ///< approaches the fixture refused; `fixture_text` says the latest
    bool fixture_holding = false;     ///< it is refusing the targets now (the arm held at the margin)
    std::array<char, 160> fixture_text{};
  } clearance;
  /// The state observer (core/observer, design/observer.md) after this cycle: each cable's
  /// estimated tension (the only tension a CAN arm has), the tip from the fused angles, the contact
  /// the residual shows now (0: none; decided or not) and how many events it has decided (their
  /// texts come through ControlLoop::takeObserverEvent). `valid` false before its latch.
  struct ObserverState {
    bool valid = false;
    Eigen::VectorXd tension_N;
    Eigen::Vector3d tip_m = Eigen::Vector3d::Zero();
    int contact_link = 0;
    double contact_force_N = 0;
    Eigen::Vector3d contact_direction = Eigen::Vector3d::Zero(), contact_point_m = Eigen::Vector3d::Zero();
    bool contact_expected = false;
    std::uint64_t events = 0;
  } observer;
  /// ControlCycle::stopCount(): how many stops so far. A command sent with `expect_stops` set to
  /// this value is refused if the arm was stopped meanwhile (counted in `stale_commands`).
  std::uint64_t stops = 0;
  std::uint32_t stale_commands = 0;
  std::uint32_t refused_targets = 0;  ///< targets or feed setpoints refused while Fault or EStopped
  /// Pretension commands refused because the arm measures no tension (ArmCapabilities: a CAN arm
  /// without motors.current).
  std::uint32_t refused_pretensions = 0;
  std::uint64_t sequence = 0;               ///< increases by one per published snapshot

  explicit ArmSnapshot(const model::ArmModel& arm = {});
  /// The cycle's telemetry (time, state, angles, motors, elongations, tensions, roles, feed, tip,
  /// the observer's estimate) from its one record (cycle_record.h): the panels show what is recorded. No allocation.
  void takeTelemetry(const CycleRecord& record);
};

/// A request to the control thread. Fixed size: no allocation when queued.
struct Command {
  enum class Kind : std::uint8_t {
    kPretension, kLatch, kStart, kHold, kEStop, kAcknowledge, kSetTargets, kSetParams, kSetFeed,
    kPathStart, kPathPause, kPathResume, kPathReverse, kPathStop,  ///< the path of ControlLoop::setPath
    kSequenceStart, kSequenceStop,  ///< a target sequence (a preset, the generator) in the control thread
    kSteerBegin, kSteerInput, kSteerEnd  ///< steering live (steer_source.h)
  };
  static constexpr std::uint64_t kAnyStops = ~std::uint64_t{0};
  Kind kind = Kind::kHold;
  std::array<double, 128> targets_rad{};  ///< kSetTargets: [α1, β1, …] for the arm's joints;
                                          ///< kSequenceStart: its base, unless `base_is_desired`
  model::ControllerParams params;          ///< kSetParams
  double feed_m = 0;                       ///< kSetFeed
  planning::TargetSequence targets_sequence;  ///< kSequenceStart
  bool base_is_desired = false;            ///< kSequenceStart: around the present desired angles
  planning::SteerCommand steer;             ///< kSteerInput: the operator's command now (follow)
  std::array<double, 3> tip_command{};      ///< kSteerInput: pointing (0, yaw, pitch) rad/s; jog m/s in B
  std::uint8_t steer_mode = 0;              ///< kSteerBegin: ArmSnapshot::SteerState::Mode
  /// Refused unless the arm's stop count (ArmSnapshot::stops) still is this: what was asked before
  /// a stop cannot act after it (a demo's next stage, a preset clicked as the arm faulted).
  std::uint64_t expect_stops = kAnyStops;

  static Command of(Kind k) {
    Command c;
    c.kind = k;
    return c;
  }
};

}  // namespace cdhm::runtime
