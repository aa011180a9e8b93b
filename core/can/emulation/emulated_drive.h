#pragma once
// An EPOS2-like drive as a CANopen node, for the simulated arm (cdhm-armsim) and the tests: frames
// in, frames out, no Qt, no I/O, no clock of its own (the caller passes the time).
//
// What it does (protocol.md, "Drives"):
//  - NMT: boot-up `70n#00` after power-on and resets, pre-operational → operational → stopped;
//    reset node restores every object, reset communication the communication objects 0x1xxx.
//  - SDO server (expedited) on the subset of the object dictionary the console touches, with the
//    abort codes of CiA 301 (no object, read-only, length mismatch, PDO mapping rules, value
//    range).
//  - PDOs as configured: RPDOs decoded by their mapping (0x2062 setpoint, 0x6040 controlword,
//  0x6060
//    mode), synchronous ones (type 0..240) applied at the next SYNC, asynchronous ones on receipt;
//    TPDOs built from their mapping, synchronous ones sent every n-th SYNC. RPDO3/RPDO4 are valid
//    by default (a stray frame there commands the axis) until the console invalidates them.
//  - CiA 402 state machine (statusword 0x6041, controlword 0x6040, fault reset on the rising edge
//    of bit 7). In Position Mode (0x6060 = −1) and operation enabled the motor follows the setpoint
//    0x2062; otherwise it holds where it is. Enabling with a setpoint far from the actual position
//    is a jump: the following error check (0x6065) faults the drive with EMCY 0x8611.
//  - Heartbeat producer (0x1017) and consumer (0x1016 sub 1): when the console's heartbeat stops
//    for the configured time, EMCY 0x8130 and fault (the motor holds).
//  - Software position limits (0x607D): a setpoint outside them faults with EMCY 0xFF09, and so
//    does enabling while the actual position is outside them.
//  - Transient states, as an EPOS2 passes through them: the enabling transitions (shutdown, switch
//    on, enable operation) and the fault reset take effect only some SYNCs after the controlword
//    (setTransitionSyncs; 5 by default), and enable operation passes through the EPOS2's own
//    Refresh and Measure Init states, which read as Switched On under the CiA 402 mask. Disabling
//    transitions (disable voltage, quick stop, shutdown from enabled) are immediate, as the power
//    stage's are.
//  - Abort connection option (0x6007): what a lost heartbeat does, 0 nothing but the EMCY,
//    1 fault, 2 disable voltage, 3 quick stop (Quick Stop Active, the motor holds).
//  - An incremental encoder where asked (setIncrementalEncoder: the feed's): the position reads 0
//    at power-on wherever the motor is. Homing Mode (0x6060 = 6, emulated_drive_homing.cpp):
//    methods −4/−3 (current threshold against a stop) and 17/18 (limit switch), at the speeds of
//    0x6099 in rpm through 0x2210's pulses; once found, the motor moves 0x607C off it and the
//    position is set to 0x2081; statusword bits 10/12/13 in Homing Mode, bit 15 (referenced to
//    home) until the next power-on. Acceleration (0x609A) is not modelled: speeds change at once.
//    The software position limits are off while homing (EPOS Firmware Specification, 2020h).
//  - Interpolated Position Mode (0x6060 = 7, emulated_drive_ipm.cpp) as maxon's application note
//    describes it: PVT points (0x20C1, by RPDO) into a 64-point FIFO enabled by 0x60C4 sub 6,
//    interpolated (cubic Hermite between position and velocity) once controlword bit 4 is set;
//    fewer than two points left while active is an underflow (0x20C4 sub 1 bit 8, EMCY 0xFF0C,
//    fault), a 65th point an overflow (bit 9). Time advances by the SYNC period (the plant's
//    clock), whatever the wall time between SYNCs.

#include <array>
#include <cstdint>
#include <vector>

#include "core/can/cia402.h"
#include "core/can/frame.h"
#include "core/can/heartbeat.h"

