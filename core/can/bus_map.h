#pragma once
// Which CAN node is which part of the arm: the `can` section of the arm file (protocol.md, "What
// the arm file says about the bus"). Plain data and checks, no Qt and no I/O: core/io fills it from
// the file, CanArm and cdhm-armsim read it. The interfaces the buses run on at a given moment (the
// four buses of the paper's arm, or all of them squeezed onto virtualcan's can0 and can1) are
// chosen on the command line: see interface_spec.h.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/can/bus_load.h"
#include "core/can/sensor_pdo.h"

namespace cdhm::can {

/// One CAN bus of the arm (arm file `can.buses[i]`).
struct BusSpec {
  std::string name;                 ///< the interface it normally runs on, e.g. "can0"
  std::uint32_t bitrate_bit_s = 0;  ///< 10 kbit/s .. 1 Mbit/s
};

/// One EPOS2 drive: a cable motor or the linear actuator (arm file `can.buses[i].drives[k]`).
struct DriveSpec {
  int cable = -1;         ///< 0-based cable index, or kFeed for the linear actuator
  std::uint8_t node = 0;  ///< CANopen node id, 1..127
  int bus = 0;            ///< index into BusMap::buses

  static constexpr int kFeed = -1;
  bool isFeed() const { return cable == kFeed; }
};

/// One potentiometer acquisition board (arm file `can.buses[i].boards[k]`).
struct BoardSpec {
  std::uint8_t node = 0;  ///< CANopen node id, 1..127 (0x41.. on the paper's arm)
  int bus = 0;            ///< index into BusMap::buses
  /// Per channel 1..4 (index 0..3): the sensor it reads as an index into the angle vector
  /// [α1, β1, α2, …] (2·(joint−1) + axis), or -1 for an unused channel.
  std::array<int, kSensorChannels> angle{-1, -1, -1, -1};
};

/// Settings written to every drive at configuration (arm file `can.drive`).
struct DriveSettings {
  double max_following_error_m = 0;         ///< 0x6065, converted to counts per axis
  std::uint16_t continuous_current_mA = 0;  ///< 0x6410 sub 1
  std::uint16_t peak_current_mA = 0;        ///< 0x6410 sub 2
  /// 0x607D of the cable drives, in metres of cable in the drive's own frame (the encoder's zero).
  /// The feed drive's limits are the feed's travel (arm file `feed.travel_m`).
  double cable_software_limit_min_m = 0, cable_software_limit_max_m = 0;
};

/// The whole bus layout of an arm.
struct BusMap {
  std::vector<BusSpec> buses;
  std::vector<DriveSpec> drives;  ///< every cable once and the feed once, in file order
  std::vector<BoardSpec> boards;
  DriveSettings drive;

  /// Index into `drives` of cable `cable` (0-based), or of the feed for DriveSpec::kFeed; -1 if
  /// absent.
  int driveIndex(int cable) const;
};

/// A problem in a bus map: the field (dotted path under `can`, as in the arm file) and the reason.
struct BusMapError {
  std::string field;
  std::string reason;
};

/// Checks a bus map against an arm of `cables` cables and `angles` sensors (2 per joint): every
/// bus named once with a bitrate CAN supports; every cable and the feed driven exactly once; node
/// ids 1..127, unique on their bus (drives and boards together; 0x7F is the console's); every
/// sensor read by exactly one board channel; the drive settings in range. Returns every problem.
std::vector<BusMapError> validateBusMap(const BusMap& map, int cables, int angles);

/// The console's own heartbeat period (protocol.md: `77F#05` every 20 ms).
inline constexpr double kConsoleHeartbeatPeriodS = 0.020;
/// The period of every node's heartbeat (0x1017 of the drives; the boards' firmware).
inline constexpr double kNodeHeartbeatPeriodS = 0.100;

/// The traffic of one control cycle on the interface that carries the buses of `buses_on_interface`
/// (indices into map.buses): one SYNC, per drive one RPDO1 (4 bytes) and one TPDO1 (6 bytes), per
/// board one TPDO1 (8 bytes).
CycleTraffic cycleTraffic(const BusMap& map, const std::vector<int>& buses_on_interface);

/// Heartbeat traffic on that interface, bits per second: the console's and every node's.
double heartbeatBitsPerSecond(const BusMap& map, const std::vector<int>& buses_on_interface);

}  // namespace cdhm::can
