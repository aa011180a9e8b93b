#pragma once
// The TPDO1 of a potentiometer acquisition board: `180+s#` with four U16 ADC counts (channels
// 1..4, little-endian), sent on every SYNC. The ADC has 12 bits, so a count above 4095 is an error.

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/can/frame.h"
#include "core/can/result.h"

namespace cdhm::can {

/// Number of potentiometer channels on one sensor board.
inline constexpr std::size_t kSensorChannels = 4;
/// Largest valid ADC count (12-bit converter).
inline constexpr std::uint16_t kMaxAdcCount = 4095;

/// A decoded sensor board TPDO1.
struct SensorCounts {
  std::uint8_t node = 0;                                ///< board node id, 1..127
  std::array<std::uint16_t, kSensorChannels> counts{};  ///< channels 1..4 (index 0..3), 0..4095

  bool operator==(const SensorCounts&) const = default;
};

/// `180+s#` with the four counts, written as given (counts above 4095 let tests build frames that
/// decodeSensorCounts refuses). Precondition: node 1..127 (masked to 7 bits).
Frame encodeSensorCounts(std::uint8_t node,
                         const std::array<std::uint16_t, kSensorChannels>& counts);

/// Decodes a sensor board TPDO1 (0x181..0x1FF, DLC 8, every count <= 4095).
/// @note real-time safe: no allocation, no blocking.
Result<SensorCounts> decodeSensorCounts(const Frame& frame);

}  // namespace cdhm::can
