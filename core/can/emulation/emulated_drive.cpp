#include "core/can/emulation/emulated_drive.h"

#include <cstdlib>
#include <initializer_list>

#include "core/can/byte_order.h"
#include "core/can/cob_id.h"
#include "core/can/emcy.h"
#include "core/can/epos2_config.h"
#include "core/can/nmt.h"
#include "core/can/sdo.h"
#include "core/can/sdo_abort.h"

namespace cdhm::can::emulation {
namespace {

namespace obj = epos2_object;
constexpr std::uint16_t kDeviceType = 0x1000, kErrorRegister = 0x1001, kIdentity = 0x1018;
constexpr std::uint16_t kModesDisplay = 0x6061;
constexpr std::uint32_t kCiA402Servo = 0x00020192;
constexpr std::uint32_t kMaxonVendorId = 0x000000FB;
// Error register bits (0x1001).
constexpr std::uint8_t kErrGeneric = 0x01, kErrCurrent = 0x02, kErrCommunication = 0x10,
                       kErrDeviceProfile = 0x20;

// Size in bytes of the plain (non-PDO) objects; 0 when the object does not exist.
std::uint8_t plainObjectSize(std::uint16_t index, std::uint8_t sub) {
  switch (index) {
    case kDeviceType:
      return sub == 0 ? 4 : 0;
    case kErrorRegister:
      return sub == 0 ? 1 : 0;
    case obj::kConsumerHeartbeat:
      return sub == 0 ? 1 : sub == 1 ? 4 : 0;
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
    case obj::kModesOfOperation:
      return sub == 0 ? 1 : 0;
    case kModesDisplay:
      return sub == 0 ? 1 : 0;
    case obj::kPositionActual:
      return sub == 0 ? 4 : 0;
    case obj::kMaxFollowingError:
      return sub == 0 ? 4 : 0;
    case obj::kSoftwarePositionLimit:
      return sub <= 2 ? (sub == 0 ? 1 : 4) : 0;
    case obj::kMotorData:
      return sub <= 2 ? (sub == 0 ? 1 : 2) : 0;
    default:
      return 0;
  }
}

std::uint8_t lengthOf(std::uint32_t mapping) { return static_cast<std::uint8_t>(mapping & 0xFF); }

}  // namespace

EmulatedDrive::EmulatedDrive(std::uint8_t node) : m_node(node) {
  resetApplication();
  resetCommunication();
}

void EmulatedDrive::resetCommunication() {
  const std::uint32_t n = m_node;
  auto pdo = [](std::uint32_t cob_id, std::initializer_list<std::uint32_t> entries) {
    Pdo p;
    p.cob_id = cob_id;
    p.type = 255;
    for (std::uint32_t e : entries) p.map[p.count++] = e;
    return p;
  };
  // Defaults like an EPOS2 out of the box: every PDO valid; RPDO3/RPDO4 map the setpoint too.
  m_rpdo[0] = pdo(0x200 + n, {pdoMappingEntry(obj::kControlword, 0, 16)});
  m_rpdo[1] = pdo(0x300 + n, {pdoMappingEntry(obj::kControlword, 0, 16),
                              pdoMappingEntry(obj::kModesOfOperation, 0, 8)});
  m_rpdo[2] = pdo(0x400 + n, {pdoMappingEntry(obj::kControlword, 0, 16),
                              pdoMappingEntry(obj::kPositionSetpoint, 0, 32)});
  m_rpdo[3] = pdo(0x500 + n, {pdoMappingEntry(obj::kControlword, 0, 16),
                              pdoMappingEntry(obj::kPositionSetpoint, 0, 32)});
  m_tpdo[0] = pdo(0x180 + n, {pdoMappingEntry(obj::kStatusword, 0, 16)});
  for (std::uint32_t p = 1; p < 4; ++p)
    m_tpdo[p] = pdo(0x180 + 0x100 * p + n, {pdoMappingEntry(obj::kStatusword, 0, 16),
                                            pdoMappingEntry(obj::kPositionActual, 0, 32)});
  m_producer_ms = 0;
  m_consumer = 0;
  m_consumer_armed = false;
}

void EmulatedDrive::resetApplication() {
  m_state = DriveState::kSwitchOnDisabled;
  m_setpoint = 0;
  m_controlword = 0;
  m_mode = 0;
  m_max_following = 2000;
  m_limit_min = INT32_MIN;
  m_limit_max = INT32_MAX;
  m_current_cont = 1000;
  m_current_peak = 2000;
  m_error_register = 0;
  m_following_error = false;
  m_last_emcy = 0;
  m_demand = m_actual;
}

void EmulatedDrive::powerOn(std::int64_t now_us, FrameOut& out) {
  m_powered = true;
  resetApplication();
  resetCommunication();
  m_nmt = NmtState::kPreOperational;
  m_next_heartbeat_us = now_us;
  out.push_back(encodeHeartbeat(m_node, NmtState::kBootUp));
}

void EmulatedDrive::powerOff() {
  m_powered = false;
  m_state = DriveState::kSwitchOnDisabled;
  m_demand = m_actual;
}

bool EmulatedDrive::motorEnabled() const {
  return m_powered && m_state == DriveState::kOperationEnabled && m_mode == kEpos2PositionMode;
}

std::uint16_t EmulatedDrive::statusword() const {
  std::uint16_t sw = 0;
  switch (m_state) {
    case DriveState::kNotReadyToSwitchOn:
      sw = 0x0000;
      break;
    case DriveState::kSwitchOnDisabled:
      sw = 0x0040;
      break;
    case DriveState::kReadyToSwitchOn:
      sw = 0x0021;
      break;
    case DriveState::kSwitchedOn:
      sw = 0x0023 | statusword::kVoltageEnabled;
      break;
    case DriveState::kOperationEnabled:
      sw = 0x0027 | statusword::kVoltageEnabled;
      break;
    case DriveState::kQuickStopActive:
      sw = 0x0007 | statusword::kVoltageEnabled;
      break;
    case DriveState::kFaultReactionActive:
      sw = 0x000F;
      break;
    case DriveState::kFault:
      sw = 0x0008;
      break;
    case DriveState::kUnknown:
      sw = 0x0008;
      break;
  }
  if (m_nmt == NmtState::kOperational) sw |= statusword::kRemote;
  if (m_following_error) sw |= statusword::kFollowingError;
  if (std::abs(static_cast<long long>(m_demand) - m_actual) <= 10) sw |= statusword::kTargetReached;
  return sw;
}

void EmulatedDrive::receive(const Frame& frame, std::int64_t now_us, FrameOut& out) {
  if (!m_powered || checkFrame(frame)) return;
  if (frame.id == 0x000) {
    handleNmt(frame, now_us, out);
    return;
  }
  if (isSync(frame)) {
    if (m_nmt == NmtState::kOperational) handleSync(out);
    return;
  }
  const Result<CobId> cob = classifyCobId(frame.id);
  if (!cob.ok()) return;
  if (cob->function == Function::kHeartbeat) {
    // The console's heartbeat, if this drive consumes it.
    const std::uint8_t watched = static_cast<std::uint8_t>((m_consumer >> 16) & 0x7F);
    const Result<Heartbeat> hb = decodeHeartbeat(frame);
    if (hb.ok() && (m_consumer & 0xFFFF) != 0 && hb->node == watched &&
        hb->state != NmtState::kBootUp) {
      m_consumer_armed = true;
      m_last_console_heartbeat_us = now_us;
    }
    return;
  }
  if (frame.id == cobId(Function::kSdoRequest, m_node)) {
    if (m_nmt != NmtState::kStopped) handleSdo(frame, out);
    return;
  }
  if (m_nmt != NmtState::kOperational) return;
  for (Pdo& pdo : m_rpdo)
    if (pdo.valid() && (pdo.cob_id & 0x7FF) == frame.id) handleRpdo(pdo, frame, out);
}

void EmulatedDrive::tick(std::int64_t now_us, FrameOut& out) {
  if (!m_powered) return;
  // Heartbeat producer.
  if (m_producer_ms > 0 && now_us >= m_next_heartbeat_us) {
    out.push_back(encodeHeartbeat(m_node, m_nmt));
    m_next_heartbeat_us = now_us + static_cast<std::int64_t>(m_producer_ms) * 1000;
  }
  // Heartbeat consumer: the console's heartbeat stopped.
  const std::int64_t timeout_us = static_cast<std::int64_t>(m_consumer & 0xFFFF) * 1000;
  if (m_consumer_armed && timeout_us > 0 && now_us - m_last_console_heartbeat_us > timeout_us) {
    m_consumer_armed = false;  // until the next heartbeat
    fault(emcy_code::kHeartbeatLost, kErrCommunication, out);
  }
}

void EmulatedDrive::raiseError(std::uint16_t code, FrameOut& out) {
  if (!m_powered) return;
  const std::uint8_t reg = code == emcy_code::kOverCurrent ? kErrCurrent
                           : (code & 0xFF00) == 0x8100     ? kErrCommunication
                                                           : kErrDeviceProfile;
  if (code == emcy_code::kFollowingError) m_following_error = true;
  fault(code, reg, out);
}

void EmulatedDrive::handleNmt(const Frame& frame, std::int64_t now_us, FrameOut& out) {
  const Result<NmtMessage> nmt = decodeNmt(frame);
  if (!nmt.ok() || (nmt->node != kNmtAllNodes && nmt->node != m_node)) return;
  switch (nmt->command) {
    case NmtCommand::kStart:
      m_nmt = NmtState::kOperational;
      break;
    case NmtCommand::kStop:
      m_nmt = NmtState::kStopped;
      break;
    case NmtCommand::kEnterPreOperational:
      m_nmt = NmtState::kPreOperational;
      break;
    case NmtCommand::kResetNode:
      powerOn(now_us, out);
      break;
    case NmtCommand::kResetCommunication:
      resetCommunication();
      m_nmt = NmtState::kPreOperational;
      m_next_heartbeat_us = now_us;
      out.push_back(encodeHeartbeat(m_node, NmtState::kBootUp));
      break;
  }
}

void EmulatedDrive::handleSync(FrameOut& out) {
  // 1. The servo's state at the SYNC: the following error check.
  if (motorEnabled() && std::abs(static_cast<long long>(m_demand) - m_actual) >
                            static_cast<long long>(m_max_following)) {
    m_following_error = true;
    fault(emcy_code::kFollowingError, kErrDeviceProfile, out);
  }
  // 2. Synchronous TPDOs sample the state at the SYNC.
  for (Pdo& pdo : m_tpdo) {
    if (!pdo.valid()) continue;
    if (pdo.type >= 1 && pdo.type <= 240) {
      if (++pdo.syncs >= pdo.type) {
        pdo.syncs = 0;
        sendTpdo(pdo, out, false);
      }
    } else if (pdo.type >= 254) {
      sendTpdo(pdo, out, true);  // event-driven: when the mapped data changed
    }
  }
  // 3. Synchronous RPDOs received since the last SYNC take effect now.
  for (Pdo& pdo : m_rpdo) {
    if (pdo.pending) {
      pdo.pending = false;
      if (pdo.valid()) applyRpdo(pdo, pdo.buffered, out);
    }
  }
}

void EmulatedDrive::sendTpdo(Pdo& pdo, FrameOut& out, bool only_on_change) {
  Frame f;
  f.id = pdo.cob_id & 0x7FF;
  std::size_t offset = 0;
  for (std::uint8_t k = 0; k < pdo.count; ++k) {
    const std::uint16_t index = static_cast<std::uint16_t>(pdo.map[k] >> 16);
    const std::uint8_t sub = static_cast<std::uint8_t>((pdo.map[k] >> 8) & 0xFF);
    const std::size_t bytes = lengthOf(pdo.map[k]) / 8;
    std::uint32_t value = 0;
    std::uint8_t size = 0;
    readObject(index, sub, value, size);
    if (offset + bytes > 8) break;
    writeLittleEndian(f.data, offset, bytes, value);
    offset += bytes;
  }
  f.dlc = static_cast<std::uint8_t>(offset);
  if (only_on_change && pdo.sent_once && f == pdo.last_sent) return;
  pdo.last_sent = f;
  pdo.sent_once = true;
  out.push_back(f);
}

void EmulatedDrive::handleRpdo(Pdo& pdo, const Frame& frame, FrameOut& out) {
  // An RPDO shorter than its mapping is not processed (EMCY 0x8210, as CiA 301 says).
  std::size_t bits = 0;
  for (std::uint8_t k = 0; k < pdo.count; ++k) bits += lengthOf(pdo.map[k]);
  if (frame.dlc * 8u < bits) {
    emergency(emcy_code::kPdoLength, out);
    return;
  }
  if (pdo.type <= 240) {
    pdo.buffered = frame;  // the newest one before the SYNC wins
    pdo.pending = true;
  } else {
    applyRpdo(pdo, frame, out);
  }
}

void EmulatedDrive::applyRpdo(const Pdo& pdo, const Frame& frame, FrameOut& out) {
  std::size_t offset = 0;
  for (std::uint8_t k = 0; k < pdo.count; ++k) {
    const std::size_t bytes = lengthOf(pdo.map[k]) / 8;
    const std::uint32_t value = readLittleEndian(frame.data, offset, bytes);
    offset += bytes;
    writeMapped(static_cast<std::uint16_t>(pdo.map[k] >> 16), value, out);
  }
}

void EmulatedDrive::writeMapped(std::uint16_t index, std::uint32_t value, FrameOut& out) {
  switch (index) {
    case obj::kPositionSetpoint:
      setSetpoint(static_cast<std::int32_t>(value), out);
      break;
    case obj::kControlword:
      controlword(static_cast<std::uint16_t>(value), out);
      break;
    case obj::kModesOfOperation:
      m_mode = static_cast<std::int8_t>(value & 0xFF);
      break;
    default:
      break;
  }
}

void EmulatedDrive::setSetpoint(std::int32_t counts, FrameOut& out) {
  m_setpoint = counts;
  if (!motorEnabled()) return;
  if (counts < m_limit_min || counts > m_limit_max) {
    fault(emcy_code::kSoftwarePositionLimit, kErrDeviceProfile, out);
    return;
  }
  m_demand = counts;
}

void EmulatedDrive::enterState(DriveState s) {
  const bool was_enabled = motorEnabled();
  m_state = s;
  if (motorEnabled() && !was_enabled) {
    // Enabling: the servo takes the setpoint as it stands (a jump unless it was preloaded).
    m_demand = m_setpoint;
  } else if (!motorEnabled()) {
    m_demand = m_actual;  // hold where it is
  }
}

void EmulatedDrive::controlword(std::uint16_t cw, FrameOut& out) {
  const bool reset_edge = (cw & 0x80) && !(m_controlword & 0x80);
  m_controlword = cw;
  if (m_state == DriveState::kFault) {
    if (reset_edge) {
      m_following_error = false;
      m_error_register = 0;
      enterState(DriveState::kSwitchOnDisabled);
      emergency(emcy_code::kNoError, out);  // error reset
    }
    return;
  }
  if (cw & 0x80) return;  // fault reset bit outside Fault: no transition
  const bool disable_voltage = (cw & 0x02) == 0;
  const bool quick_stop = (cw & 0x06) == 0x02;
  const bool shutdown = (cw & 0x07) == 0x06;
  const bool switch_on = (cw & 0x0F) == 0x07;
  const bool enable = (cw & 0x0F) == 0x0F;
  switch (m_state) {
    case DriveState::kSwitchOnDisabled:
      if (shutdown) enterState(DriveState::kReadyToSwitchOn);
      break;
    case DriveState::kReadyToSwitchOn:
      if (disable_voltage || quick_stop)
        enterState(DriveState::kSwitchOnDisabled);
      else if (switch_on)
        enterState(DriveState::kSwitchedOn);
      else if (enable)
        enterState(DriveState::kOperationEnabled);
      break;
    case DriveState::kSwitchedOn:
    case DriveState::kOperationEnabled:
      if (disable_voltage || quick_stop)
        enterState(DriveState::kSwitchOnDisabled);
      else if (shutdown)
        enterState(DriveState::kReadyToSwitchOn);
      else if (switch_on)
        enterState(DriveState::kSwitchedOn);
      else if (enable)
        enterState(DriveState::kOperationEnabled);
      break;
    case DriveState::kQuickStopActive:
      if (disable_voltage) enterState(DriveState::kSwitchOnDisabled);
      break;
    default:
      break;
  }
}

void EmulatedDrive::fault(std::uint16_t code, std::uint8_t error_register_bits, FrameOut& out) {
  m_error_register =
      static_cast<std::uint8_t>(m_error_register | kErrGeneric | error_register_bits);
  enterState(DriveState::kFault);  // the motor holds
  emergency(code, out);
}

void EmulatedDrive::emergency(std::uint16_t code, FrameOut& out) {
  Emergency e;
  e.node = m_node;
  e.error_code = code;
  e.error_register = m_error_register;
  m_last_emcy = code;
  out.push_back(encodeEmergency(e));
}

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

std::uint32_t EmulatedDrive::readObject(std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                                        std::uint8_t& size) const {
  // PDO communication and mapping objects.
  if (index >= obj::kRpdoCommunication && index < obj::kRpdoCommunication + 4) {
    const Pdo& p = m_rpdo[index - obj::kRpdoCommunication];
    if (sub == 0) {
      value = 2;
      size = 1;
      return 0;
    }
    if (sub == 1) {
      value = p.cob_id;
      size = 4;
      return 0;
    }
    if (sub == 2) {
      value = p.type;
      size = 1;
      return 0;
    }
    return sdo_abort::kNoSubindex;
  }
  if (index >= obj::kTpdoCommunication && index < obj::kTpdoCommunication + 4) {
    const Pdo& p = m_tpdo[index - obj::kTpdoCommunication];
    if (sub == 0) {
      value = 2;
      size = 1;
      return 0;
    }
    if (sub == 1) {
      value = p.cob_id;
      size = 4;
      return 0;
    }
    if (sub == 2) {
      value = p.type;
      size = 1;
      return 0;
    }
    return sdo_abort::kNoSubindex;
  }
  const bool rmap = index >= obj::kRpdoMapping && index < obj::kRpdoMapping + 4;
  const bool tmap = index >= obj::kTpdoMapping && index < obj::kTpdoMapping + 4;
  if (rmap || tmap) {
    const Pdo& p = rmap ? m_rpdo[index - obj::kRpdoMapping] : m_tpdo[index - obj::kTpdoMapping];
    if (sub == 0) {
      value = p.count;
      size = 1;
      return 0;
    }
    if (sub <= 8) {
      value = p.map[sub - 1];
      size = 4;
      return 0;
    }
    return sdo_abort::kNoSubindex;
  }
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
    case obj::kConsumerHeartbeat:
      value = sub == 0 ? 1 : m_consumer;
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
    case obj::kModesOfOperation:
    case kModesDisplay:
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
      value = sub == 0 ? 2 : sub == 1 ? m_current_cont : m_current_peak;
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
                        index == obj::kPositionActual;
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
      p.cob_id = value & 0x800007FFu;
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
  if (bits != lengthOf(value)) return sdo_abort::kCannotMap;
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
    const std::uint8_t expected = sub == 0 ? 1 : mapping ? 4 : sub == 1 ? 4 : 1;
    if (size_indicated && size != expected) return sdo_abort::kLengthMismatch;
    return writePdoObject(index, sub, value);
  }
  const std::uint8_t object_size = plainObjectSize(index, sub);
  if (object_size == 0)
    return plainObjectSize(index, 0) || plainObjectSize(index, 1) ? sdo_abort::kNoSubindex
                                                                  : sdo_abort::kNoObject;
  if (size_indicated && size != object_size) return sdo_abort::kLengthMismatch;
  switch (index) {
    case obj::kConsumerHeartbeat:
      if (sub == 0) return sdo_abort::kReadOnly;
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
      m_mode = mode;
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
      if (value == 0) return sdo_abort::kValueTooLow;
      (sub == 1 ? m_current_cont : m_current_peak) = static_cast<std::uint16_t>(value);
      return 0;
    default:
      return sdo_abort::kReadOnly;  // 0x1000, 0x1001, 0x1018, 0x6041, 0x6061, 0x6064
  }
}

}  // namespace cdhm::can::emulation
