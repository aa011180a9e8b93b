#include "core/can/frame.h"

namespace cdhm::can {

std::optional<DecodeError> checkFrame(const Frame& frame) {
  if (frame.id > kMaxStandardId) {
    return DecodeError{ErrorKind::kInvalidFrame,
                       "identifier above 0x7FF (only 11-bit ids are used)"};
  }
  if (frame.dlc > kMaxDataLength) {
    return DecodeError{ErrorKind::kInvalidFrame, "DLC above 8 (classic CAN frames only)"};
  }
  return std::nullopt;
}

Frame makeFrame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  Frame frame;
  frame.id = id;
  for (std::uint8_t byte : bytes) {
    if (frame.dlc == kMaxDataLength) break;
    frame.data[frame.dlc++] = byte;
  }
  return frame;
}

}  // namespace cdhm::can
