#include "core/can/bus_map.h"

#include <set>

namespace cdhm::can {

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

}  // namespace cdhm::can
