#pragma once
// The one hardware seam (architecture.md): what the control loop reads from and writes to an arm.
// Implementations: sim::SimulatedArm (core/sim/simulated_arm.h: MuJoCo, in process), can::CanArm
// (core/can/can_arm.h: the CANopen master on core/can's bus), and the tests' arms derived from
// SimulatedArm. The loop, the session and the panels know only this header; they get an arm from
// a factory (core/sim/simulated_arm_factory.h, core/can/can_arm_factory.h).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/model/arm_model.h"

namespace cdhm::hw {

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
  /// The cable drives' motor currents (A, positive pulling in): what a CAN arm's drives measure
  /// (0x6078); zero where the arm has none (no motors.current, or the in-process simulated arm,
  /// which reads its true tension: cdhm-armsim's drives carry the simulated current).
  Eigen::VectorXd motor_current_A;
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
  /// ArmReading::tension_N carries the cables' tension, so the pretension step can run: the
  /// simulated arm's true tension, or a CAN arm's read from its drives' currents (where the arm
  /// file has motors.current). Without it the control cycle refuses to pretension the arm.
  bool measures_tension = false;
  /// The tension is read from the drives' currents, not measured by load cells: what the panels
  /// call "estimated", with its uncertainty (N, 1σ of one reading as the arm filters it).
  bool tension_from_current = false;
  double tension_sigma_N = 0;
  /// How long the arm averages its tension reading (s; 0: not at all): the pretension step's
  /// servo runs slower behind a lag (control::pretensionRatePerS).
  double tension_lag_s = 0;
  /// truth() returns the simulator's ground truth (it is not nullptr; ControlCycle asserts the two agree).
  bool ground_truth = false;
  /// startTrafficLog() writes the arm's bus traffic to a file (a CAN arm: every frame, candump).
  bool traffic_log = false;
};

/// What a traffic log wrote (Arm::stopTrafficLog): its lines, and the frames counted while it was
/// attached (lines == tx_frames + rx_frames unless the file failed).
struct TrafficLogTotals {
  std::uint64_t lines = 0;
  std::uint64_t tx_frames = 0, rx_frames = 0;
  bool failed = false;  ///< a write or flush of the file failed
};

/// Ground truth of a simulated arm, for tests and plots (absent on hardware).
struct ArmTruth {
  Eigen::VectorXd angles_rad, tension_N, stretch_m;
  Eigen::VectorXd angle_rates_rad_s;  ///< [α̇1, β̇1, …]
  /// The sensors' true ADC mappings (the arm file's calibration is what the program believes):
  /// what a calibration on the simulated arm must recover.
  std::vector<model::SensorCalibration> sensors;
  int contacts = 0;             ///< links touching the environment's solids (docs/environments.md)
  double contact_force_N = 0;   ///< the sum of those contacts' normal forces
  /// Per link (0: the base tube, i: link i; N + 1 entries) the normal force of its contacts (N),
  /// and the solid pressing it hardest (index into the simulated arm's solids: the environment's,
  /// then the hidden obstacles), −1 for none, kPushed where a push (sim.pushes) is the largest.
  Eigen::VectorXd link_contact_force_N;
  std::vector<int> link_contact_solid;
  static constexpr int kPushed = -2;
  double feed_m = 0;                      ///< the feed's true position
  Eigen::Vector3d tip_m = Eigen::Vector3d::Zero();  ///< the true tip (forward kinematics of the true angles and feed)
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
  /// Ends a run cleanly (a CAN arm disables its drives and closes its interfaces; the destructor
  /// does it too). Nothing to do for the simulated arm. Not real-time.
  virtual void disconnect() {}
  /// What the last successful connect() did that the operator should know of (a CAN arm's feed
  /// homed, say), a line each, for the event log. Not real-time.
  virtual std::vector<std::string> connectNotes() const { return {}; }

  /// Where capabilities().traffic_log: from now on every frame the arm sends and receives is
  /// written to `path` by the arm's own I/O thread (a recording's can.log), never by the control
  /// thread. False with the reason (the default: this arm has no traffic to log).
  virtual bool startTrafficLog(const std::string& path, std::string& error) {
    error = path + ": this arm has no bus traffic to log";
    return false;
  }
  /// Where the experiment's clock starts (control time): a simulated arm plays its sim.faults
  /// (design/observer.md) from there. Nothing to do for other arms. Not real-time.
  virtual void startExperimentClock(double /*t_s*/) {}
  /// Detaches and closes the traffic log; what it wrote.
  virtual TrafficLogTotals stopTrafficLog() { return {}; }
  /// Whether writing the traffic log has failed (a full disk); any thread.
  virtual bool trafficLogFailed() const { return false; }
};

/// Makes an arm for `model` (kept by reference: the caller keeps the model alive as long as the
/// arm). Must not throw: a factory that cannot build its arm returns one whose connect() says why.
using ArmFactory = std::function<std::unique_ptr<Arm>(const model::ArmModel& model)>;

}  // namespace cdhm::hw
