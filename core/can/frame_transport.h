#pragma once
// The console's side of its CAN interfaces, as the control thread sees them: queue frames, put them
// on the wire, take received frames with a bounded wait, poll bus events, read counters. Plain C++:
// QtCanTransport (can_transport.h) implements it on QCanBusDevice in an I/O thread of its own;
// emulation::LoopbackTransport on nodes emulated in the same process (tests).

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "core/can/frame.h"
#include "core/can/heartbeat.h"

namespace cdhm::can {

/// The clock of every timestamp of the transport: steady, in microseconds.
using SteadyClock = std::chrono::steady_clock;
inline std::int64_t steadyMicros(SteadyClock::time_point t) {
  return std::chrono::duration_cast<std::chrono::microseconds>(t.time_since_epoch()).count();
}

/// A received classic data frame, with the interface it came from.
struct ReceivedFrame {
  int bus = 0;  ///< interface index
  Frame frame;
  std::int64_t t_us = 0;  ///< steady clock when the I/O side took it from the device
};

/// Something that happened to an interface, apart from frames.
struct BusEvent {
  enum class Kind : std::uint8_t {
    kDisconnected,  ///< the interface went away (cable, driver, the virtual bus's host process)
    kBusOff,        ///< the controller is bus-off: nothing goes out any more
    kErrorPassive,  ///< error frames: the controller counts errors (warning / passive)
    kWriteError,    ///< a frame could not be written (a full transmit queue: txqueuelen)
    kReadError,     ///< the device reported a read error
    kTxOverflow,    ///< the console's own transmit queue was full: a frame was dropped
    kRxOverflow,    ///< the console's receive queue was full: a frame was dropped
    kOther,
  };
  Kind kind = Kind::kOther;
  int bus = 0;
  std::array<char, 160> text{};  ///< what the device said, in words
};

/// What a traffic log (FrameTransport::startTrafficLog) wrote: its lines, and the frames the
/// interfaces counted while it was attached (taken by the thread that logs and counts them, so
/// lines == tx_frames + rx_frames unless the file failed).
struct TrafficLogTotals {
  std::uint64_t lines = 0;
  std::uint64_t tx_frames = 0, rx_frames = 0;  ///< summed over the interfaces
  bool failed = false;                         ///< a write or flush of the file failed
};

/// Per-interface counters since open. Every frame written is a line in the CAN log, and so is
/// every frame received: log lines = Σ (tx_frames + rx_frames).
struct BusCounters {
  std::uint64_t tx_frames = 0;     ///< frames handed to the device successfully
  std::uint64_t rx_frames = 0;     ///< classic standard data frames received
  std::uint64_t tx_errors = 0;     ///< writes the device refused or reported failed
  std::uint64_t tx_overflows = 0;  ///< frames dropped because the transmit queue was full
  std::uint64_t rx_overflows = 0;  ///< frames dropped because the receive queue was full
  std::uint64_t rx_other = 0;      ///< error, remote, extended or CAN FD frames (not data for us)
  std::uint64_t error_frames = 0;  ///< error frames among rx_other
};

class FrameTransport {
 public:
  virtual ~FrameTransport() = default;

  /// Opens every interface (with a timeout). False with a message that says what to do.
  /// Not real-time.
  virtual bool open(std::string& error) = 0;
  virtual void close() = 0;
  virtual int busCount() const = 0;
  /// The name of interface `bus` as the logs write it ("can0").
  virtual std::string busName(int bus) const = 0;

  /// Queues `frame` for interface `bus`; false (and counted) when the queue is full.
  /// Control thread only. @note real-time safe: no allocation, no blocking.
  virtual bool send(int bus, const Frame& frame) = 0;
  /// Puts every queued frame on the wire, in order. @note real-time safe.
  virtual void flush() = 0;
  /// The next received frame, waiting until `deadline` at most; false when none came.
  /// Control thread only. @note real-time safe: a bounded wait, no allocation.
  virtual bool receive(ReceivedFrame& out, SteadyClock::time_point deadline) = 0;
  /// The next bus event, if any. @note real-time safe.
  virtual bool pollEvent(BusEvent& out) = 0;
  /// Counters of interface `bus`; any thread.
  virtual BusCounters counters(int bus) const = 0;

  /// Produces the heartbeat `700+node#state` on every interface every `period_s` (0 stops it),
  /// independently of the control thread, so that it stops exactly when the process does.
  virtual void setHeartbeat(std::uint8_t node, NmtState state, double period_s) = 0;

  /// Any thread but the control thread's, while open: from now on every frame in and out is also
  /// written to the candump log `path` (beside any log the transport keeps anyway), e.g. a
  /// recording's can.log; flushed at least every 100 ms. The control thread is never involved.
  /// False with the reason (the default: this transport keeps no traffic log).
  virtual bool startTrafficLog(const std::string& path, std::string& error) {
    error = path + ": this CAN transport cannot log its traffic";
    return false;
  }
  /// Detaches, flushes and closes the traffic log; what it wrote (also after close()).
  virtual TrafficLogTotals stopTrafficLog() { return {}; }
  /// Whether writing the traffic log has failed (a full disk); any thread.
  virtual bool trafficLogFailed() const { return false; }

  /// Steady clock (µs) at which the last frame of the latest flush went to the device, and how
  /// many flushes were written so far: the latency benchmark's "setpoint on the bus".
  virtual std::int64_t lastFlushWrittenUs(std::uint64_t* flushes = nullptr) const = 0;
};

}  // namespace cdhm::can
