#include "core/can/emulation/emulated_drive.h"

#include <algorithm>
#include <cstdlib>
#include <initializer_list>

#include "core/can/byte_order.h"
#include "core/can/cob_id.h"
#include "core/can/emcy.h"
#include "core/can/epos2_config.h"
#include "core/can/nmt.h"
#include "core/can/sdo.h"
#include "core/can/sdo_abort.h"

// The drive's states, NMT, SYNC and PDOs; its object dictionary (SDO) is in
// emulated_drive_objects.cpp.

namespace cdhm::can::emulation {
namespace {

namespace obj = epos2_object;
// Error register bits (0x1001).
constexpr std::uint8_t kErrGeneric = 0x01, kErrCurrent = 0x02, kErrCommunication = 0x10,
                       kErrDeviceProfile = 0x20;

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
  // The defaults of maxon's EDS for the EPOS2 (70/10, firmware 0x2122): RPDO1..4 valid with the
  // controlword first (so a stray frame on any of them commands the drive until the console
  // invalidates it), TPDO1 valid with bit 30 set (no RTR), TPDO2..4 invalid; every one
  // asynchronous (type 255), TPDO inhibit time 1 ms.
  m_rpdo[0] = pdo(0x200 + n, {pdoMappingEntry(obj::kControlword, 0, 16)});
  m_rpdo[1] = pdo(0x300 + n, {pdoMappingEntry(obj::kControlword, 0, 16),
                              pdoMappingEntry(obj::kModesOfOperation, 0, 8)});
  m_rpdo[2] = pdo(0x400 + n, {pdoMappingEntry(obj::kControlword, 0, 16),
                              pdoMappingEntry(obj::kTargetPosition, 0, 32)});
  m_rpdo[3] = pdo(0x500 + n, {pdoMappingEntry(obj::kControlword, 0, 16),
                              pdoMappingEntry(obj::kTargetVelocity, 0, 32)});
  m_tpdo[0] = pdo(kPdoNoRtr | (0x180 + n), {pdoMappingEntry(obj::kStatusword, 0, 16)});
  m_tpdo[1] = pdo(kPdoInvalid | kPdoNoRtr | (0x280 + n), {pdoMappingEntry(obj::kStatusword, 0, 16),
                                                          pdoMappingEntry(obj::kModesDisplay, 0, 8)});
  m_tpdo[2] = pdo(kPdoInvalid | kPdoNoRtr | (0x380 + n), {pdoMappingEntry(obj::kStatusword, 0, 16),
                                                          pdoMappingEntry(obj::kPositionActual, 0, 32)});
  m_tpdo[3] = pdo(kPdoInvalid | kPdoNoRtr | (0x480 + n), {pdoMappingEntry(obj::kStatusword, 0, 16),
                                                          pdoMappingEntry(obj::kVelocityActual, 0, 32)});
  for (Pdo& t : m_tpdo) t.inhibit_100us = 10;
  m_sync_cob_id = 0x80;
  m_consumer2 = 0;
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
  m_motor_data_more = kMotorDataMoreDefaults;
  m_current_peak = 2000;
  m_abort_option = kDefaultAbortOption;
  m_pending = DriveState::kUnknown;
  m_target_position = m_target_velocity = 0;
  m_max_profile_velocity = 25000;
  m_max_acceleration = 0xFFFFFFFF;
  m_error_register = 0;
  m_following_error = false;
  m_last_emcy = 0;
  m_demand = m_actual;
}

void EmulatedDrive::powerOn(std::int64_t now_us, FrameOut& out) {
  m_powered = true;
  // An incremental encoder counts from 0 wherever the motor is; nothing is referenced to home.
  if (m_incremental) m_offset = -static_cast<std::int64_t>(m_motor);
  setActualPosition(m_motor);
  m_homed = false;
  m_homing = Homing{};
  m_ipm = Ipm{};
  m_encoder_pulses = 500;
  resetApplication();
  resetCommunication();
  m_nmt = NmtState::kPreOperational;
  m_next_heartbeat_us = now_us;
  out.push_back(encodeHeartbeat(m_node, NmtState::kBootUp));
}

void EmulatedDrive::powerOff() {
  m_powered = false;
  m_state = DriveState::kSwitchOnDisabled;
  m_pending = DriveState::kUnknown;
  m_demand = m_actual;
}

bool EmulatedDrive::motorEnabled() const {
  return m_powered && m_state == DriveState::kOperationEnabled &&
         (m_mode == kEpos2PositionMode || m_mode == kEpos2HomingMode || m_mode == kEpos2InterpolatedMode);
}

std::int16_t EmulatedDrive::currentActual() const {
  // Held against a stop, the position loop saturates the current at the output limit; otherwise
  // the motor draws what its load needs (the plant's figure), within that limit.
  if (!motorEnabled()) return 0;
  const int peak = std::min<int>(m_current_peak, 32767);
  return static_cast<std::int16_t>(m_blocked ? peak : std::clamp<int>(m_load_current, -peak, peak));
}

std::uint16_t EmulatedDrive::statusword() const {
  std::uint16_t sw = 0;
  if (m_state == DriveState::kSwitchedOn && m_pending == DriveState::kOperationEnabled) {
    // On the way to Operation Enabled: the EPOS2's Refresh (power stage), then Measure Init
    // (current offset); both read as Switched On under the CiA 402 mask 0x6F.
    const bool refresh = m_pending_syncs * 2 > m_pending_total;
    sw = refresh ? epos2_status::kRefresh : epos2_status::kMeasureInit;
    if (m_nmt == NmtState::kOperational) sw |= statusword::kRemote;
    return sw;
  }
  // The EPOS2's values (EPOS Firmware Specification, "Device Control"; bit 8: offset current
  // measured, set from Not Ready to Switch On on).
  switch (m_state) {
    case DriveState::kNotReadyToSwitchOn:
      sw = 0x0100;
      break;
    case DriveState::kSwitchOnDisabled:
      sw = 0x0140;
      break;
    case DriveState::kReadyToSwitchOn:
      sw = 0x0121;
      break;
    case DriveState::kSwitchedOn:
      sw = 0x0123;
      break;
    case DriveState::kOperationEnabled:
      sw = 0x0137;
      break;
    case DriveState::kQuickStopActive:
      sw = 0x0117;
      break;
    case DriveState::kFaultReactionActive:
      sw = 0x010F;
      break;
    case DriveState::kFault:
    case DriveState::kUnknown:
      sw = 0x0108;
      break;
  }
  if (m_nmt == NmtState::kOperational) sw |= statusword::kRemote;
  if (m_following_error) sw |= statusword::kFollowingError;
  if (m_homed) sw |= 0x8000;  // referenced to home
  if (m_mode == kEpos2HomingMode) {
    using P = Homing::Phase;
    const P p = m_homing.phase;
    if (p == P::kIdle || p == P::kDone || p == P::kError) sw |= homing::kTargetReached;
    if (p == P::kDone) sw |= homing::kAttained;
    if (p == P::kError) sw |= homing::kError;
    return sw;
  }
  if (m_mode == kEpos2InterpolatedMode) {
    sw |= m_ipm.active ? ipm::kActive : statusword::kTargetReached;
    return sw;
  }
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
    // What 0x6007 says: the EMCY always, then fault, disable voltage or quick stop.
    if (m_abort_option == 1) {
      fault(emcy_code::kHeartbeatLost, kErrCommunication, out);
      return;
    }
    m_error_register = static_cast<std::uint8_t>(m_error_register | kErrGeneric | kErrCommunication);
    emergency(emcy_code::kHeartbeatLost, out);
    const bool powered_stage = m_state == DriveState::kOperationEnabled || m_state == DriveState::kSwitchedOn ||
                               m_state == DriveState::kReadyToSwitchOn;
    if (m_abort_option == 2 || (m_abort_option == 3 && powered_stage)) {
      m_pending = DriveState::kUnknown;
      enterState(m_abort_option == 2 ? DriveState::kSwitchOnDisabled : DriveState::kQuickStopActive);
    }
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
  const std::optional<NmtCommand> command = nmtCommandFor(frame, m_node);
  if (!command) return;
  if (const std::optional<NmtState> state = nmtStateAfter(*command)) {
    m_nmt = *state;
    return;
  }
  if (*command == NmtCommand::kResetNode) {
    powerOn(now_us, out);
    return;
  }
  resetCommunication();
  m_nmt = NmtState::kPreOperational;
  m_next_heartbeat_us = now_us;
  out.push_back(encodeHeartbeat(m_node, NmtState::kBootUp));
}

void EmulatedDrive::handleSync(FrameOut& out) {
  // 0. Homing moves the demand by one SYNC period: the plant's clock (node_set.h) advances by
  // the period at each SYNC, whatever the wall time between them.
  if (motorEnabled() && m_mode == kEpos2HomingMode) homingStep(m_sync_period_s);
  if (motorEnabled() && m_mode == kEpos2InterpolatedMode && m_ipm.active) interpolationStep(m_sync_period_s, out);
  // 1. The servo's state at the SYNC: the following error check.
  if (motorEnabled() && std::abs(static_cast<long long>(m_demand) - m_actual) >
                            static_cast<long long>(m_max_following)) {
    m_following_error = true;
    fault(emcy_code::kFollowingError, kErrDeviceProfile, out);
  }
  // 2. A pending transition takes effect at its SYNC.
  advanceTransition(out);
  // 3. Synchronous TPDOs sample the state at the SYNC.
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
  // 4. Synchronous RPDOs received since the last SYNC take effect now.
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
    const std::size_t bytes = mappedLength(pdo.map[k]) / 8;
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
  for (std::uint8_t k = 0; k < pdo.count; ++k) bits += mappedLength(pdo.map[k]);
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
  if (pdo.count == 1 && (pdo.map[0] >> 16) == obj::kInterpolationRecord) {  // 64 bits: the whole frame
    pushPvt(frame.data, out);
    return;
  }
  std::size_t offset = 0;
  for (std::uint8_t k = 0; k < pdo.count; ++k) {
    const std::size_t bytes = mappedLength(pdo.map[k]) / 8;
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
      setMode(static_cast<std::int8_t>(value & 0xFF), out);
      break;
    case obj::kTargetPosition:  // the profile modes' targets: stored, no motion in Position Mode
      m_target_position = static_cast<std::int32_t>(value);
      break;
    case obj::kTargetVelocity:
      m_target_velocity = static_cast<std::int32_t>(value);
      break;
    default:
      break;
  }
}

void EmulatedDrive::setSetpoint(std::int32_t counts, FrameOut& out) {
  m_setpoint = counts;
  if (!motorEnabled() || m_mode != kEpos2PositionMode) return;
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
    // Enabling: the servo takes the setpoint as it stands (a jump unless it was preloaded); in
    // Homing Mode it holds until homing starts.
    m_demand = m_mode == kEpos2PositionMode ? m_setpoint : m_actual;
  } else if (!motorEnabled()) {
    m_demand = m_actual;  // hold where it is
    stopInterpolation();
  }
}

