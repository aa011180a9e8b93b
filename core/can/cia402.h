#pragma once
// The CiA 402 drive state machine as seen on the wire: the state encoded in the statusword
// (object 0x6041) and the controlword commands (object 0x6040) that move it.

#include <cstdint>
#include <string_view>

namespace cdhm::can {

/// CiA 402 power drive system states.
enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,   ///< statusword & 0x4F == 0x00
  kSwitchOnDisabled,     ///< statusword & 0x4F == 0x40
  kReadyToSwitchOn,      ///< statusword & 0x6F == 0x21
  kSwitchedOn,           ///< statusword & 0x6F == 0x23
  kOperationEnabled,     ///< statusword & 0x6F == 0x27
  kQuickStopActive,      ///< statusword & 0x6F == 0x07
  kFaultReactionActive,  ///< statusword & 0x4F == 0x0F
  kFault,                ///< statusword & 0x4F == 0x08
  kUnknown,              ///< a bit pattern CiA 402 does not define
};

/// The state encoded in bits 0..3, 5 and 6 of a statusword.
DriveState driveState(std::uint16_t statusword);

/// A short English name of the state, e.g. "operation enabled".
std::string_view driveStateName(DriveState state);

/// Statusword bits (object 0x6041).
namespace statusword {
inline constexpr std::uint16_t kReadyToSwitchOn = 1u << 0;
inline constexpr std::uint16_t kSwitchedOn = 1u << 1;
inline constexpr std::uint16_t kOperationEnabled = 1u << 2;
inline constexpr std::uint16_t kFault = 1u << 3;
inline constexpr std::uint16_t kVoltageEnabled = 1u << 4;
inline constexpr std::uint16_t kQuickStop = 1u << 5;  ///< 0 = quick stop active
inline constexpr std::uint16_t kSwitchOnDisabled = 1u << 6;
inline constexpr std::uint16_t kWarning = 1u << 7;
inline constexpr std::uint16_t kRemote = 1u << 9;
inline constexpr std::uint16_t kTargetReached = 1u << 10;
inline constexpr std::uint16_t kInternalLimitActive = 1u << 11;
inline constexpr std::uint16_t kFollowingError = 1u << 13;  ///< in the position modes
}  // namespace statusword

/// Controlword commands (object 0x6040), the values written whole.
namespace controlword {
inline constexpr std::uint16_t kDisableVoltage = 0x00;  ///< → switch on disabled
inline constexpr std::uint16_t kQuickStop = 0x02;  ///< → quick stop active / switch on disabled
inline constexpr std::uint16_t kShutdown = 0x06;   ///< → ready to switch on
inline constexpr std::uint16_t kSwitchOn = 0x07;   ///< → switched on
inline constexpr std::uint16_t kEnableOperation = 0x0F;  ///< → operation enabled
inline constexpr std::uint16_t kFaultReset =
    0x80;  ///< fault → switch on disabled (rising edge of bit 7: send 0x00 first)
}  // namespace controlword

}  // namespace cdhm::can
