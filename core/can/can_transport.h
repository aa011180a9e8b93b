#pragma once
// The console's CAN transport on QtSerialBus (architecture.md, "Threads"): the devices live in an
// I/O thread of their own (QCanBusDevice needs an event loop, and virtualcan wants all devices of a
// process created from one thread); the control thread talks to it through bounded lock-free
// queues. Frames queued by send() go out together when flush() wakes the I/O thread (one eventfd
// write); received frames wait in a ring with a semaphore, so receive() blocks at most until its
// deadline. The console's heartbeat is produced by a timer of the I/O thread. Every frame in and
// out is counted and, optionally, logged in candump format: from the start (Options::log_path,
// flushed every 200 ms), and to a traffic log attached and detached while open (a recording's
// can.log, flushed every 100 ms). The I/O thread writes and flushes both.

#include <QThread>
#include <atomic>
#include <functional>
#include <memory>
#include <semaphore>
#include <string>
#include <vector>

#include "core/can/can_bus.h"
#include "core/can/frame_transport.h"
#include "core/can/spsc_ring.h"

namespace cdhm::can {

class QtCanTransport : public FrameTransport {
 public:
  struct Options {
    std::string plugin;                     ///< "socketcan", "virtualcan", …
    std::vector<InterfaceSpec> interfaces;  ///< parseBusLayout()'s
    double connect_timeout_s = 2.0;
    std::string log_path;  ///< candump log of every frame; empty: none
    std::size_t rx_capacity = 8192, tx_capacity = 2048, event_capacity = 256;
    CanBusSet::DeviceFactory factory;  ///< tests: fake devices
  };

  explicit QtCanTransport(Options options);
  ~QtCanTransport() override;

  bool open(std::string& error) override;
  void close() override;
  int busCount() const override { return static_cast<int>(m_options.interfaces.size()); }
  std::string busName(int bus) const override;
  bool send(int bus, const Frame& frame) override;
  void flush() override;
  bool receive(ReceivedFrame& out, SteadyClock::time_point deadline) override;
  bool pollEvent(BusEvent& out) override;
  BusCounters counters(int bus) const override;
  void setHeartbeat(std::uint8_t node, NmtState state, double period_s) override;
  std::int64_t lastFlushWrittenUs(std::uint64_t* flushes) const override;
  bool startTrafficLog(const std::string& path, std::string& error) override;
  TrafficLogTotals stopTrafficLog() override;
  bool trafficLogFailed() const override { return m_traffic_failed.load(); }

  /// Runs `fn` in the I/O thread with the devices and waits for it (tests: fake devices).
  void runInIoThread(const std::function<void(CanBusSet&)>& fn);
  /// Lines written to the CAN log so far (after close(): all of them).
  std::uint64_t logLines() const { return m_log_lines.load(); }

 private:
  struct Outgoing {
    int bus = 0;
    Frame frame;
  };
  class Io;
  void drainTx();
  void finishTrafficLog();  // I/O thread

  Options m_options;
  QThread m_thread;
  Io* m_io = nullptr;  // lives in m_thread
  std::unique_ptr<CanBusSet> m_set;
  std::vector<BusCounters> m_final;  // the counters as close() found them
  int m_wake_fd = -1;
  SpscRing<Outgoing> m_tx;
  SpscRing<ReceivedFrame> m_rx;
  SpscRing<BusEvent> m_events;
  std::counting_semaphore<1 << 30> m_rx_ready{0};
  std::atomic<std::uint64_t> m_tx_overflows{0}, m_rx_overflows{0};
  std::atomic<std::int64_t> m_last_flush_us{0};
  std::atomic<std::uint64_t> m_flushes{0};
  std::atomic<std::uint64_t> m_log_lines{0};
  std::atomic<bool> m_traffic_failed{false};
  TrafficLogTotals m_traffic_final;  // what the traffic log had when close() detached it
  bool m_open = false;
};

}  // namespace cdhm::can
