#pragma once
// The bus map (the arm file's `can` section: core/model/bus_map.h) as the CAN driver sees it: its
// types under can::, and the traffic a map puts on an interface each cycle (core/model/bus_load.h's
// budget).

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

using model::cycleTraffic;
using model::heartbeatBitsPerSecond;
using model::kConsoleHeartbeatPeriodS;
using model::kNodeHeartbeatPeriodS;

}  // namespace cdhm::can