void EmulatedDrive::setMode(std::int8_t mode, FrameOut& out) {
  if (mode == m_mode) return;
  const bool enabled = m_powered && m_state == DriveState::kOperationEnabled;
  m_mode = mode;
  m_homing.phase = Homing::Phase::kIdle;
  stopInterpolation();
  if (!enabled) return;
  if (mode == kEpos2PositionMode) {
    // Position Mode from here on: the servo takes the setpoint as it stands (a jump unless the
    // master preloaded it), and the software limits are checked again.
    m_demand = m_setpoint;
    if (m_setpoint < m_limit_min || m_setpoint > m_limit_max) fault(emcy_code::kSoftwarePositionLimit, kErrDeviceProfile, out);
  } else {
    m_demand = m_actual;  // another mode: hold until it says otherwise
  }
}

void EmulatedDrive::beginTransition(DriveState target) {
  if (m_pending == target) return;  // asked again while under way: it goes on
  if (m_transition_syncs == 0) {
    m_pending = target;
    m_pending_syncs = 0;
    return;
  }
  m_pending = target;
  m_pending_syncs = m_pending_total = m_transition_syncs;
}

void EmulatedDrive::advanceTransition(FrameOut& out) {
  if (m_pending == DriveState::kUnknown || --m_pending_syncs > 0) return;
  const DriveState target = m_pending;
  m_pending = DriveState::kUnknown;
  if (m_state == DriveState::kFault) {  // the fault reset
    m_following_error = false;
    m_error_register = 0;
    enterState(DriveState::kSwitchOnDisabled);
    emergency(emcy_code::kNoError, out);  // error reset
    return;
  }
  if (target == DriveState::kOperationEnabled && m_mode != kEpos2HomingMode &&
      (m_actual < m_limit_min || m_actual > m_limit_max)) {
    fault(emcy_code::kSoftwarePositionLimit, kErrDeviceProfile, out);  // enabled outside its limits
    return;
  }
  enterState(target);
}

