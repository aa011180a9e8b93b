#pragma once
// The bus-load budget of protocol.md: a standard frame with s data bytes takes at most
// 55 + 10·s bits on the wire (stuffing and intermission included).

#include <array>
#include <cstdint>

#include "core/can/frame.h"

namespace cdhm::can {

/// Worst-case bits of a standard data frame with `data_bytes` (0..8) bytes: 55 + 10·s.
/// Precondition: data_bytes <= 8 (larger values are counted as 8).
constexpr std::uint32_t worstCaseFrameBits(std::uint8_t data_bytes) {
  return 55u + 10u * (data_bytes <= kMaxDataLength ? data_bytes : kMaxDataLength);
}

/// The frames one control cycle puts on one bus, counted by data length.
struct CycleTraffic {
  std::array<std::uint32_t, kMaxDataLength + 1> frames_by_length{};  ///< index = data bytes 0..8

  /// Adds `count` frames of `data_bytes` bytes. Precondition: data_bytes <= 8 (else ignored,
  /// returning false).
  bool add(std::uint8_t data_bytes, std::uint32_t count);
};

/// Worst-case bits of one cycle: Σ count · (55 + 10·s).
std::uint64_t worstCaseCycleBits(const CycleTraffic& traffic);

/// Fraction of the bus (1.0 = 100 %) used by `traffic` repeated at `cycle_rate_hz`, plus
/// `background_bits_per_s` of non-cyclic traffic (heartbeats, say), at `bitrate_bit_s`.
/// Precondition: bitrate_bit_s > 0, cycle_rate_hz >= 0.
double busLoadFraction(const CycleTraffic& traffic, double cycle_rate_hz, double bitrate_bit_s,
                       double background_bits_per_s = 0.0);

/// The highest cycle rate (Hz) at which the load stays at or below `max_load_fraction`
/// (e.g. 0.7 for the console's limit), with `background_bits_per_s` of other traffic. 0 when the
/// background alone exceeds the limit; +infinity for an empty cycle.
/// Precondition: bitrate_bit_s > 0.
double maxCycleRateHz(const CycleTraffic& traffic, double bitrate_bit_s, double max_load_fraction,
                      double background_bits_per_s = 0.0);

}  // namespace cdhm::can
