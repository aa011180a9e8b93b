#include "core/model/bus_load.h"

#include <limits>
#include <set>

namespace cdhm::model {

bool CycleTraffic::add(std::uint8_t data_bytes, std::uint32_t count) {
  if (data_bytes > kMaxFrameDataBytes) return false;
  frames_by_length[data_bytes] += count;
  return true;
}

std::uint64_t worstCaseCycleBits(const CycleTraffic& traffic) {
  std::uint64_t bits = 0;
  for (std::uint8_t length = 0; length <= kMaxFrameDataBytes; ++length) {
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

CycleTraffic cycleTraffic(const BusMap& map, const std::vector<int>& buses_on_interface) {
  const std::set<int> on(buses_on_interface.begin(), buses_on_interface.end());
  CycleTraffic t;
  t.add(0, 1);  // SYNC
  for (const DriveSpec& d : map.drives) {
    if (!on.count(d.bus)) continue;
    t.add(map.drive_mode == DriveMode::kInterpolated ? 8 : 4, 1);  // RPDO1: setpoint, or PVT record
    t.add(8, 1);  // TPDO1: statusword + position + current
  }
  for (const BoardSpec& b : map.boards)
    if (on.count(b.bus)) t.add(8, 1);  // TPDO1: four counts
  return t;
}

double heartbeatBitsPerSecond(const BusMap& map, const std::vector<int>& buses_on_interface) {
  const std::set<int> on(buses_on_interface.begin(), buses_on_interface.end());
  int nodes = 0;
  for (const DriveSpec& d : map.drives) nodes += on.count(d.bus) ? 1 : 0;
  for (const BoardSpec& b : map.boards) nodes += on.count(b.bus) ? 1 : 0;
  const double frame = worstCaseFrameBits(1);
  return frame / kConsoleHeartbeatPeriodS + nodes * frame / kNodeHeartbeatPeriodS;
}

std::vector<double> busLoads(const BusMap& map, double rate_hz) {
  std::vector<double> out;
  for (int b = 0; b < static_cast<int>(map.buses.size()); ++b)
    out.push_back(busLoadFraction(cycleTraffic(map, {b}), rate_hz, map.buses[static_cast<std::size_t>(b)].bitrate_bit_s,
                                  heartbeatBitsPerSecond(map, {b})));
  return out;
}

}  // namespace cdhm::model
