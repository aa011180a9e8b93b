#pragma once
// The bus-load budget of protocol.md: a standard frame with s data bytes takes at most
// 55 + 10·s bits on the wire (stuffing and intermission included). It is the bus map's, and lives
// with it in core/model/bus_load.h (the arm-file loader checks a map's load too); named here under
// can:: for the CAN driver.

#include "core/can/frame.h"
#include "core/model/bus_load.h"

namespace cdhm::can {

static_assert(model::kMaxFrameDataBytes == kMaxDataLength, "one classic CAN frame");

using model::busLoadFraction;
using model::CycleTraffic;
using model::maxCycleRateHz;
using model::worstCaseCycleBits;
using model::worstCaseFrameBits;

}  // namespace cdhm::can
