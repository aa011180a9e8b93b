#include "core/can/cob_id.h"

#include "core/can/frame.h"

namespace cdhm::can {

Result<CobId> classifyCobId(std::uint32_t id) {
  if (id > kMaxStandardId) {
    return DecodeError{ErrorKind::kInvalidFrame,
                       "identifier above 0x7FF (only 11-bit ids are used)"};
  }
  const auto node = static_cast<std::uint8_t>(id & 0x7F);
  const std::uint32_t base = id & ~0x7Fu;

  // Broadcast services live at the base of their function code; the rest of the range is unused.
  switch (base) {
    case 0x000:
      if (node == 0) return CobId{Function::kNmt, 0};
      return DecodeError{ErrorKind::kWrongCobId, "COB-ID 0x001..0x07F is not assigned"};
    case 0x080:
      if (node == 0) return CobId{Function::kSync, 0};
      return CobId{Function::kEmcy, node};
    case 0x100:
      if (node == 0) return CobId{Function::kTime, 0};
      return DecodeError{ErrorKind::kWrongCobId, "COB-ID 0x101..0x17F is not assigned"};
    case 0x680:
      return DecodeError{ErrorKind::kWrongCobId, "COB-ID 0x680..0x6FF is not assigned"};
    case 0x780:
      return DecodeError{ErrorKind::kWrongCobId,
                         "COB-ID 0x780..0x7FF is reserved (LSS), not a node service"};
    default:
      break;
  }

  // Per-node services: 0x180..0x67F and 0x700..0x77F, node 1..127.
  if (node == 0) {
    return DecodeError{ErrorKind::kWrongCobId, "per-node COB-ID with node id 0"};
  }
  static constexpr Function kPerNode[] = {
      Function::kTpdo1,       Function::kRpdo1,      Function::kTpdo2,    Function::kRpdo2,
      Function::kTpdo3,       Function::kRpdo3,      Function::kTpdo4,    Function::kRpdo4,
      Function::kSdoResponse, Function::kSdoRequest, Function::kHeartbeat};
  for (Function function : kPerNode) {
    if (cobIdBase(function) == base) return CobId{function, node};
  }
  return DecodeError{ErrorKind::kWrongCobId, "COB-ID not in the predefined connection set"};
}

std::string_view functionName(Function function) {
  switch (function) {
    case Function::kNmt:
      return "NMT";
    case Function::kSync:
      return "SYNC";
    case Function::kEmcy:
      return "EMCY";
    case Function::kTime:
      return "TIME";
    case Function::kTpdo1:
      return "TPDO1";
    case Function::kRpdo1:
      return "RPDO1";
    case Function::kTpdo2:
      return "TPDO2";
    case Function::kRpdo2:
      return "RPDO2";
    case Function::kTpdo3:
      return "TPDO3";
    case Function::kRpdo3:
      return "RPDO3";
    case Function::kTpdo4:
      return "TPDO4";
    case Function::kRpdo4:
      return "RPDO4";
    case Function::kSdoResponse:
      return "SDO response";
    case Function::kSdoRequest:
      return "SDO request";
    case Function::kHeartbeat:
      return "heartbeat";
  }
  return "unknown";
}

}  // namespace cdhm::can
