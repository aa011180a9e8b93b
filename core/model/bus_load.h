#pragma once
// The bus-load budget of protocol.md, on the arm file's bus map (bus_map.h): a standard frame with
// s data bytes takes at most 55 + 10·s bits on the wire (stuffing and intermission included), and
// the traffic a map puts on each bus every control cycle. Plain C++ like the map, so that the
// arm-file loader checks a map's load (core/io) as the CAN driver does at connect (core/can, whose
// bus_load.h and bus_map.h name these under can::).

#include <array>
#include <cstdint>
#include <vector>

#include "core/model/bus_map.h"

namespace cdhm::model {

/// The most data bytes of a classic CAN frame.
inline constexpr std::uint8_t kMaxFrameDataBytes = 8;

/// The highest share of a bus the console lets the arm's traffic take (protocol.md).
inline constexpr double kMaxBusLoad = 0.70;

/// The console's own heartbeat period (protocol.md: `77F#05` every 20 ms).
inline constexpr double kConsoleHeartbeatPeriodS = 0.020;
/// The period of every node's heartbeat (0x1017 of the drives; the boards' firmware).
inline constexpr double kNodeHeartbeatPeriodS = 0.100;

/// Worst-case bits of a standard data frame with `data_bytes` (0..8) bytes: 55 + 10·s.
/// Precondition: data_bytes <= 8 (larger values are counted as 8).
constexpr std::uint32_t worstCaseFrameBits(std::uint8_t data_bytes) {
  return 55u + 10u * (data_bytes <= kMaxFrameDataBytes ? data_bytes : kMaxFrameDataBytes);
}

/// The frames one control cycle puts on one bus, counted by data length.
struct CycleTraffic {
  std::array<std::uint32_t, kMaxFrameDataBytes + 1> frames_by_length{};  ///< index = data bytes 0..8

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

/// The traffic of one control cycle on the interface that carries the buses of `buses_on_interface`
/// (indices into map.buses): one SYNC, per drive one RPDO1 (4 bytes, or the 8-byte PVT record in
/// Interpolated Position Mode) and one TPDO1 (8 bytes: statusword, position, current), per board
/// one TPDO1 (8 bytes).
CycleTraffic cycleTraffic(const BusMap& map, const std::vector<int>& buses_on_interface);

/// Heartbeat traffic on that interface, bits per second: the console's and every node's.
double heartbeatBitsPerSecond(const BusMap& map, const std::vector<int>& buses_on_interface);

/// Each bus of `map` on an interface of its own at its bitrate: its worst-case load at `rate_hz`
/// (as CanArm counts it at connect on the file's own buses).
std::vector<double> busLoads(const BusMap& map, double rate_hz);

}  // namespace cdhm::model
