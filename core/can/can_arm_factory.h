#pragma once
// The seam's factory of the CAN arm (architecture.md): what the console and the CLI need to name a
// CAN arm, check it and build it, without CanArm's own header (can_arm.h) or the bus's. The layering
// test lets core/runtime, widgets/ and app/console include this header of core/can and no other.

#include <string>
#include <vector>

#include "core/can/bus_map.h"
#include "core/can/interface_spec.h"
#include "core/hw/arm.h"

namespace cdhm::can {

/// The highest worst-case load of any interface a CAN arm is run at (protocol.md, bus budget): the
/// rest is for retransmissions, emergencies and SDO traffic. The console and cdhm run both use it,
/// and the arm-file loader on the file's own buses (core/model/bus_load.h).
inline constexpr double kMaxBusLoad = model::kMaxBusLoad;

/// A CAN arm to connect (`cdhm-console --can`, Arm → Connect to CAN arm…, `cdhm run --hardware`):
/// the spec, where its buses go and what that loads them with.
struct CanArmTarget {
  std::string spec;                ///< "virtualcan:can0,can1", as given
  can::BusLayout layout;           ///< the arm file's buses placed on the spec's interfaces
  double connect_timeout_s = 2.0;  ///< per interface, to reach the connected state
  std::string bus_load_report;     ///< CanArm::busLoadReport() at the control rate
  std::string bus_load_summary;    ///< the same in short: "can0 45.5 %, can1 44.8 %"
  std::string log_path;            ///< every frame to this candump log (empty: none)
  /// Home the feed at connect if it has not been homed since power-on (CanArmOptions::home_feed):
  /// it retracts to its stop. Without it such a connect is refused with the reason.
  bool home_feed = false;
};

/// Parses `spec` for `map` and checks the bus load at `rate_hz` (kMaxBusLoad at most). False with
/// a message that begins with the quoted spec (or the offending part of it) and says what is
/// expected; the connect timeout must be in (0, 60] s.
bool parseCanArmTarget(const can::BusMap& map, const std::string& spec, double rate_hz,
                       double connect_timeout_s, CanArmTarget& target, std::string& error);

/// The session's factory of the CAN arm of `target` (makeCanArm in can_arm.h), at the control rate
/// of the model it is given. The factory keeps copies of `map` and `target`.
hw::ArmFactory canArmFactory(const BusMap& map, const CanArmTarget& target);

/// The names of Qt's CAN bus plugins on this machine (socketcan, virtualcan, …), for a dialog
/// that offers them.
std::vector<std::string> canPlugins();

}  // namespace cdhm::can
