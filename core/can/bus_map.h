#pragma once
// The bus map (the arm file's `can` section: core/model/bus_map.h) as the CAN driver sees it: its
// types under can::, and the traffic a map puts on an interface each cycle (bus_load.h's budget).

#include <vector>

#include "core/can/bus_load.h"
#include "core/can/heartbeat.h"
#include "core/can/sensor_pdo.h"
#include "core/model/bus_map.h"

namespace cdhm::can {

using model::BoardSpec;
using model::BusMap;
using model::BusMapError;
using model::BusSpec;
using model::DriveMode;
using model::DriveSettings;
using model::DriveSpec;
using model::DriveType;
using model::findDriveType;
using model::knownDriveTypes;
using model::validateBusMap;
static_assert(model::kBoardChannels == kSensorChannels, "a board's channels are its TPDO's counts");
static_assert(model::kConsoleNodeId == kConsoleNodeId, "the console's node id");

/// The console's own heartbeat period (protocol.md: `77F#05` every 20 ms).
inline constexpr double kConsoleHeartbeatPeriodS = 0.020;
/// The period of every node's heartbeat (0x1017 of the drives; the boards' firmware).
inline constexpr double kNodeHeartbeatPeriodS = 0.100;

/// The traffic of one control cycle on the interface that carries the buses of `buses_on_interface`
/// (indices into map.buses): one SYNC, per drive one RPDO1 (4 bytes, or the 8-byte PVT record in
/// Interpolated Position Mode) and one TPDO1 (6 bytes), per board one TPDO1 (8 bytes).
CycleTraffic cycleTraffic(const BusMap& map, const std::vector<int>& buses_on_interface);

/// Heartbeat traffic on that interface, bits per second: the console's and every node's.
double heartbeatBitsPerSecond(const BusMap& map, const std::vector<int>& buses_on_interface);

}  // namespace cdhm::can
