#pragma once
// Little-endian field access on frame payloads (CANopen is little-endian throughout).
// Callers check lengths first; these helpers only index the fixed 8-byte array.

#include <array>
#include <cstddef>
#include <cstdint>

namespace cdhm::can {

/// Reads an unsigned little-endian value of `size` bytes (1..4) at `offset`.
/// Precondition: offset + size <= 8.
constexpr std::uint32_t readLittleEndian(const std::array<std::uint8_t, 8>& data,
                                         std::size_t offset, std::size_t size) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < size; ++i) {
    value |= static_cast<std::uint32_t>(data[offset + i]) << (8 * i);
  }
  return value;
}

/// Writes the low `size` bytes (1..4) of `value` little-endian at `offset`.
/// Precondition: offset + size <= 8.
constexpr void writeLittleEndian(std::array<std::uint8_t, 8>& data, std::size_t offset,
                                 std::size_t size, std::uint32_t value) {
  for (std::size_t i = 0; i < size; ++i) {
    data[offset + i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
}

/// Reads a little-endian U16 at `offset`. Precondition: offset + 2 <= 8.
constexpr std::uint16_t readU16(const std::array<std::uint8_t, 8>& data, std::size_t offset) {
  return static_cast<std::uint16_t>(readLittleEndian(data, offset, 2));
}

/// Reads a little-endian two's-complement I32 at `offset`. Precondition: offset + 4 <= 8.
constexpr std::int32_t readI32(const std::array<std::uint8_t, 8>& data, std::size_t offset) {
  return static_cast<std::int32_t>(readLittleEndian(data, offset, 4));
}

}  // namespace cdhm::can
