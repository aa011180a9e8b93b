#pragma once
// A classic CAN data frame with an 11-bit identifier: the unit every encoder returns and every
// decoder takes. Plain data, no allocation; independent of any CAN driver or Qt.

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>

#include "core/can/result.h"

namespace cdhm::can {

/// Largest 11-bit standard identifier.
inline constexpr std::uint32_t kMaxStandardId = 0x7FF;
/// Largest data length of a classic CAN frame, in bytes.
inline constexpr std::uint8_t kMaxDataLength = 8;

/// One classic CAN frame. Encoders zero the bytes past `dlc`, so == compares what is on the wire.
struct Frame {
  std::uint32_t id = 0;                ///< 11-bit standard identifier (COB-ID), 0..0x7FF
  std::uint8_t dlc = 0;                ///< number of data bytes, 0..8
  std::array<std::uint8_t, 8> data{};  ///< payload; only the first `dlc` bytes are meaningful

  /// The first min(dlc, 8) bytes; safe on any frame, also an invalid one.
  std::span<const std::uint8_t> payload() const {
    return std::span<const std::uint8_t>(data.data(), dlc <= kMaxDataLength ? dlc : kMaxDataLength);
  }

  bool operator==(const Frame&) const = default;
};

/// Checks what every decoder checks first: id <= 0x7FF and dlc <= 8. Empty when the frame is valid.
std::optional<DecodeError> checkFrame(const Frame& frame);

/// A frame with identifier `id` and the given bytes. Precondition: bytes.size() <= 8 (extra bytes
/// are dropped) and id <= 0x7FF (not checked here; decoders reject larger ids).
Frame makeFrame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes);

}  // namespace cdhm::can
