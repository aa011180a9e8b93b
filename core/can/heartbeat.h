#pragma once
// NMT error control: heartbeat `700+n#ss` (boot-up is the heartbeat with state 0x00).

#include <cstdint>
#include <string_view>

#include "core/can/frame.h"
#include "core/can/result.h"

namespace cdhm::can {

/// The console's own node id: it produces heartbeat `77F#05`, and drives consume it (0x1016).
inline constexpr std::uint8_t kConsoleNodeId = 0x7F;

/// NMT states reported in a heartbeat.
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,  ///< sent once after (re)boot; mid-run it means the node lost its setup
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

/// A decoded heartbeat of node 1..127.
struct Heartbeat {
  std::uint8_t node = 0;
  NmtState state = NmtState::kBootUp;

  bool operator==(const Heartbeat&) const = default;
};

/// `700+n#ss`. Precondition: node 1..127 (masked to 7 bits).
Frame encodeHeartbeat(std::uint8_t node, NmtState state);

/// Decodes a heartbeat: id 0x701..0x77F, DLC 1, one of the four states (bit 7, the node-guarding
/// toggle bit, is never set in a heartbeat and is refused).
Result<Heartbeat> decodeHeartbeat(const Frame& frame);

/// A short English name, e.g. "operational"; "unknown" for other values.
std::string_view nmtStateName(NmtState state);

}  // namespace cdhm::can