void EmulatedDrive::controlword(std::uint16_t cw, FrameOut& out) {
  const bool reset_edge = (cw & 0x80) && !(m_controlword & 0x80);
  const bool bit4_edge = (cw & 0x10) && !(m_controlword & 0x10);
  m_controlword = cw;
  if (m_mode == kEpos2InterpolatedMode && m_state == DriveState::kOperationEnabled && (cw & 0x0F) == 0x0F) {
    // Interpolation: bit 4 set enables it (the buffer's points from the actual position on),
    // cleared or halt (bit 8) stops it where it is.
    if ((cw & 0x100) || !(cw & 0x10))
      stopInterpolation();
    else if (bit4_edge)
      startInterpolation(out);
  }
  if (m_mode == kEpos2HomingMode && m_state == DriveState::kOperationEnabled && (cw & 0x0F) == 0x0F) {
    // Homing: bit 4's rising edge starts it, bit 8 (halt) or bit 4 cleared stops it where it is.
    if ((cw & 0x100) || !(cw & 0x10)) {
      if (m_homing.phase != Homing::Phase::kDone && m_homing.phase != Homing::Phase::kError) {
        m_homing.phase = Homing::Phase::kIdle;
        m_demand = m_actual;
      }
    } else if (bit4_edge) {
      startHoming();
    }
  }
  if (m_state == DriveState::kFault) {
    if (reset_edge) {
      beginTransition(DriveState::kSwitchOnDisabled);
      if (m_transition_syncs == 0) advanceTransition(out);
    }
    return;
  }
  if (cw & 0x80) return;  // fault reset bit outside Fault: no transition
  const bool disable_voltage = (cw & 0x02) == 0;
  const bool quick_stop = (cw & 0x06) == 0x02;
  const bool shutdown = (cw & 0x07) == 0x06;
  const bool switch_on = (cw & 0x0F) == 0x07;
  const bool enable = (cw & 0x0F) == 0x0F;
  // Disabling is immediate and ends any transition under way; enabling takes its SYNCs.
  auto now = [&](DriveState s) {
    m_pending = DriveState::kUnknown;
    enterState(s);
  };
  auto toward = [&](DriveState s) {
    beginTransition(s);
    if (m_transition_syncs == 0) advanceTransition(out);
  };
  switch (m_state) {
    case DriveState::kSwitchOnDisabled:
      if (shutdown) toward(DriveState::kReadyToSwitchOn);
      break;
    case DriveState::kReadyToSwitchOn:
      if (disable_voltage || quick_stop)
        now(DriveState::kSwitchOnDisabled);
      else if (switch_on)
        toward(DriveState::kSwitchedOn);
      else if (enable)
        toward(DriveState::kOperationEnabled);
      break;
    case DriveState::kSwitchedOn:
      if (disable_voltage || quick_stop)
        now(DriveState::kSwitchOnDisabled);
      else if (shutdown)
        now(DriveState::kReadyToSwitchOn);
      else if (enable)
        toward(DriveState::kOperationEnabled);
      break;
    case DriveState::kOperationEnabled:
      if (disable_voltage)
        now(DriveState::kSwitchOnDisabled);
      else if (quick_stop)
        now(DriveState::kQuickStopActive);
      else if (shutdown)
        now(DriveState::kReadyToSwitchOn);
      else if (switch_on)
        now(DriveState::kSwitchedOn);
      break;
    case DriveState::kQuickStopActive:
      if (disable_voltage) now(DriveState::kSwitchOnDisabled);
      break;
    default:
      break;
  }
}

void EmulatedDrive::fault(std::uint16_t code, std::uint8_t error_register_bits, FrameOut& out) {
  m_error_register =
      static_cast<std::uint8_t>(m_error_register | kErrGeneric | error_register_bits);
  m_pending = DriveState::kUnknown;  // a transition under way ends here
  enterState(DriveState::kFault);     // the motor holds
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

}  // namespace cdhm::can::emulation