namespace cdhm::can::emulation {

/// Where a node appends the frames it sends.
using FrameOut = std::vector<Frame>;

class EmulatedDrive {
 public:
  /// SYNCs an enabling transition takes unless set otherwise (50 ms at 100 Hz).
  static constexpr int kDefaultTransitionSyncs = 5;
  /// 0x6007's value after power-on. maxon's EDS gives none; quick stop, what an EPOS4 does, is
  /// the case a master that does not write it handles worst.
  static constexpr std::int16_t kDefaultAbortOption = 3;
  /// A drive with node id `node` (1..127), powered off.
  explicit EmulatedDrive(std::uint8_t node);

  /// Power-on (also a reboot): every object at its default, NMT pre-operational, CiA 402 switch on
  /// disabled, the setpoint 0; sends the boot-up message. `now_us`: the caller's clock.
  void powerOn(std::int64_t now_us, FrameOut& out);
  /// Power-off: the drive answers nothing and sends nothing; the motor holds (brake).
  void powerOff();
  bool powered() const { return m_powered; }

  /// One frame from the bus. The drive picks what concerns it (NMT, SYNC, its SDO and RPDOs, the
  /// console's heartbeat) and ignores the rest.
  void receive(const Frame& frame, std::int64_t now_us, FrameOut& out);
  /// Time-driven behaviour: the heartbeat producer and the consumer's timeout. Call every few ms.
  void tick(std::int64_t now_us, FrameOut& out);

  /// The motor's measured position (the plant's encoder counts); set by the plant before a SYNC
  /// is handled. The drive reads it through its reference (0 at power-on with an incremental
  /// encoder, shifted by homing).
  void setActualPosition(std::int32_t motor_counts) {
    m_motor = motor_counts;
    m_actual = static_cast<std::int32_t>(static_cast<std::int64_t>(motor_counts) + m_offset);
  }
  /// The position as the drive reports it (0x6064).
  std::int32_t actualPosition() const { return m_actual; }
  /// True when the motor servos to demandCounts(); false when it must hold where it is.
  bool motorEnabled() const;
  /// The position demand of the servo in the drive's counts: the setpoint while enabled.
  std::int32_t demandCounts() const { return m_demand; }
  /// The same in the plant's counts (what the motor is driven to).
  std::int32_t motorDemandCounts() const {
    return static_cast<std::int32_t>(static_cast<std::int64_t>(m_demand) - m_offset);
  }
  /// An incremental encoder: the position reads 0 at every power-on. Kept across power cycles.
  void setIncrementalEncoder(bool on) { m_incremental = on; }
  /// What the plant says about the motor before each SYNC: held against a stop (the current loop
  /// saturates at 0x6410 sub 2), and the limit switch inputs (bit 0 negative, bit 1 positive).
  void setMotorBlocked(bool blocked) { m_blocked = blocked; }
  void setLimitSwitches(std::uint8_t bits) { m_switches = bits; }
  /// The current the motor draws for its load (the plant's, mA), what 0x6078 reads while the
  /// servo is enabled and not against a stop.
  void setMotorCurrent(std::int16_t mA) { m_load_current = mA; }
  /// The current the drive measures (0x6078), mA: the output limit against a stop, the load's
  /// current (limited to the output limit) while enabled, 0 with the power stage off.
  std::int16_t currentActual() const;
  /// The time between SYNCs as the plant counts it (its motion and the drive's homing advance
  /// by this much at each SYNC). Kept across power cycles.
  void setSyncPeriod(double s) { m_sync_period_s = s; }
  /// Referenced to home since power-on (statusword bit 15).
  bool homed() const { return m_homed; }

  /// How many SYNCs an enabling transition or a fault reset takes (0: at once, for the unit tests
  /// that check what each object does, not when). Kept across power cycles.
  void setTransitionSyncs(int syncs) { m_transition_syncs = syncs < 0 ? 0 : syncs; }
  int transitionSyncs() const { return m_transition_syncs; }
  /// True while a transition asked for has not taken effect yet.
  bool inTransition() const { return m_pending != DriveState::kUnknown; }

  /// Fault injection: a drive error with EMCY `code` (e.g. 0x8611), then Fault.
  void raiseError(std::uint16_t code, FrameOut& out);

  std::uint8_t node() const { return m_node; }
  NmtState nmtState() const { return m_nmt; }
  DriveState driveState() const { return m_state; }
  std::uint16_t statusword() const;
  std::int32_t setpointCounts() const { return m_setpoint; }
  std::int8_t modeOfOperation() const { return m_mode; }
  std::uint16_t lastEmergencyCode() const { return m_last_emcy; }

