#pragma once
// The one hardware seam (architecture.md): what the control loop reads from and writes to an arm.
// Implementations: SimulatedArm (simulated_arm.h: MuJoCo, in process), CanArm (can_arm.h: the
// CANopen master, on core/can's bus), and the tests' arms derived from SimulatedArm.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "core/model/arm_model.h"

namespace cdhm::runtime {

/// A fault reported by an arm: what, where, and a short text (fixed size: no allocation in the loop).
struct ArmFault {
  enum class Kind : std::uint8_t { kNone, kFeedbackLost, kHeartbeatLost, kEmergency, kBootUp, kBus, kSensor, kOther };
  Kind kind = Kind::kNone;
  int node = -1;  ///< CAN node id, or -1
  int bus = -1;   ///< bus index, or -1
  std::array<char, 120> text{};
  /// Acknowledging cannot clear it: the arm must be connected anew (a CAN arm latches its faults,
  /// and a gone interface stays gone). The console says so instead of "acknowledge".
  bool reconnect = false;
  /// Whether the readings stopped being fresh with it (feedback, heartbeat or the bus lost): what
  /// the panels show from then on is the last data, greyed with its age.
  bool staleData() const { return kind == Kind::kFeedbackLost || kind == Kind::kHeartbeatLost || kind == Kind::kBus; }
  bool active() const { return kind != Kind::kNone; }
};

/// One cycle's measurements. Sized once for the arm; `read` fills it without allocating.
struct ArmReading {
  double t_s = 0;
  Eigen::VectorXd angles_rad;     ///< calibrated sensor angles [α1, β1, …]
  Eigen::VectorXi sensor_counts;  ///< raw ADC counts, same order
  Eigen::VectorXd motor_m;        ///< encoder positions of the cable motors (m of pull-in)
  Eigen::VectorXd tension_N;      ///< tension estimates (simulated: true; drives: from current)
  double feed_m = 0;              ///< linear actuator position
  ArmFault fault;                 ///< set when the arm detected a fault this cycle

  explicit ArmReading(const model::ArmModel& arm = {});
};

/// One cycle's commands.
struct ArmCommand {
  Eigen::VectorXd motor_setpoint_m;  ///< absolute position setpoints of the cable motors
  double feed_setpoint_m = 0;
  explicit ArmCommand(const model::ArmModel& arm = {});
};

/// What an arm can do, as the loop and the panels need to know it (not how it is built): asked of
/// the arm, never decided by its callers.
struct ArmCapabilities {
  /// ArmReading::tension_N carries the cables' tension, so the pretension step can run. False on
  /// CAN (the protocol carries none): the control cycle refuses to pretension such an arm.
  bool measures_tension = false;
  /// truth() returns the simulator's ground truth (it is not nullptr; ControlCycle asserts the two agree).
  bool ground_truth = false;
};

/// Ground truth of a simulated arm, for tests and plots (absent on hardware).
struct ArmTruth {
  Eigen::VectorXd angles_rad, tension_N, stretch_m;
};

class Arm {
 public:
  virtual ~Arm() = default;
  /// Brings the arm to the Connected state (configure nodes, start them). Returns false with a
  /// message that says what to do. Not real-time.
  virtual bool connect(std::string& error) = 0;
  /// Measurements at time `t_s` (the SYNC instant). @note real-time safe: no allocation, no blocking.
  virtual void read(double t_s, ArmReading& out) = 0;
  /// Setpoints to apply at the next SYNC. @note real-time safe.
  virtual void write(double t_s, const ArmCommand& command) = 0;
  /// The simulator's truth, or nullptr on hardware.
  virtual const ArmTruth* truth() const { return nullptr; }
  virtual ArmCapabilities capabilities() const = 0;
};

}  // namespace cdhm::runtime
