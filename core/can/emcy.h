#pragma once
// Emergency messages `080+n#` (n >= 1): error code U16, error register U8 (object 0x1001),
// 5 manufacturer-specific bytes. Any EMCY holds all axes; its text comes from emcyMeaning().

#include <array>
#include <cstdint>
#include <string_view>

#include "core/can/frame.h"
#include "core/can/result.h"

namespace cdhm::can {

/// Emergency error codes this console names (CiA 301, CiA 402, maxon EPOS2).
namespace emcy_code {
inline constexpr std::uint16_t kNoError = 0x0000;  ///< error reset / no error
inline constexpr std::uint16_t kGeneric = 0x1000;
inline constexpr std::uint16_t kOverCurrent = 0x2310;
inline constexpr std::uint16_t kOverVoltage = 0x3210;
inline constexpr std::uint16_t kUnderVoltage = 0x3220;
inline constexpr std::uint16_t kOverTemperature = 0x4210;
inline constexpr std::uint16_t kPositionSensor = 0x7320;
inline constexpr std::uint16_t kCanOverrun = 0x8110;
inline constexpr std::uint16_t kCanPassive = 0x8120;
inline constexpr std::uint16_t kHeartbeatLost = 0x8130;
inline constexpr std::uint16_t kCanBusOffRecovered = 0x8140;
inline constexpr std::uint16_t kCanBusOff = 0x81FD;  ///< EPOS2
inline constexpr std::uint16_t kPdoLength = 0x8210;
inline constexpr std::uint16_t kPdoLengthExceeded = 0x8220;
inline constexpr std::uint16_t kFollowingError = 0x8611;
inline constexpr std::uint16_t kSoftwarePositionLimit = 0xFF09;  ///< EPOS2
}  // namespace emcy_code

/// A decoded emergency message.
struct Emergency {
  std::uint8_t node = 0;                       ///< producer node id, 1..127
  std::uint16_t error_code = 0;                ///< see emcy_code and emcyMeaning()
  std::uint8_t error_register = 0;             ///< object 0x1001 at the time of the error
  std::array<std::uint8_t, 5> manufacturer{};  ///< manufacturer-specific error field

  bool operator==(const Emergency&) const = default;
};

/// `080+n#` with 8 bytes. Precondition: emergency.node 1..127 (masked to 7 bits; node 0 would
/// be SYNC, which decodeEmergency refuses).
Frame encodeEmergency(const Emergency& emergency);

/// Decodes an EMCY: id 0x081..0x0FF, DLC 8. (0x080 is SYNC and is refused.)
Result<Emergency> decodeEmergency(const Frame& frame);

/// The meaning of an emergency error code in English; "unknown" for codes not in the table
/// (emcyErrorClass() still names the CiA 301 class of those).
std::string_view emcyMeaning(std::uint16_t error_code);

/// The CiA 301 class of an error code from its high bits (e.g. 0x23xx "current, device output
/// side", 0x8xxx "monitoring"), "device specific" for 0xFFxx, "unknown" for unassigned classes.
std::string_view emcyErrorClass(std::uint16_t error_code);

}  // namespace cdhm::can
