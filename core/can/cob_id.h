#pragma once
// COB-IDs of the CiA 301 predefined connection set: function code (bits 10..7) + node id
// (bits 6..0). The codec knows only these function codes; which node is a drive or a sensor board
// is the arm file's business.

#include <cstdint>
#include <string_view>

#include "core/can/result.h"

namespace cdhm::can {

/// Smallest and largest CANopen node id.
inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;

/// True when `node` is a valid CANopen node id (1..127).
constexpr bool isValidNodeId(unsigned node) { return node >= kMinNodeId && node <= kMaxNodeId; }

/// The service a COB-ID belongs to.
enum class Function : std::uint8_t {
  kNmt,          ///< NMT command, only COB-ID 0x000
  kSync,         ///< SYNC, only COB-ID 0x080
  kEmcy,         ///< emergency, 0x080 + node (node >= 1)
  kTime,         ///< TIME stamp, only COB-ID 0x100 (recognised, not used)
  kTpdo1,        ///< transmit PDO 1 (device → console), 0x180 + node
  kRpdo1,        ///< receive PDO 1 (console → device), 0x200 + node
  kTpdo2,        ///< 0x280 + node
  kRpdo2,        ///< 0x300 + node
  kTpdo3,        ///< 0x380 + node
  kRpdo3,        ///< 0x400 + node
  kTpdo4,        ///< 0x480 + node
  kRpdo4,        ///< 0x500 + node
  kSdoResponse,  ///< SDO server → client (the drive answers), 0x580 + node
  kSdoRequest,   ///< SDO client → server (the console asks), 0x600 + node
  kHeartbeat,    ///< NMT error control (heartbeat / boot-up), 0x700 + node
};

/// A COB-ID split into its service and node. `node` is 0 for NMT, SYNC and TIME.
struct CobId {
  Function function = Function::kNmt;
  std::uint8_t node = 0;

  bool operator==(const CobId&) const = default;
};

/// Splits an 11-bit identifier into (function, node), or says why it is not part of the
/// predefined connection set (above 0x7FF, node 0 of a per-node service, 0x001..0x07F,
/// 0x101..0x17F, 0x680..0x6FF, 0x780..0x7FF).
Result<CobId> classifyCobId(std::uint32_t id);

/// The COB-ID of `function` with node id 0 (0x000, 0x080, 0x100, 0x180, ..., 0x700).
constexpr std::uint32_t cobIdBase(Function function) {
  switch (function) {
    case Function::kNmt:
      return 0x000;
    case Function::kSync:
      return 0x080;
    case Function::kEmcy:
      return 0x080;
    case Function::kTime:
      return 0x100;
    case Function::kTpdo1:
      return 0x180;
    case Function::kRpdo1:
      return 0x200;
    case Function::kTpdo2:
      return 0x280;
    case Function::kRpdo2:
      return 0x300;
    case Function::kTpdo3:
      return 0x380;
    case Function::kRpdo3:
      return 0x400;
    case Function::kTpdo4:
      return 0x480;
    case Function::kRpdo4:
      return 0x500;
    case Function::kSdoResponse:
      return 0x580;
    case Function::kSdoRequest:
      return 0x600;
    case Function::kHeartbeat:
      return 0x700;
  }
  return 0x000;
}

/// The COB-ID of `function` for `node`. Precondition: node in 1..127 for per-node services
/// (ignored for NMT, SYNC and TIME); the node is masked to 7 bits, so no id exceeds 0x7FF.
constexpr std::uint32_t cobId(Function function, std::uint8_t node) {
  switch (function) {
    case Function::kNmt:
    case Function::kSync:
    case Function::kTime:
      return cobIdBase(function);
    default:
      return cobIdBase(function) + (node & 0x7Fu);
  }
}

/// A short English name of the service, e.g. "TPDO1", "SDO response".
std::string_view functionName(Function function);

}  // namespace cdhm::can
