#include "core/can/heartbeat.h"

#include "core/can/cob_id.h"
#include "core/can/frame_check.h"

namespace cdhm::can {

Frame encodeHeartbeat(std::uint8_t node, NmtState state) {
  return makeFrame(cobId(Function::kHeartbeat, node), {static_cast<std::uint8_t>(state)});
}

Result<Heartbeat> decodeHeartbeat(const Frame& frame) {
  const Result<std::uint8_t> node = detail::checkNodeFrame(frame, Function::kHeartbeat, 1,
                                                           "not a heartbeat COB-ID (0x701..0x77F)",
                                                           "heartbeat frame must have 1 data byte");
  if (!node.ok()) return node.error();
  const auto state = static_cast<NmtState>(frame.data[0]);
  switch (state) {
    case NmtState::kBootUp:
    case NmtState::kStopped:
    case NmtState::kOperational:
    case NmtState::kPreOperational:
      return Heartbeat{*node, state};
  }
  return DecodeError{ErrorKind::kBadCommand, "unknown NMT state in heartbeat"};
}

std::string_view nmtStateName(NmtState state) {
  switch (state) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
  }
  return "unknown";
}

}  // namespace cdhm::can
