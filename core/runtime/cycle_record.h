#pragma once
// The one record of a control cycle (architecture.md, "One cycle, step by step"): built once per
// cycle from the control cycle after its step (captureCycle), then taken by everything that
// reports the cycle: the snapshot the panels read (ControlLoop::publish), the recorder's queue and
// its telemetry.csv, and the experiment runner's telemetry (toTelemetryRow). Fixed size: building
// and copying it never allocates, so the control thread does it every cycle.

#include <array>
#include <cstdint>

#include "core/model/arm_model.h"
#include "core/model/kinematics.h"
#include "core/runtime/control_cycle.h"

namespace cdhm::runtime {

struct CycleRecord {
  // The largest arm a file may describe: 64 joints (validateGeometry), 128 angles, 192 cables.
  static constexpr int kMaxAngles = 128, kMaxCables = 192;
  int angles = 0, cables = 0;  ///< how many of the arrays' entries are the arm's
  double t_s = 0;
  // experiments.md's telemetry columns, in SI units.
  std::array<double, kMaxAngles> desired_rad{}, angles_rad{};
  std::array<int, kMaxAngles> sensor_counts{};  ///< the reading's raw ADC counts (0 where it has none)
  std::array<double, kMaxCables> motor_m{};    ///< l_jm since the initial status
  std::array<double, kMaxCables> eps_m{};      ///< ε_j
  std::array<double, kMaxCables> tension_N{};  ///< the reading's: simulated truth, or the drives' estimate
  std::array<char, kMaxCables> role{};         ///< 'P' (puller) or 'F' (follower)
  double feed_m = 0;
  std::array<double, 3> tip_m{};  ///< from the measured angles (Eq. 8)
  bool has_truth = true;          ///< the arm's capabilities: ground_truth (tension columns written)
  /// The observer's estimate after this cycle (core/observer, design/observer.md): the MCAP
  /// recording's /arm/estimate and the panels' estimated tensions and contact. `valid` false
  /// before the observer's latch.
  struct Estimate {
    bool valid = false;
    std::array<double, kMaxCables> tension_N{};
    std::array<double, 3> tip_m{};
    std::array<double, kMaxAngles> ext_torque_Nm{};
    int contact_link = 0;  ///< 1-based, 0: none
    double contact_force_N = 0;
    std::array<double, 3> contact_direction{}, contact_point_m{};
    bool contact_expected = false;
    std::uint64_t events = 0;  ///< how many events the observer has decided since the arm was made
  } est;
  // The control cycle's side, for the exact replay of the controller (recording.h).
  std::uint64_t cycle = 0;
  State state = State::kDisconnected;
  std::array<char, 16> calls{};                          ///< ControlCycle::controllerCalls()
  std::array<double, kMaxAngles> ctl_desired_rad{};      ///< ControlCycle::controllerDesired()
  std::array<double, kMaxCables> ctl_motor_m{};          ///< the reading's absolute motor positions
  std::array<double, kMaxCables> setpoint_m{}, cmd_m{};  ///< setpoints sent; the same − the latched zero
  model::ControllerParams params;
  /// The control loop's timing when the record was queued (ControlLoop's LoopStats, its window):
  /// for the recording's /arm/state. Zero where no loop paces the cycles.
  struct Loop {
    std::uint64_t cycles = 0, overruns = 0;
    double achieved_rate_hz = 0, jitter_p99_s = 0, jitter_max_s = 0, cycle_time_max_s = 0;
  } loop;
};

/// Whether an arm of this size fits a record.
bool fitsCycleRecord(const model::ArmModel& arm);

/// Fills `record` from `control` after the step of cycle number `cycle` at control time `t_s`;
/// `pose` is the forward kinematics of the reading's angles and feed (the caller's, computed once
/// per cycle). The arm must fit (fitsCycleRecord). @note real-time safe: no allocation.
void captureCycle(CycleRecord& record, double t_s, const ControlCycle& control, const model::ArmPose& pose,
                  std::uint64_t cycle);

}  // namespace cdhm::runtime