 private:
  struct Pdo {
    std::uint32_t cob_id = 0;  // bit 31: invalid
    std::uint8_t type = 255;
    std::uint8_t count = 0;
    std::uint16_t inhibit_100us = 0;  // TPDOs: sub 3 (stored; the emulator sends at SYNCs anyway)
    std::array<std::uint32_t, 8> map{};
    // Synchronous RPDO: data waiting for the next SYNC. TPDO: SYNCs since the last send, last data.
    bool pending = false;
    Frame buffered;
    std::uint8_t syncs = 0;
    Frame last_sent;
    bool sent_once = false;
    bool valid() const { return (cob_id & 0x80000000u) == 0; }
  };

  void resetCommunication();
  void resetApplication();
  void handleNmt(const Frame& frame, std::int64_t now_us, FrameOut& out);
  void handleSync(FrameOut& out);
  void handleSdo(const Frame& frame, FrameOut& out);
  void handleRpdo(Pdo& pdo, const Frame& frame, FrameOut& out);
  void applyRpdo(const Pdo& pdo, const Frame& frame, FrameOut& out);
  void sendTpdo(Pdo& pdo, FrameOut& out, bool only_on_change);
  // Object dictionary (emulated_drive_objects.cpp): returns an SDO abort code (0: done).
  std::uint32_t readObject(std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                           std::uint8_t& size) const;
  // The PDO communication and mapping objects: false when `index` is none of them.
  bool readPdoObject(std::uint16_t index, std::uint8_t sub, std::uint32_t& value, std::uint8_t& size,
                     std::uint32_t& abort) const;
  // The length in bits of a PDO mapping entry (its low byte).
  static std::uint8_t mappedLength(std::uint32_t mapping) { return static_cast<std::uint8_t>(mapping & 0xFF); }
  std::uint32_t writeObject(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                            std::uint8_t size, bool size_indicated, FrameOut& out);
  std::uint32_t writePdoObject(std::uint16_t index, std::uint8_t sub, std::uint32_t value);
  bool objectBits(std::uint32_t mapping, std::uint8_t& bits) const;
  void writeMapped(std::uint16_t index, std::uint32_t value, FrameOut& out);
  void setSetpoint(std::int32_t counts, FrameOut& out);
  void controlword(std::uint16_t cw, FrameOut& out);
  void fault(std::uint16_t code, std::uint8_t error_register_bits, FrameOut& out);
  void emergency(std::uint16_t code, FrameOut& out);
  void enterState(DriveState s);
  void setMode(std::int8_t mode, FrameOut& out);
  // Homing Mode (emulated_drive_homing.cpp).
  static std::uint8_t homingObjectSize(std::uint16_t index, std::uint8_t sub);
  bool readHomingObject(std::uint16_t index, std::uint8_t sub, std::uint32_t& value) const;
  bool writeHomingObject(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint32_t& abort);
  void startHoming();
  void homingStep(double dt_s);
  double countsPerSecond(double rpm) const { return rpm / 60.0 * 4.0 * m_encoder_pulses; }
  // Interpolated Position Mode (emulated_drive_ipm.cpp).
  bool readIpmObject(std::uint16_t index, std::uint8_t sub, std::uint32_t& value, std::uint8_t& size,
                     std::uint32_t& abort) const;
  bool writeIpmObject(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size,
                      bool size_indicated, std::uint32_t& abort);
  void pushPvt(const std::array<std::uint8_t, 8>& data, FrameOut& out);
  void startInterpolation(FrameOut& out);
  void stopInterpolation();
  void interpolationStep(double dt_s, FrameOut& out);
  void interpolationError(std::uint16_t status_bit, FrameOut& out);
  // An enabling transition or a fault reset: at once with no transition SYNCs, else pending.
  void beginTransition(DriveState target);
  void advanceTransition(FrameOut& out);

