#pragma once
// Internal to the codec: the checks every per-node decoder starts with.

#include <cstdint>
#include <string_view>

#include "core/can/cob_id.h"
#include "core/can/frame.h"
#include "core/can/result.h"

namespace cdhm::can::detail {

/// Checks that `frame` is valid, belongs to `function` and has exactly `dlc` bytes; returns its
/// node id. `wrong_function` and `wrong_length` are the reasons given for those two failures.
inline Result<std::uint8_t> checkNodeFrame(const Frame& frame, Function function, std::uint8_t dlc,
                                           std::string_view wrong_function,
                                           std::string_view wrong_length) {
  if (const auto invalid = checkFrame(frame)) return *invalid;
  const Result<CobId> cob = classifyCobId(frame.id);
  if (!cob.ok()) return cob.error();
  if (cob->function != function) return DecodeError{ErrorKind::kWrongCobId, wrong_function};
  if (frame.dlc != dlc) return DecodeError{ErrorKind::kWrongLength, wrong_length};
  return cob->node;
}

}  // namespace cdhm::can::detail
