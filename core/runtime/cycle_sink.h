#pragma once
// What the control loop hands each cycle's record to beyond the snapshot (architecture.md: the
// loop hands each cycle's record to sinks that it does not know by name). A recording
// (core/record's Recorder) is one; the loop knows only this.

#include <cstdint>
#include <span>

#include "core/runtime/cycle_record.h"

namespace cdhm::runtime {

class CycleSink {
 public:
  virtual ~CycleSink() = default;
  /// Control thread: one cycle's record. False when the sink dropped it (a full queue: counted
  /// by the sink). @note real-time safe: no allocation, no blocking.
  virtual bool push(const CycleRecord& record) = 0;
  /// Control thread, once, on the first cycle after the sink is attached, before that cycle's
  /// push: the controller's state after cycle `cycle` (CableController::saveState), what a replay
  /// starts from. @note real-time safe.
  virtual void setControllerState(std::uint64_t cycle, std::span<const double> state) = 0;
};

}  // namespace cdhm::runtime
