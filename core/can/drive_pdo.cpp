#include "core/can/drive_pdo.h"

#include "core/can/byte_order.h"
#include "core/can/cob_id.h"
#include "core/can/frame_check.h"

namespace cdhm::can {

namespace {
constexpr std::uint8_t kSetpointLength = 4;
constexpr std::uint8_t kFeedbackLength = 6, kFeedbackWithCurrentLength = 8;
constexpr std::uint8_t kControlwordLength = 2;
constexpr std::uint8_t kPvtLength = 8;
constexpr std::int32_t kVelocityMax = (1 << 23) - 1;
}  // namespace

Frame encodePvtRecord(std::uint8_t node, std::int32_t position_counts, std::int32_t velocity_rpm,
                      std::uint8_t time_ms) {
  Frame frame;
  frame.id = cobId(Function::kRpdo1, node);
  frame.dlc = kPvtLength;
  writeLittleEndian(frame.data, 0, 4, static_cast<std::uint32_t>(position_counts));
  const std::int32_t v = velocity_rpm > kVelocityMax ? kVelocityMax : velocity_rpm < -kVelocityMax - 1 ? -kVelocityMax - 1 : velocity_rpm;
  writeLittleEndian(frame.data, 4, 3, static_cast<std::uint32_t>(v) & 0xFFFFFFu);
  frame.data[7] = time_ms;
  return frame;
}

PvtRecord pvtRecordOf(const std::array<std::uint8_t, 8>& data) {
  PvtRecord r;
  r.position_counts = readI32(data, 0);
  std::uint32_t v = readLittleEndian(data, 4, 3);
  if (v & 0x800000u) v |= 0xFF000000u;  // sign of the 24 bits
  r.velocity_rpm = static_cast<std::int32_t>(v);
  r.time_ms = data[7];
  return r;
}

Result<PvtRecord> decodePvtRecord(const Frame& frame) {
  const Result<std::uint8_t> node = detail::checkNodeFrame(
      frame, Function::kRpdo1, kPvtLength, "not an RPDO1 COB-ID (0x201..0x27F)",
      "PVT record RPDO1 must have 8 data bytes");
  if (!node.ok()) return node.error();
  PvtRecord r = pvtRecordOf(frame.data);
  r.node = *node;
  return r;
}

Frame encodePositionSetpoint(std::uint8_t node, std::int32_t position_counts) {
  Frame frame;
  frame.id = cobId(Function::kRpdo1, node);
  frame.dlc = kSetpointLength;
  writeLittleEndian(frame.data, 0, 4, static_cast<std::uint32_t>(position_counts));
  return frame;
}

Result<PositionSetpoint> decodePositionSetpoint(const Frame& frame) {
  const Result<std::uint8_t> node = detail::checkNodeFrame(
      frame, Function::kRpdo1, kSetpointLength, "not an RPDO1 COB-ID (0x201..0x27F)",
      "position setpoint RPDO1 must have 4 data bytes");
  if (!node.ok()) return node.error();
  return PositionSetpoint{*node, readI32(frame.data, 0)};
}

Frame encodeDriveFeedback(std::uint8_t node, std::uint16_t statusword, std::int32_t position_counts) {
  Frame frame;
  frame.id = cobId(Function::kTpdo1, node);
  frame.dlc = kFeedbackLength;
  writeLittleEndian(frame.data, 0, 2, statusword);
  writeLittleEndian(frame.data, 2, 4, static_cast<std::uint32_t>(position_counts));
  return frame;
}

Frame encodeDriveFeedbackWithCurrent(std::uint8_t node, std::uint16_t statusword, std::int32_t position_counts,
                                     std::int16_t current_mA) {
  Frame frame = encodeDriveFeedback(node, statusword, position_counts);
  frame.dlc = kFeedbackWithCurrentLength;
  writeLittleEndian(frame.data, 6, 2, static_cast<std::uint16_t>(current_mA));
  return frame;
}

Result<DriveFeedback> decodeDriveFeedback(const Frame& frame) {
  // Either length: checked against 6, then (a wrong length) against 8.
  Result<std::uint8_t> node = detail::checkNodeFrame(frame, Function::kTpdo1, kFeedbackLength,
                                                     "not a TPDO1 COB-ID (0x181..0x1FF)",
                                                     "drive feedback TPDO1 must have 6 or 8 data bytes");
  const bool with_current = !node.ok() && node.error().kind == ErrorKind::kWrongLength &&
                            frame.dlc == kFeedbackWithCurrentLength;
  if (with_current) node = classifyCobId(frame.id)->node;  // checkNodeFrame passed all but the length
  if (!node.ok()) return node.error();
  DriveFeedback fb{*node, readU16(frame.data, 0), readI32(frame.data, 2)};
  if (with_current) {
    fb.current_mA = static_cast<std::int16_t>(readU16(frame.data, 6));
    fb.has_current = true;
  }
  return fb;
}

Frame encodeControlword(std::uint8_t node, std::uint16_t controlword) {
  Frame frame;
  frame.id = cobId(Function::kRpdo2, node);
  frame.dlc = kControlwordLength;
  writeLittleEndian(frame.data, 0, 2, controlword);
  return frame;
}

Result<ControlwordCommand> decodeControlword(const Frame& frame) {
  const Result<std::uint8_t> node = detail::checkNodeFrame(
      frame, Function::kRpdo2, kControlwordLength, "not an RPDO2 COB-ID (0x301..0x37F)",
      "controlword RPDO2 must have 2 data bytes");
  if (!node.ok()) return node.error();
  return ControlwordCommand{*node, readU16(frame.data, 0)};
}

}  // namespace cdhm::can
