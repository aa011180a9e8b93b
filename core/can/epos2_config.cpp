#include "core/can/epos2_config.h"

#include <cmath>
#include <initializer_list>

#include "core/can/cob_id.h"
#include "core/can/heartbeat.h"

namespace cdhm::can {

namespace {

// Appends the CiA 301 remapping procedure of one PDO: invalidate, type, clear, entries, count,
// validate.
void mapPdo(std::vector<SdoWrite>& writes, std::uint16_t communication, std::uint16_t mapping,
            std::uint32_t cob_id, std::uint8_t transmission_type,
            std::initializer_list<std::uint32_t> entries) {
  writes.push_back({communication, 1, 4, cob_id | kPdoInvalid});
  writes.push_back({communication, 2, 1, transmission_type});
  writes.push_back({mapping, 0, 1, 0});
  std::uint8_t subindex = 0;
  for (std::uint32_t entry : entries) writes.push_back({mapping, ++subindex, 4, entry});
  writes.push_back({mapping, 0, 1, subindex});
  writes.push_back({communication, 1, 4, cob_id});
}

}  // namespace

std::uint32_t motorRpm(double m_s, double counts_per_m, double counts_per_rev) {
  const double rpm = m_s * counts_per_m / counts_per_rev * 60.0;
  if (!(rpm > 0) || !std::isfinite(rpm)) return 0;
  return rpm >= 4294967295.0 ? 0xFFFFFFFFu : static_cast<std::uint32_t>(std::ceil(rpm - 1e-9));
}

Result<std::vector<SdoWrite>> epos2Configuration(std::uint8_t node, const Epos2Config& config) {
  using namespace epos2_object;
  if (!isValidNodeId(node)) {
    return DecodeError{ErrorKind::kInvalidArgument, "drive node id must be 1..127"};
  }
  if (config.max_following_error_counts == 0) {
    return DecodeError{ErrorKind::kInvalidArgument, "max following error must be positive"};
  }
  if (config.continuous_current_limit_mA == 0) {
    return DecodeError{ErrorKind::kInvalidArgument, "continuous current limit must be positive"};
  }
  if (config.output_current_limit_mA < config.continuous_current_limit_mA) {
    return DecodeError{ErrorKind::kInvalidArgument,
                       "output current limit must not be below the continuous current limit"};
  }
  if (config.min_position_counts >= config.max_position_counts) {
    return DecodeError{ErrorKind::kInvalidArgument,
                       "software position limits: min must be below max"};
  }
  if (config.encoder_pulses == 0 || config.max_profile_velocity_rpm == 0 || config.max_acceleration_rpm_s == 0) {
    return DecodeError{ErrorKind::kInvalidArgument,
                       "encoder pulses, max profile velocity and max acceleration must be positive"};
  }
  const Epos2Config::Homing& h = config.homing;
  if (config.has_homing && (!(h.method == -4 || h.method == -3 || h.method == 17 || h.method == 18) ||
                            h.speed_rpm == 0 || h.zero_speed_rpm == 0 || h.acceleration_rpm_s == 0 ||
                            h.offset_counts < 0 || (h.method < 0 && h.current_threshold_mA == 0))) {
    return DecodeError{ErrorKind::kInvalidArgument,
                       "homing: method -4, -3, 17 or 18, positive speeds and acceleration, an offset >= 0 and "
                       "(current methods) a threshold"};
  }

  std::vector<SdoWrite> writes;
  writes.reserve(40);
  // SYNC consumed on 0x080 (CiA 301's default, written so that a drive set otherwise follows).
  writes.push_back({kSyncCobId, 0, 4, 0x80});

  if (!config.interpolated) {
    // Position Mode: the drive follows 0x2062.
    writes.push_back({kModesOfOperation, 0, 1, static_cast<std::uint8_t>(kEpos2PositionMode)});
    // RPDO1: position setpoint, applied at the next SYNC.
    mapPdo(writes, kRpdoCommunication, kRpdoMapping, cobId(Function::kRpdo1, node),
           kTransmissionSynchronous, {pdoMappingEntry(kPositionSetpoint, 0, 32)});
  } else {
    // Interpolated Position Mode, PVT: RPDO1 carries the whole record into the buffer.
    writes.push_back({kModesOfOperation, 0, 1, static_cast<std::uint8_t>(kEpos2InterpolatedMode)});
    writes.push_back({kInterpolationSubMode, 0, 2, 0xFFFF});
    mapPdo(writes, kRpdoCommunication, kRpdoMapping, cobId(Function::kRpdo1, node),
           kTransmissionAsynchronous, {pdoMappingEntry(kInterpolationRecord, 0, 64)});
  }
  // RPDO2: controlword, applied on receipt (the enable sequence).
  mapPdo(writes, kRpdoCommunication + 1, kRpdoMapping + 1, cobId(Function::kRpdo2, node),
         kTransmissionAsynchronous, {pdoMappingEntry(kControlword, 0, 16)});
  // RPDO3 and RPDO4: off.
  writes.push_back({kRpdoCommunication + 2, 1, 4, cobId(Function::kRpdo3, node) | kPdoInvalid});
  writes.push_back({kRpdoCommunication + 3, 1, 4, cobId(Function::kRpdo4, node) | kPdoInvalid});

  // TPDO1: statusword + position actual + current actual (the cable's force), on every SYNC.
  mapPdo(writes, kTpdoCommunication, kTpdoMapping, kPdoNoRtr | cobId(Function::kTpdo1, node),
         kTransmissionSynchronous,
         {pdoMappingEntry(kStatusword, 0, 16), pdoMappingEntry(kPositionActual, 0, 32),
          pdoMappingEntry(kCurrentActual, 0, 16)});
  // TPDO2..TPDO4: off.
  writes.push_back({kTpdoCommunication + 1, 1, 4, cobId(Function::kTpdo2, node) | kPdoInvalid | kPdoNoRtr});
  writes.push_back({kTpdoCommunication + 2, 1, 4, cobId(Function::kTpdo3, node) | kPdoInvalid | kPdoNoRtr});
  writes.push_back({kTpdoCommunication + 3, 1, 4, cobId(Function::kTpdo4, node) | kPdoInvalid | kPdoNoRtr});

  // Limits: following error, currents, software position limits.
  writes.push_back({kMaxFollowingError, 0, 4, config.max_following_error_counts});
  writes.push_back({kMotorData, 1, 2, config.continuous_current_limit_mA});
  writes.push_back({kMotorData, 2, 2, config.output_current_limit_mA});
  writes.push_back(
      {kSoftwarePositionLimit, 1, 4, static_cast<std::uint32_t>(config.min_position_counts)});
  writes.push_back(
      {kSoftwarePositionLimit, 2, 4, static_cast<std::uint32_t>(config.max_position_counts)});

  // A lost heartbeat faults the drive (0x6007 = 1), whatever it was set to: the master recovers
  // from Fault by a fault reset; a drive left in Quick Stop Active would need another way out.
  writes.push_back({kAbortConnectionOption, 0, 2, kAbortOptionFault});
  // Heartbeats: the drive produces one every 100 ms and faults 100 ms after the console's stops.
  writes.push_back({kProducerHeartbeat, 0, 2, kDriveHeartbeatPeriodMs});
  writes.push_back(
      {kConsumerHeartbeat, 1, 4,
       (static_cast<std::uint32_t>(kConsoleNodeId) << 16) | kConsoleHeartbeatTimeoutMs});
  // The drive's own limits, in its units (rpm of the motor).
  writes.push_back({kEncoderPulses, 1, 4, config.encoder_pulses});
  writes.push_back({kMaxProfileVelocity, 0, 4, config.max_profile_velocity_rpm});
  writes.push_back({kMaxAcceleration, 0, 4, config.max_acceleration_rpm_s});
  if (config.has_homing) {
    writes.push_back({kHomingMethod, 0, 1, static_cast<std::uint8_t>(h.method)});
    writes.push_back({kHomingSpeeds, 1, 4, h.speed_rpm});
    writes.push_back({kHomingSpeeds, 2, 4, h.zero_speed_rpm});
    writes.push_back({kHomingAcceleration, 0, 4, h.acceleration_rpm_s});
    writes.push_back({kHomeOffset, 0, 4, static_cast<std::uint32_t>(h.offset_counts)});
    writes.push_back({kHomePosition, 0, 4, static_cast<std::uint32_t>(h.home_position_counts)});
    if (h.method < 0) writes.push_back({kHomingCurrentThreshold, 0, 2, h.current_threshold_mA});
  }
  return writes;
}

std::vector<SdoWrite> finalObjectValues(const std::vector<SdoWrite>& writes) {
  std::vector<SdoWrite> objects;
  for (const SdoWrite& write : writes) {
    bool seen = false;
    for (SdoWrite& object : objects) {
      if (object.index == write.index && object.subindex == write.subindex) {
        object = write;
        seen = true;
        break;
      }
    }
    if (!seen) objects.push_back(write);
  }
  return objects;
}

}  // namespace cdhm::can
