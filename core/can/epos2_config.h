#pragma once
// The configuration of one EPOS2 drive as data: the expedited SDO writes, in order, that the
// console sends in pre-operational (protocol.md, "Drives"), and the final value of every object
// written, for the read-back check. PDOs are remapped with the CiA 301 procedure: invalidate the
// PDO (COB-ID bit 31), set the transmission type, clear the mapping count (sub 0 = 0), write the
// entries, set the count, validate the COB-ID again.

#include <cstdint>
#include <vector>

#include "core/can/result.h"
#include "core/can/sdo.h"

namespace cdhm::can {

/// Object dictionary entries the configuration touches (CiA 301 / CiA 402 / EPOS2).
namespace epos2_object {
inline constexpr std::uint16_t kConsumerHeartbeat = 0x1016;  ///< sub 1: (node << 16) | time_ms
inline constexpr std::uint16_t kProducerHeartbeat = 0x1017;  ///< U16, ms
inline constexpr std::uint16_t kRpdoCommunication =
    0x1400;  ///< + PDO number − 1; sub 1 COB-ID, sub 2 type
inline constexpr std::uint16_t kRpdoMapping = 0x1600;        ///< + PDO number − 1
inline constexpr std::uint16_t kTpdoCommunication = 0x1800;  ///< + PDO number − 1
inline constexpr std::uint16_t kTpdoMapping = 0x1A00;        ///< + PDO number − 1
inline constexpr std::uint16_t kPositionSetpoint =
    0x2062;  ///< EPOS2 position mode setting value, I32 counts
inline constexpr std::uint16_t kControlword = 0x6040;        ///< U16
inline constexpr std::uint16_t kStatusword = 0x6041;         ///< U16
inline constexpr std::uint16_t kAbortConnectionOption = 0x6007;  ///< I16: on heartbeat loss 0 nothing, 1 fault, 2 disable voltage, 3 quick stop
inline constexpr std::uint16_t kModesOfOperation = 0x6060;   ///< I8; −1 = Position Mode
inline constexpr std::uint16_t kModesDisplay = 0x6061;       ///< I8
inline constexpr std::uint16_t kVelocityActual = 0x606C;     ///< I32, rpm
inline constexpr std::uint16_t kTargetPosition = 0x607A;     ///< I32 (Profile Position Mode)
inline constexpr std::uint16_t kMaxProfileVelocity = 0x607F; ///< U32, rpm
inline constexpr std::uint16_t kMaxAcceleration = 0x60C5;    ///< U32, rpm/s
inline constexpr std::uint16_t kTargetVelocity = 0x60FF;     ///< I32 (Profile Velocity Mode)
inline constexpr std::uint16_t kSyncCobId = 0x1005;          ///< U32, 0x80
inline constexpr std::uint16_t kPositionActual = 0x6064;     ///< I32, counts
inline constexpr std::uint16_t kMaxFollowingError = 0x6065;  ///< U32, counts
inline constexpr std::uint16_t kSoftwarePositionLimit =
    0x607D;  ///< sub 1 min, sub 2 max, I32 counts
inline constexpr std::uint16_t kMotorData =
    0x6410;  ///< sub 1 continuous, sub 2 output current limit, U16 mA
inline constexpr std::uint16_t kEncoderPulses = 0x2210;   ///< sub 1: pulses per turn of encoder 1, U32
inline constexpr std::uint16_t kCurrentActual = 0x6078;   ///< I16, mA
inline constexpr std::uint16_t kHomeOffset = 0x607C;      ///< I32, counts moved off the stop or switch
inline constexpr std::uint16_t kHomingMethod = 0x6098;    ///< I8
inline constexpr std::uint16_t kHomingSpeeds = 0x6099;    ///< sub 1 switch search, sub 2 zero search, U32 rpm
inline constexpr std::uint16_t kHomingAcceleration = 0x609A;   ///< U32, rpm/s
inline constexpr std::uint16_t kHomingCurrentThreshold = 0x2080;  ///< U16, mA (current methods)
inline constexpr std::uint16_t kHomePosition = 0x2081;    ///< I32, the actual position once homed
inline constexpr std::uint16_t kInterpolationRecord = 0x20C1;   ///< U64 (PDO only), the PVT point
inline constexpr std::uint16_t kInterpolationStatus = 0x20C4;   ///< sub 1 buffer status, 2/3 warning levels
inline constexpr std::uint16_t kInterpolationSubMode = 0x60C0;  ///< I16, −1 (the only one)
inline constexpr std::uint16_t kInterpolationBuffer = 0x60C4;   ///< sub 1 max size, 2 actual size, 6 clear
}  // namespace epos2_object

/// Interpolated Position Mode (0x6060 = 7; maxon's application note "Interpolation Position
/// Mode", EPOS2): controlword bit 4 enables the interpolation (0x001F) once the buffer is
/// enabled (0x60C4 sub 6 = 1; 0 clears and disables it) and holds at least two points;
/// statusword bit 12 says it is active. The buffer is a 64-point FIFO; with fewer than two
/// points left while active it underflows: an EMCY, and the drive faults.
inline constexpr std::int8_t kEpos2InterpolatedMode = 7;
namespace ipm {
inline constexpr std::uint16_t kEnable = 0x001F;  ///< enable operation + bit 4
inline constexpr std::uint16_t kActive = 1u << 12;  ///< statusword: ip mode active
inline constexpr int kBufferSize = 64;
/// 0x20C4 sub 1 bits (the application note): warnings 0 underflow, 1 overflow; errors 8
/// underflow, 9 overflow; 14 buffer enabled, 15 ip mode active.
inline constexpr std::uint16_t kUnderflowWarning = 1u << 0, kOverflowWarning = 1u << 1, kUnderflowError = 1u << 8,
                               kOverflowError = 1u << 9, kBufferEnabled = 1u << 14, kIpActive = 1u << 15;
}  // namespace ipm

/// Homing Mode (0x6060 = 6), as the EPOS Firmware Specification and the EPOS masters of
/// kralf/libepos use it: the controlword's bit 4 starts homing in Operation Enabled (0x001F),
/// bit 8 halts it; the statusword's bit 10 is target reached, bit 12 homing attained, bit 13
/// homing error.
inline constexpr std::int8_t kEpos2HomingMode = 6;
namespace homing {
inline constexpr std::uint16_t kStart = 0x001F;   ///< enable operation + bit 4
inline constexpr std::uint16_t kTargetReached = 1u << 10;
inline constexpr std::uint16_t kAttained = 1u << 12;
inline constexpr std::uint16_t kError = 1u << 13;
}  // namespace homing

/// The EPOS's own transient states on the way from Switched On to Operation Enabled (EPOS
/// Firmware Specification, "Device Control", transitions 4, 20, 21; the EPOS2 masters of
/// kralf/libepos and uos/epos2_motor_controller decode the same): both read as Switched On (0x23)
/// under the CiA 402 mask 0x6F, so a master that checks one SYNC after "enable operation" sees
/// Switched On, not 0x27. Bit 14 is the power stage's refresh cycle.
namespace epos2_status {
inline constexpr std::uint16_t kRefresh = 0x4123;      ///< refresh of the power stage
inline constexpr std::uint16_t kMeasureInit = 0x4133;  ///< current offset measurement
}  // namespace epos2_status

/// EPOS2 Position Mode, the value of 0x6060.
inline constexpr std::int8_t kEpos2PositionMode = -1;
/// 0x6007: a lost heartbeat (the consumer's timeout) is a fault.
inline constexpr std::uint16_t kAbortOptionFault = 1;
/// Bit 31 of a PDO COB-ID: the PDO is not valid (disabled).
inline constexpr std::uint32_t kPdoInvalid = 0x80000000u;
/// Bit 30 of a TPDO COB-ID: no remote request (RTR) of the PDO; set in every EPOS2 TPDO's
/// default (maxon's EDS), so the console writes it too and reads it back so.
inline constexpr std::uint32_t kPdoNoRtr = 0x40000000u;
/// PDO transmission type: synchronous, every SYNC (TPDO sent / RPDO applied at the SYNC).
inline constexpr std::uint8_t kTransmissionSynchronous = 1;
/// PDO transmission type: asynchronous (an RPDO is applied on receipt).
inline constexpr std::uint8_t kTransmissionAsynchronous = 255;
/// Heartbeat period every drive produces (0x1017), ms.
inline constexpr std::uint16_t kDriveHeartbeatPeriodMs = 100;
/// Time after which a drive faults without the console's heartbeat (0x1016 sub 1), ms.
inline constexpr std::uint16_t kConsoleHeartbeatTimeoutMs = 100;

/// A PDO mapping entry: (index << 16) | (subindex << 8) | length in bits.
constexpr std::uint32_t pdoMappingEntry(std::uint16_t index, std::uint8_t subindex,
                                        std::uint8_t bits) {
  return (static_cast<std::uint32_t>(index) << 16) | (static_cast<std::uint32_t>(subindex) << 8) |
         bits;
}

/// The per-drive values of the configuration (from the arm file).
struct Epos2Config {
  std::uint32_t max_following_error_counts = 0;   ///< 0x6065, encoder counts, > 0
  std::uint16_t continuous_current_limit_mA = 0;  ///< 0x6410 sub 1, > 0
  std::uint16_t output_current_limit_mA = 0;      ///< 0x6410 sub 2 (peak), >= the continuous limit
  std::int32_t min_position_counts = 0;           ///< 0x607D sub 1, software limit, < max
  std::int32_t max_position_counts = 0;           ///< 0x607D sub 2, software limit
  std::uint32_t encoder_pulses = 0;               ///< 0x2210 sub 1 (U32), pulses per turn (counts / 4), > 0
  std::uint32_t max_profile_velocity_rpm = 0;     ///< 0x607F, motor rpm, > 0
  std::uint32_t max_acceleration_rpm_s = 0;       ///< 0x60C5, motor rpm/s, > 0
  /// The feed's Homing Mode parameters (none for the cable drives).
  struct Homing {
    std::int8_t method = 0;                 ///< 0x6098: −4, −3, 17 or 18
    std::uint32_t speed_rpm = 0;            ///< 0x6099 sub 1
    std::uint32_t zero_speed_rpm = 0;       ///< 0x6099 sub 2
    std::uint32_t acceleration_rpm_s = 0;   ///< 0x609A
    std::int32_t offset_counts = 0;         ///< 0x607C, >= 0
    std::int32_t home_position_counts = 0;  ///< 0x2081
    std::uint16_t current_threshold_mA = 0; ///< 0x2080, current methods
  };
  bool has_homing = false;
  Homing homing;
  /// Interpolated Position Mode instead of Position Mode: 0x6060 = 7, 0x60C0 = −1, RPDO1 ←
  /// 0x20C1 (64 bits, type 255: into the buffer on receipt).
  bool interpolated = false;
};

/// Motor rpm of `m_s` metres per second on an axis of `counts_per_m` and `counts_per_rev`
/// (rounded up: a limit a little above the arm file's, never below), and rpm/s likewise.
std::uint32_t motorRpm(double m_s, double counts_per_m, double counts_per_rev);

/// The SDO writes, in order, that configure drive `node` (1..127) as protocol.md says:
///  0. 0x1005 = 0x80: SYNC on 0x080;
///  1. 0x6060 = −1 (Position Mode), or 7 and 0x60C0 = −1 (Interpolated Position Mode);
///  2. RPDO1 (0x200+n) ← 0x2062 (I32), type 1: the setpoint is applied at the next SYNC (in
///     Interpolated Position Mode ← 0x20C1, 64 bits, type 255);
///  3. RPDO2 (0x300+n) ← controlword 0x6040 (U16), type 255: applied on receipt, for enabling;
///  4. RPDO3, RPDO4 invalidated (valid by default: a stray frame there would command the axis);
///  5. TPDO1 (0x40000180+n: bit 30, no RTR, as the EDS default) ← statusword 0x6041 + position
///     actual 0x6064 + current actual 0x6078 (8 bytes), type 1: sent on every SYNC;
///  6. TPDO2..TPDO4 invalidated (their default event-driven traffic is not in the bus budget);
///  7. 0x6065 max following error, 0x6410 sub 1/2 current limits, 0x607D sub 1/2 software limits;
///  8. 0x6007 = 1: a lost heartbeat faults the drive;
///  9. 0x1017 = 100 ms producer heartbeat, 0x1016 sub 1 = (0x7F << 16) | 100: fault after 100 ms
///     without the console's heartbeat;
/// 10. 0x2210 sub 1 encoder pulses, 0x607F max profile velocity, 0x60C5 max acceleration (the
///     drive's own speed and acceleration limits, and its unit for the homing speeds);
/// 11. the feed: 0x6098, 0x6099 sub 1/2, 0x609A, 0x607C, 0x2081 and (current methods) 0x2080.
/// Fails (kInvalidArgument) for a node outside 1..127 or values that violate Epos2Config's ranges.
Result<std::vector<SdoWrite>> epos2Configuration(std::uint8_t node, const Epos2Config& config);

/// Every object of `writes` once, in order of first write, with its last written value: what an
/// upload of each should read back once the sequence is done (compare with readBackMatches()).
std::vector<SdoWrite> finalObjectValues(const std::vector<SdoWrite>& writes);

}  // namespace cdhm::can
