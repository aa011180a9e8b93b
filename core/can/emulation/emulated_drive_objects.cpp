// The emulated drive's object dictionary (emulated_drive.h): SDO uploads and downloads of the
// objects an EPOS2 configuration touches, the PDO communication and mapping objects included.

#include <cstdlib>

#include "core/can/byte_order.h"
#include "core/can/emulation/emulated_drive.h"
#include "core/can/epos2_config.h"
#include "core/can/sdo.h"
#include "core/can/sdo_abort.h"

namespace cdhm::can::emulation {
namespace {

namespace obj = epos2_object;
constexpr std::uint16_t kDeviceType = 0x1000, kErrorRegister = 0x1001, kIdentity = 0x1018;
constexpr std::uint32_t kCiA402Servo = 0x00020192;
constexpr std::uint32_t kMaxonVendorId = 0x000000FB;

// Size in bytes of the plain (non-PDO) objects; 0 when the object does not exist.
std::uint8_t plainObjectSize(std::uint16_t index, std::uint8_t sub) {
  switch (index) {
    case kDeviceType:
      return sub == 0 ? 4 : 0;
    case kErrorRegister:
      return sub == 0 ? 1 : 0;
    case obj::kSyncCobId:
      return sub == 0 ? 4 : 0;
    case obj::kConsumerHeartbeat:
      return sub == 0 ? 1 : sub <= 2 ? 4 : 0;
    case obj::kProducerHeartbeat:
      return sub == 0 ? 2 : 0;
    case kIdentity:
      return sub == 0 ? 1 : sub == 1 ? 4 : 0;
    case obj::kPositionSetpoint:
      return sub == 0 ? 4 : 0;
    case obj::kControlword:
      return sub == 0 ? 2 : 0;
    case obj::kStatusword:
      return sub == 0 ? 2 : 0;
    case obj::kAbortConnectionOption:
      return sub == 0 ? 2 : 0;
    case obj::kModesOfOperation:
      return sub == 0 ? 1 : 0;
    case obj::kModesDisplay:
      return sub == 0 ? 1 : 0;
    case obj::kPositionActual:
      return sub == 0 ? 4 : 0;
    case obj::kMaxFollowingError:
      return sub == 0 ? 4 : 0;
    case obj::kSoftwarePositionLimit:
      return sub <= 2 ? (sub == 0 ? 1 : 4) : 0;
    case obj::kMotorData:  // continuous, output current limit, pole pairs, max speed, thermal constant
      return sub == 0 || sub == 3 ? 1 : sub == 1 || sub == 2 || sub == 5 ? 2 : sub == 4 ? 4 : 0;
    case obj::kVelocityActual:
    case obj::kTargetPosition:
    case obj::kTargetVelocity:
    case obj::kMaxProfileVelocity:
    case obj::kMaxAcceleration:
      return sub == 0 ? 4 : 0;
    default:
      return 0;
  }
}


}  // namespace

void EmulatedDrive::handleSdo(const Frame& frame, FrameOut& out) {
  const Result<SdoRequest> req = decodeSdoRequest(frame);
  if (!req.ok()) {
    // Unknown or unsupported command specifier: abort with what index the frame names.
    const Result<Frame> abort = encodeSdoResponse(sdoAbortResponse(
        m_node, readU16(frame.data, 1), frame.data[3], sdo_abort::kUnknownCommand));
    if (abort.ok() && frame.dlc == 8) out.push_back(*abort);
    return;
  }
  if (req->kind == SdoRequestKind::kAbort) return;
  SdoResponse resp;
  if (req->kind == SdoRequestKind::kUpload) {
    std::uint32_t value = 0;
    std::uint8_t size = 0;
    const std::uint32_t abort = readObject(req->index, req->subindex, value, size);
    resp = abort ? sdoAbortResponse(m_node, req->index, req->subindex, abort)
                 : sdoUploadData(m_node, req->index, req->subindex, size, value);
  } else {
    const std::uint32_t abort =
        writeObject(req->index, req->subindex, req->value, req->size, req->size_indicated, out);
    resp = abort ? sdoAbortResponse(m_node, req->index, req->subindex, abort)
                 : sdoDownloadAck(m_node, req->index, req->subindex);
  }
  const Result<Frame> f = encodeSdoResponse(resp);
  if (f.ok()) out.push_back(*f);
}

bool EmulatedDrive::readPdoObject(std::uint16_t index, std::uint8_t sub, std::uint32_t& value, std::uint8_t& size,
                                  std::uint32_t& abort) const {
  abort = 0;
  const bool rcom = index >= obj::kRpdoCommunication && index < obj::kRpdoCommunication + 4;
  const bool tcom = index >= obj::kTpdoCommunication && index < obj::kTpdoCommunication + 4;
  if (rcom || tcom) {
    const Pdo& p = rcom ? m_rpdo[index - obj::kRpdoCommunication] : m_tpdo[index - obj::kTpdoCommunication];
    if (sub == 0) {
      value = tcom ? 3 : 2;  // a TPDO's sub 3 is its inhibit time
      size = 1;
    } else if (sub == 1) {
      value = p.cob_id;
      size = 4;
    } else if (sub == 2) {
      value = p.type;
      size = 1;
    } else if (sub == 3 && tcom) {
      value = p.inhibit_100us;
      size = 2;
    } else {
      abort = sdo_abort::kNoSubindex;
    }
    return true;
  }
  const bool rmap = index >= obj::kRpdoMapping && index < obj::kRpdoMapping + 4;
  const bool tmap = index >= obj::kTpdoMapping && index < obj::kTpdoMapping + 4;
  if (!rmap && !tmap) return false;
  const Pdo& p = rmap ? m_rpdo[index - obj::kRpdoMapping] : m_tpdo[index - obj::kTpdoMapping];
  if (sub == 0) {
    value = p.count;
    size = 1;
  } else if (sub <= 8) {
    value = p.map[sub - 1];
    size = 4;
  } else {
    abort = sdo_abort::kNoSubindex;
  }
  return true;
}

std::uint32_t EmulatedDrive::readObject(std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                                        std::uint8_t& size) const {
  if (std::uint32_t abort = 0; readPdoObject(index, sub, value, size, abort)) return abort;
  if (const std::uint8_t homing_size = homingObjectSize(index, sub)) {
    size = homing_size;
    readHomingObject(index, sub, value);
    return 0;
  }
  if (homingObjectSize(index, 0) || homingObjectSize(index, 1)) return sdo_abort::kNoSubindex;
  if (std::uint32_t abort = 0; readIpmObject(index, sub, value, size, abort)) return abort;
  size = plainObjectSize(index, sub);
  if (size == 0) {
    // The object exists with other subindices, or not at all.
    return plainObjectSize(index, 0) || plainObjectSize(index, 1) ? sdo_abort::kNoSubindex
                                                                  : sdo_abort::kNoObject;
  }
  switch (index) {
    case kDeviceType:
      value = kCiA402Servo;
      break;
    case kErrorRegister:
      value = m_error_register;
      break;
    case obj::kSyncCobId:
      value = m_sync_cob_id;
      break;
    case obj::kConsumerHeartbeat:
      value = sub == 0 ? 2 : sub == 1 ? m_consumer : m_consumer2;
      break;
    case obj::kProducerHeartbeat:
      value = m_producer_ms;
      break;
    case kIdentity:
      value = sub == 0 ? 1 : kMaxonVendorId;
      break;
    case obj::kPositionSetpoint:
      value = static_cast<std::uint32_t>(m_setpoint);
      break;
    case obj::kControlword:
      value = m_controlword;
      break;
    case obj::kStatusword:
      value = statusword();
      break;
    case obj::kAbortConnectionOption:
      value = static_cast<std::uint16_t>(m_abort_option);
      break;
    case obj::kModesOfOperation:
    case obj::kModesDisplay:
      value = static_cast<std::uint8_t>(m_mode);
      break;
    case obj::kPositionActual:
      value = static_cast<std::uint32_t>(m_actual);
      break;
    case obj::kMaxFollowingError:
      value = m_max_following;
      break;
    case obj::kSoftwarePositionLimit:
      value = sub == 0 ? 2 : static_cast<std::uint32_t>(sub == 1 ? m_limit_min : m_limit_max);
      break;
    case obj::kMotorData:
      value = sub == 0 ? 5 : sub == 1 ? m_current_cont : sub == 2 ? m_current_peak : m_motor_data_more[sub - 3];
      break;
    case obj::kVelocityActual:
      value = 0;
      break;
    case obj::kTargetPosition:
      value = static_cast<std::uint32_t>(m_target_position);
      break;
    case obj::kTargetVelocity:
      value = static_cast<std::uint32_t>(m_target_velocity);
      break;
    case obj::kMaxProfileVelocity:
      value = m_max_profile_velocity;
      break;
    case obj::kMaxAcceleration:
      value = m_max_acceleration;
      break;
    default:
      return sdo_abort::kNoObject;
  }
  return 0;
}

bool EmulatedDrive::objectBits(std::uint32_t mapping, std::uint8_t& bits) const {
  const std::uint16_t index = static_cast<std::uint16_t>(mapping >> 16);
  const std::uint8_t sub = static_cast<std::uint8_t>((mapping >> 8) & 0xFF);
  // The objects this drive lets PDOs carry.
  const bool mappable = index == obj::kPositionSetpoint || index == obj::kControlword ||
                        index == obj::kStatusword || index == obj::kModesOfOperation ||
                        index == obj::kPositionActual || index == obj::kModesDisplay ||
                        index == obj::kVelocityActual || index == obj::kTargetPosition ||
                        index == obj::kTargetVelocity;
  if (index == obj::kCurrentActual && sub == 0) {  // current actual value (I16, mA), TPDOs
    bits = 16;
    return true;
  }
  if (index == obj::kInterpolationRecord && sub == 0) {  // the PVT record, RPDOs only
    bits = 64;
    return true;
  }
  if (!mappable || sub != 0) return false;
  bits = static_cast<std::uint8_t>(plainObjectSize(index, sub) * 8);
  return true;
}

std::uint32_t EmulatedDrive::writePdoObject(std::uint16_t index, std::uint8_t sub,
                                            std::uint32_t value) {
  const bool rcomm = index >= obj::kRpdoCommunication && index < obj::kRpdoCommunication + 4;
  const bool tcomm = index >= obj::kTpdoCommunication && index < obj::kTpdoCommunication + 4;
  if (rcomm || tcomm) {
    Pdo& p =
        rcomm ? m_rpdo[index - obj::kRpdoCommunication] : m_tpdo[index - obj::kTpdoCommunication];
    if (sub == 0) return sdo_abort::kReadOnly;
    if (sub == 1) {
      // CiA 301: the COB-ID of a valid PDO cannot change; invalidate it first.
      const bool stays_valid = (value & 0x80000000u) == 0;
      if (p.valid() && stays_valid && (value & 0x7FF) != (p.cob_id & 0x7FF))
        return sdo_abort::kValueRange;
      if ((value & 0x7FF) == 0) return sdo_abort::kValueRange;
      // No remote requests of a TPDO (bit 30 of its COB-ID): refused when cleared, as a strict
      // drive that does not answer RTR frames may.
      if (tcomm && (value & kPdoNoRtr) == 0) return sdo_abort::kValueRange;
      p.cob_id = value & (tcomm ? 0xC00007FFu : 0x800007FFu);
      p.pending = false;
      p.syncs = 0;
      p.sent_once = false;
      return 0;
    }
    if (sub == 2) {
      if (value > 240 && value < 252) return sdo_abort::kValueRange;
      p.type = static_cast<std::uint8_t>(value);
      p.syncs = 0;
      return 0;
    }
    if (sub == 3 && tcomm) {
      if (p.valid()) return sdo_abort::kUnsupportedAccess;  // CiA 301: only while invalid
      p.inhibit_100us = static_cast<std::uint16_t>(value);
      return 0;
    }
    return sdo_abort::kNoSubindex;
  }
  const bool rmap = index >= obj::kRpdoMapping && index < obj::kRpdoMapping + 4;
  Pdo& p = rmap ? m_rpdo[index - obj::kRpdoMapping] : m_tpdo[index - obj::kTpdoMapping];
  if (sub > 8) return sdo_abort::kNoSubindex;
  if (p.valid()) return sdo_abort::kUnsupportedAccess;  // mapping changes only while invalid
  if (sub == 0) {
    if (value > 8) return sdo_abort::kValueRange;
    std::size_t bits = 0;
    for (std::uint32_t k = 0; k < value; ++k) {
      std::uint8_t b = 0;
      if (!objectBits(p.map[k], b)) return sdo_abort::kCannotMap;
      bits += b;
    }
    if (bits > 64) return sdo_abort::kPdoLengthExceeded;
    p.count = static_cast<std::uint8_t>(value);
    return 0;
  }
  if (p.count != 0) return sdo_abort::kUnsupportedAccess;  // entries change only while sub 0 is 0
  std::uint8_t bits = 0;
  if (!objectBits(value, bits)) return sdo_abort::kCannotMap;
  if (bits != mappedLength(value)) return sdo_abort::kCannotMap;
  p.map[sub - 1] = value;
  return 0;
}

std::uint32_t EmulatedDrive::writeObject(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                         std::uint8_t size, bool size_indicated, FrameOut& out) {
  if ((index >= obj::kRpdoCommunication && index < obj::kRpdoCommunication + 4) ||
      (index >= obj::kTpdoCommunication && index < obj::kTpdoCommunication + 4) ||
      (index >= obj::kRpdoMapping && index < obj::kRpdoMapping + 4) ||
      (index >= obj::kTpdoMapping && index < obj::kTpdoMapping + 4)) {
    // Communication objects: sub 1 COB-ID (U32), sub 2 type (U8); mapping objects: sub 0 count
    // (U8), entries U32.
    const bool mapping = (index >= obj::kRpdoMapping && index < obj::kRpdoMapping + 4) ||
                         (index >= obj::kTpdoMapping && index < obj::kTpdoMapping + 4);
    const std::uint8_t expected = sub == 0 ? 1 : mapping ? 4 : sub == 1 ? 4 : sub == 3 ? 2 : 1;
    if (size_indicated && size != expected) return sdo_abort::kLengthMismatch;
    return writePdoObject(index, sub, value);
  }
  if (const std::uint8_t homing_size = homingObjectSize(index, sub)) {
    if (size_indicated && size != homing_size) return sdo_abort::kLengthMismatch;
    std::uint32_t abort = 0;
    writeHomingObject(index, sub, value, abort);
    return abort;
  }
  if (homingObjectSize(index, 0) || homingObjectSize(index, 1)) return sdo_abort::kNoSubindex;
  if (std::uint32_t abort = 0; writeIpmObject(index, sub, value, size, size_indicated, abort)) return abort;
  const std::uint8_t object_size = plainObjectSize(index, sub);
  if (object_size == 0)
    return plainObjectSize(index, 0) || plainObjectSize(index, 1) ? sdo_abort::kNoSubindex
                                                                  : sdo_abort::kNoObject;
  if (size_indicated && size != object_size) return sdo_abort::kLengthMismatch;
  switch (index) {
    case obj::kSyncCobId:
      // This emulator consumes SYNC on 0x080 only (bit 30 would make it a SYNC producer).
      if (value != 0x80) return sdo_abort::kValueRange;
      m_sync_cob_id = value;
      return 0;
    case obj::kConsumerHeartbeat:
      if (sub == 0) return sdo_abort::kReadOnly;
      if (sub == 2) {
        m_consumer2 = value;
        return 0;
      }
      m_consumer = value;
      m_consumer_armed = false;  // armed by the next heartbeat of that node
      return 0;
    case obj::kProducerHeartbeat:
      m_producer_ms = static_cast<std::uint16_t>(value);
      return 0;
    case obj::kPositionSetpoint:
      setSetpoint(static_cast<std::int32_t>(value), out);
      return 0;
    case obj::kControlword:
      controlword(static_cast<std::uint16_t>(value), out);
      return 0;
    case obj::kModesOfOperation: {
      const std::int8_t mode = static_cast<std::int8_t>(value & 0xFF);
      if (mode < -6 || mode > 10) return sdo_abort::kValueRange;
      setMode(mode, out);
      return 0;
    }
    case obj::kAbortConnectionOption: {
      const std::int16_t option = static_cast<std::int16_t>(value & 0xFFFF);
      if (option < 0 || option > 3) return sdo_abort::kValueRange;
      m_abort_option = option;
      return 0;
    }
    case obj::kMaxFollowingError:
      if (value == 0) return sdo_abort::kValueTooLow;
      m_max_following = value;
      return 0;
    case obj::kSoftwarePositionLimit:
      if (sub == 0) return sdo_abort::kReadOnly;
      (sub == 1 ? m_limit_min : m_limit_max) = static_cast<std::int32_t>(value);
      return 0;
    case obj::kMotorData:
      if (sub == 0) return sdo_abort::kReadOnly;
      if (sub > 2) {  // pole pairs, max speed, thermal constant: kept, not modelled
        m_motor_data_more[sub - 3] = value;
        return 0;
      }
      if (value == 0) return sdo_abort::kValueTooLow;
      (sub == 1 ? m_current_cont : m_current_peak) = static_cast<std::uint16_t>(value);
      return 0;
    case obj::kTargetPosition:
      m_target_position = static_cast<std::int32_t>(value);
      return 0;
    case obj::kTargetVelocity:
      m_target_velocity = static_cast<std::int32_t>(value);
      return 0;
    case obj::kMaxProfileVelocity:
      if (value == 0 || value > 25000) return value == 0 ? sdo_abort::kValueTooLow : sdo_abort::kValueTooHigh;
      m_max_profile_velocity = value;
      return 0;
    case obj::kMaxAcceleration:
      if (value == 0) return sdo_abort::kValueTooLow;
      m_max_acceleration = value;
      return 0;
    default:
      return sdo_abort::kReadOnly;  // 0x1000, 0x1001, 0x1018, 0x6041, 0x6061, 0x6064
  }
}

}  // namespace cdhm::can::emulation
