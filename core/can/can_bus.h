#pragma once
// Several QCanBusDevice at once, in the thread that owns this object (it needs that thread's event
// loop): create and connect with a timeout, write frames, hand received frames and bus events to
// callbacks, count everything, log every frame in candump format. cdhm-armsim uses it on its main
// thread; QtCanTransport (can_transport.h) in an I/O thread of its own for the console.
//
// virtualcan (platform-notes): only can0/can1 in Qt 6.4, optionally as tcp://127.0.0.1:PORT/canN;
// a bad channel reports an error right at creation (checked here) yet would connect to can0; with
// no server the device stays "connecting" for ever (hence the timeout); it has no error frames.

#include <QCanBusDevice>
#include <QObject>
#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/can/can_log.h"
#include "core/can/frame_transport.h"
#include "core/can/interface_spec.h"

namespace cdhm::can {

/// Silences the plugins' chatter (virtualcan's "client connected", socketcan's missing optional
/// libsocketcan); their errors reach the operator through connect_errors.h's messages instead.
void quietCanPluginLogging();

class CanBusSet : public QObject {
  Q_OBJECT
 public:
  /// Makes a device (default: QCanBus::instance()->createDevice); tests pass fakes.
  using DeviceFactory =
      std::function<QCanBusDevice*(const QString& plugin, const QString& name, QString* error)>;
  using FrameHandler = std::function<void(int bus, const Frame& frame, std::int64_t t_us)>;
  using EventHandler = std::function<void(const BusEvent& event)>;

  struct Options {
    std::string plugin;
    std::vector<InterfaceSpec> interfaces;
    double connect_timeout_s = 2.0;
    DeviceFactory factory;
  };

  explicit CanBusSet(Options options, QObject* parent = nullptr);
  ~CanBusSet() override;

  /// Creates and connects every device, running this thread's event loop until all are connected
  /// or the timeout; false with an actionable message (connect_errors.h).
  bool open(std::string& error);
  /// Disconnects and deletes the devices.
  void close();
  int count() const { return static_cast<int>(m_buses.size()); }
  const std::string& logName(int bus) const {
    return m_options.interfaces[static_cast<std::size_t>(bus)].log_name;
  }
  const Options& options() const { return m_options; }

  /// Writes one frame now; false (counted, and a kWriteError event) when the device refuses it.
  bool write(int bus, const Frame& frame);
  /// Every frame written or received from now on goes to `log` (not owned; nullptr: none). Two
  /// logs can be attached at once (slot 0 and 1: the transport's own and a recording's).
  void setLog(CandumpLog* log, int slot = 0) { m_logs[static_cast<std::size_t>(slot)] = log; }
  void setFrameHandler(FrameHandler handler) { m_on_frame = std::move(handler); }
  void setEventHandler(EventHandler handler) { m_on_event = std::move(handler); }
  /// Counters of interface `bus`; any thread.
  BusCounters counters(int bus) const;
  /// The device of interface `bus` (tests).
  QCanBusDevice* device(int bus) const { return m_buses[static_cast<std::size_t>(bus)]->device; }

 private:
  struct Counters {
    std::atomic<std::uint64_t> tx{0}, rx{0}, tx_errors{0}, tx_overflows{0}, rx_overflows{0},
        rx_other{0}, error_frames{0};
  };
  struct Bus {
    QCanBusDevice* device = nullptr;
    Counters counters;
    bool was_connected = false;
    bool refusing = false;  // write() refuses frames while the interface is not connected
  };
  void onFramesReceived(int bus);
  void onError(int bus, QCanBusDevice::CanBusError error);
  void onState(int bus, QCanBusDevice::CanBusDeviceState state);
  void event(BusEvent::Kind kind, int bus, const std::string& text);

  Options m_options;
  std::vector<std::unique_ptr<Bus>> m_buses;
  std::array<CandumpLog*, 2> m_logs{};
  bool m_in_write =
      false;  // a refusal inside write() is reported there, not again by errorOccurred
  FrameHandler m_on_frame;
  EventHandler m_on_event;
  friend class QtCanTransport;
};

}  // namespace cdhm::can
