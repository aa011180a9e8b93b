#include "core/can/bus_load.h"

#include <limits>

namespace cdhm::can {

bool CycleTraffic::add(std::uint8_t data_bytes, std::uint32_t count) {
  if (data_bytes > kMaxDataLength) return false;
  frames_by_length[data_bytes] += count;
  return true;
}

std::uint64_t worstCaseCycleBits(const CycleTraffic& traffic) {
  std::uint64_t bits = 0;
  for (std::uint8_t length = 0; length <= kMaxDataLength; ++length) {
    bits +=
        static_cast<std::uint64_t>(traffic.frames_by_length[length]) * worstCaseFrameBits(length);
  }
  return bits;
}

double busLoadFraction(const CycleTraffic& traffic, double cycle_rate_hz, double bitrate_bit_s,
                       double background_bits_per_s) {
  const double bits_per_s =
      static_cast<double>(worstCaseCycleBits(traffic)) * cycle_rate_hz + background_bits_per_s;
  return bits_per_s / bitrate_bit_s;
}

double maxCycleRateHz(const CycleTraffic& traffic, double bitrate_bit_s, double max_load_fraction,
                      double background_bits_per_s) {
  const double available_bits_per_s = max_load_fraction * bitrate_bit_s - background_bits_per_s;
  if (available_bits_per_s <= 0) return 0.0;
  const std::uint64_t cycle_bits = worstCaseCycleBits(traffic);
  if (cycle_bits == 0) return std::numeric_limits<double>::infinity();
  return available_bits_per_s / static_cast<double>(cycle_bits);
}

}  // namespace cdhm::can
