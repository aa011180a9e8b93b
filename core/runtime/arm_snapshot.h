#pragma once
// What the control thread tells other threads each cycle (a plain value), and what they ask of it.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/control/cable_controller.h"
#include "core/model/arm_model.h"
#include "core/runtime/arm.h"
#include "core/runtime/control_cycle.h"
#include "core/runtime/path_execution.h"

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
  ArmFault fault;
  LoopStats loop;
  /// The path being traced (ControlLoop::setPath), if any.
  struct PathState {
    bool loaded = false;
    PathPhase phase = PathPhase::kIdle;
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
    std::vector<SensorStatus> status;
  } consistency;
  std::uint64_t sequence = 0;               ///< increases by one per published snapshot

  explicit ArmSnapshot(const model::ArmModel& arm = {});
};

/// A request to the control thread. Fixed size: no allocation when queued.
struct Command {
  enum class Kind : std::uint8_t {
    kPretension, kLatch, kStart, kHold, kEStop, kAcknowledge, kSetTargets, kSetParams, kSetFeed,
    kPathStart, kPathPause, kPathResume, kPathReverse, kPathStop  ///< the path of ControlLoop::setPath
  };
  Kind kind = Kind::kHold;
  std::array<double, 128> targets_rad{};  ///< kSetTargets: [α1, β1, …] for the arm's joints
  model::ControllerParams params;          ///< kSetParams
  double feed_m = 0;                       ///< kSetFeed

  static Command of(Kind k) {
    Command c;
    c.kind = k;
    return c;
  }
};

}  // namespace cdhm::runtime
