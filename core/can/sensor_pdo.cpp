#include "core/can/sensor_pdo.h"

#include <string_view>

#include "core/can/byte_order.h"
#include "core/can/cob_id.h"
#include "core/can/frame_check.h"

namespace cdhm::can {

namespace {
constexpr std::uint8_t kSensorLength = 8;
}  // namespace

Frame encodeSensorCounts(std::uint8_t node,
                         const std::array<std::uint16_t, kSensorChannels>& counts) {
  Frame frame;
  frame.id = cobId(Function::kTpdo1, node);
  frame.dlc = kSensorLength;
  for (std::size_t channel = 0; channel < kSensorChannels; ++channel) {
    writeLittleEndian(frame.data, 2 * channel, 2, counts[channel]);
  }
  return frame;
}

Result<SensorCounts> decodeSensorCounts(const Frame& frame) {
  const Result<std::uint8_t> node = detail::checkNodeFrame(
      frame, Function::kTpdo1, kSensorLength, "not a TPDO1 COB-ID (0x181..0x1FF)",
      "sensor board TPDO1 must have 8 data bytes");
  if (!node.ok()) return node.error();

  static constexpr std::string_view kTooLarge[kSensorChannels] = {
      "ADC count of channel 1 exceeds 4095 (12-bit)",
      "ADC count of channel 2 exceeds 4095 (12-bit)",
      "ADC count of channel 3 exceeds 4095 (12-bit)",
      "ADC count of channel 4 exceeds 4095 (12-bit)"};
  SensorCounts sensor;
  sensor.node = *node;
  for (std::size_t channel = 0; channel < kSensorChannels; ++channel) {
    sensor.counts[channel] = readU16(frame.data, 2 * channel);
    if (sensor.counts[channel] > kMaxAdcCount) {
      return DecodeError{ErrorKind::kOutOfRange, kTooLarge[channel]};
    }
  }
  return sensor;
}

}  // namespace cdhm::can