  std::uint8_t m_node;
  bool m_powered = false;
  NmtState m_nmt = NmtState::kBootUp;
  DriveState m_state = DriveState::kSwitchOnDisabled;
  std::array<Pdo, 4> m_rpdo{}, m_tpdo{};
  // Objects.
  std::uint16_t m_producer_ms = 0;                                // 0x1017
  std::uint32_t m_consumer = 0;                                   // 0x1016 sub 1
  std::uint8_t m_error_register = 0;                              // 0x1001
  std::int32_t m_setpoint = 0;                                    // 0x2062
  std::uint16_t m_controlword = 0;                                // 0x6040
  std::int8_t m_mode = 0;                                         // 0x6060
  std::uint32_t m_max_following = 2000;                           // 0x6065
  std::int32_t m_limit_min = INT32_MIN, m_limit_max = INT32_MAX;  // 0x607D
  std::uint16_t m_current_cont = 1000, m_current_peak = 2000;     // 0x6410 sub 1, 2
  std::int16_t m_load_current = 0;                                // the plant's, mA
  // 0x6410 sub 3 pole pairs, 4 max motor speed (rpm), 5 thermal time constant (100 ms): the EDS's
  // defaults, kept as written, not modelled.
  std::array<std::uint32_t, 3> m_motor_data_more{kMotorDataMoreDefaults};
  static constexpr std::array<std::uint32_t, 3> kMotorDataMoreDefaults{1, 25000, 40};
  std::int16_t m_abort_option = kDefaultAbortOption;              // 0x6007
  std::uint32_t m_sync_cob_id = 0x80;                             // 0x1005
  std::uint32_t m_consumer2 = 0;                                  // 0x1016 sub 2
  std::int32_t m_target_position = 0, m_target_velocity = 0;      // 0x607A, 0x60FF (other modes)
  std::uint32_t m_max_profile_velocity = 25000;                   // 0x607F, rpm
  std::uint32_t m_max_acceleration = 0xFFFFFFFF;                  // 0x60C5, rpm/s
  // Motor and monitoring.
  std::int32_t m_actual = 0, m_demand = 0;
  bool m_following_error = false;
  std::uint16_t m_last_emcy = 0;
  std::int64_t m_next_heartbeat_us = 0;
  bool m_consumer_armed = false;
  std::int64_t m_last_console_heartbeat_us = 0;
  // Encoder and homing.
  std::int32_t m_motor = 0;   // the plant's counts
  std::int64_t m_offset = 0;  // drive counts − plant counts
  bool m_incremental = false, m_homed = false, m_blocked = false;
  std::uint8_t m_switches = 0;
  std::uint32_t m_encoder_pulses = 500;  // 0x2210 sub 1, the EDS's default
  double m_sync_period_s = 0.01;
  struct Homing {
    enum class Phase : std::uint8_t { kIdle, kSearch, kRelease, kZero, kDone, kError };
    std::int8_t method = 7;                                // 0x6098 (the EDS's default)
    std::uint32_t speed_rpm = 100, zero_speed_rpm = 10;    // 0x6099 sub 1, 2
    std::uint32_t acceleration_rpm_s = 1000;               // 0x609A
    std::int32_t offset = 0, home_position = 0;            // 0x607C, 0x2081
    std::uint16_t current_threshold_mA = 500;              // 0x2080
    Phase phase = Phase::kIdle;
    std::int32_t target = 0;  // kZero: where the offset ends
    double demand = 0;        // the moving demand, fractional counts
  } m_homing;
  struct Ipm {
    struct Point {
      double position = 0, velocity_cps = 0, time_s = 0;  // counts, counts/s, segment duration
    };
    std::array<Point, 64> fifo{};
    int head = 0, count = 0;
    bool buffer_enabled = false, active = false;
    Point from;       // the start of the segment under way
    double t_s = 0;   // time into it
    std::uint16_t errors = 0;  // 0x20C4 sub 1 error bits, latched until the buffer is cleared
    std::uint16_t underflow_warning = 4, overflow_warning = 60;  // 0x20C4 sub 2, 3 (the EDS's)
  } m_ipm;
  // Transient states.
  int m_transition_syncs = kDefaultTransitionSyncs;
  DriveState m_pending = DriveState::kUnknown;  // kUnknown: none
  int m_pending_syncs = 0;                      // SYNCs until it takes effect
  int m_pending_total = 0;
};

}  // namespace cdhm::can::emulation
