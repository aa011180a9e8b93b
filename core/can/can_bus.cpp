#include "core/can/can_bus.h"

#include <QAbstractSocket>
#include <QCanBus>
#include <QCanBusFrame>
#include <QEventLoop>
#include <QLoggingCategory>
#include <QTimer>
#include <QVariant>
#include <cstdio>
#include <cstring>

#include "core/can/connect_errors.h"

namespace cdhm::can {

void quietCanPluginLogging() {
  QLoggingCategory::setFilterRules(
      "qt.canbus.plugins.virtualcan.info=false\n"
      "qt.canbus.plugins.virtualcan.debug=false\n"
      "qt.canbus.plugins.socketcan.warning=false\n"
      "qt.canbus.plugins.socketcan.info=false");
}

CanBusSet::CanBusSet(Options options, QObject* parent)
    : QObject(parent), m_options(std::move(options)) {
  if (!m_options.factory) {
    m_options.factory = [](const QString& plugin, const QString& name, QString* error) {
      return QCanBus::instance()->createDevice(plugin, name, error);
    };
  }
}

CanBusSet::~CanBusSet() { close(); }

bool CanBusSet::open(std::string& error) {
  close();
  const QString plugin = QString::fromStdString(m_options.plugin);
  // Create every device first (from this one thread), checking each right after creation.
  for (std::size_t i = 0; i < m_options.interfaces.size(); ++i) {
    const InterfaceSpec& spec = m_options.interfaces[i];
    QString why;
    QCanBusDevice* dev = m_options.factory(plugin, QString::fromStdString(spec.name), &why);
    if (!dev) {
      if (why.isEmpty())
        why = "the plugin \"" + plugin +
              "\" is not available (plugins here: " + QCanBus::instance()->plugins().join(", ") +
              ")";
      error =
          explainInterfaceError(m_options.plugin, spec.name, why.toStdString(), spec.bitrate_bit_s);
      close();
      return false;
    }
    auto bus = std::make_unique<Bus>();
    bus->device = dev;
    dev->setParent(this);
    m_buses.push_back(std::move(bus));
    if (dev->error() != QCanBusDevice::NoError) {
      error = explainInterfaceError(m_options.plugin, spec.name, dev->errorString().toStdString(),
                                    spec.bitrate_bit_s);
      close();
      return false;
    }
    // Error frames (bus-off, error passive) where the plugin has them (socketcan).
    dev->setConfigurationParameter(
        QCanBusDevice::ErrorFilterKey,
        QVariant::fromValue(QCanBusFrame::FrameErrors(QCanBusFrame::AnyError)));
    const int b = static_cast<int>(i);
    connect(dev, &QCanBusDevice::framesReceived, this, [this, b] { onFramesReceived(b); });
    connect(dev, &QCanBusDevice::errorOccurred, this,
            [this, b](QCanBusDevice::CanBusError e) { onError(b, e); });
    connect(dev, &QCanBusDevice::stateChanged, this,
            [this, b](QCanBusDevice::CanBusDeviceState s) { onState(b, s); });
  }
  // Connect them all, then wait for every one (or the timeout, or a refusal).
  for (std::size_t i = 0; i < m_buses.size(); ++i) {
    QCanBusDevice* dev = m_buses[i]->device;
    const InterfaceSpec& spec = m_options.interfaces[i];
    if (!dev->connectDevice()) {
      error = explainInterfaceError(m_options.plugin, spec.name, dev->errorString().toStdString(),
                                    spec.bitrate_bit_s);
      close();
      return false;
    }
    // virtualcan is TCP underneath: without TCP_NODELAY small frames wait for delayed ACKs.
    for (QAbstractSocket* s : dev->findChildren<QAbstractSocket*>())
      s->setSocketOption(QAbstractSocket::LowDelayOption, 1);
  }
  auto allConnected = [this] {
    for (const auto& b : m_buses)
      if (b->device->state() != QCanBusDevice::ConnectedState) return false;
    return true;
  };
  if (!allConnected()) {
    QEventLoop loop;
    QTimer timeout;
    timeout.setSingleShot(true);
    timeout.setTimerType(Qt::PreciseTimer);
    connect(&timeout, &QTimer::timeout, &loop, &QEventLoop::quit);
    for (const auto& b : m_buses) {
      connect(b->device, &QCanBusDevice::stateChanged, &loop, [&] {
        if (allConnected()) loop.quit();
      });
      connect(b->device, &QCanBusDevice::errorOccurred, &loop, [&](QCanBusDevice::CanBusError e) {
        if (e == QCanBusDevice::ConnectionError) loop.quit();
      });
    }
    timeout.start(static_cast<int>(m_options.connect_timeout_s * 1000));
    loop.exec();
  }
  for (std::size_t i = 0; i < m_buses.size(); ++i) {
    QCanBusDevice* dev = m_buses[i]->device;
    const InterfaceSpec& spec = m_options.interfaces[i];
    if (dev->state() == QCanBusDevice::ConnectedState) {
      m_buses[i]->was_connected = true;
      continue;
    }
    error = dev->error() == QCanBusDevice::ConnectionError
                ? explainInterfaceError(m_options.plugin, spec.name,
                                        dev->errorString().toStdString(), spec.bitrate_bit_s)
                : explainConnectTimeout(m_options.plugin, spec.name, m_options.connect_timeout_s);
    close();
    return false;
  }
  return true;
}

void CanBusSet::close() {
  for (auto& b : m_buses) {
    if (!b->device) continue;
    b->device->disconnect(this);
    if (b->device->state() != QCanBusDevice::UnconnectedState) b->device->disconnectDevice();
    delete b->device;
    b->device = nullptr;
  }
  m_buses.clear();
}

bool CanBusSet::write(int bus, const Frame& frame) {
  if (bus < 0 || bus >= count()) return false;
  Bus& b = *m_buses[static_cast<std::size_t>(bus)];
  // A disconnected interface gets nothing: the plugin would refuse (and log) every frame, tens of
  // thousands a minute. Counted as errors, said once per disconnection.
  if (!b.device || b.device->state() != QCanBusDevice::ConnectedState) {
    b.counters.tx_errors.fetch_add(1, std::memory_order_relaxed);
    if (!b.refusing) {
      b.refusing = true;
      event(BusEvent::Kind::kWriteError, bus,
            logName(bus) + ": not connected: nothing is sent on it until the arm is connected again");
    }
    return false;
  }
  b.refusing = false;
  const QCanBusFrame qf(frame.id,
                        QByteArray(reinterpret_cast<const char*>(frame.data.data()), frame.dlc));
  m_in_write = true;
  const bool written = b.device && b.device->writeFrame(qf);
  m_in_write = false;
  if (!written) {
    b.counters.tx_errors.fetch_add(1, std::memory_order_relaxed);
    const std::string what =
        b.device ? b.device->errorString().toStdString() : std::string("not open");
    event(BusEvent::Kind::kWriteError, bus,
          logName(bus) + ": write failed (" + (what.empty() ? "refused" : what) +
              "): " + writeErrorHint(m_options.plugin, logName(bus)));
    return false;
  }
  b.counters.tx.fetch_add(1, std::memory_order_relaxed);
  if (m_logs[0] || m_logs[1]) {
    const std::int64_t unix_us = CandumpLog::unixMicrosNow();
    for (CandumpLog* log : m_logs)
      if (log) log->write(logName(bus), frame, unix_us);
  }
  return true;
}

BusCounters CanBusSet::counters(int bus) const {
  BusCounters c;
  if (bus < 0 || bus >= count()) return c;
  const Counters& k = m_buses[static_cast<std::size_t>(bus)]->counters;
  c.tx_frames = k.tx.load(std::memory_order_relaxed);
  c.rx_frames = k.rx.load(std::memory_order_relaxed);
  c.tx_errors = k.tx_errors.load(std::memory_order_relaxed);
  c.tx_overflows = k.tx_overflows.load(std::memory_order_relaxed);
  c.rx_overflows = k.rx_overflows.load(std::memory_order_relaxed);
  c.rx_other = k.rx_other.load(std::memory_order_relaxed);
  c.error_frames = k.error_frames.load(std::memory_order_relaxed);
  return c;
}

void CanBusSet::event(BusEvent::Kind kind, int bus, const std::string& text) {
  if (!m_on_event) return;
  BusEvent e;
  e.kind = kind;
  e.bus = bus;
  std::snprintf(e.text.data(), e.text.size(), "%s", text.c_str());
  m_on_event(e);
}

void CanBusSet::onFramesReceived(int bus) {
  Bus& b = *m_buses[static_cast<std::size_t>(bus)];
  const std::int64_t t_us = steadyMicros(SteadyClock::now());
  const std::int64_t unix_us = CandumpLog::unixMicrosNow();
  while (b.device && b.device->framesAvailable() > 0) {
    const QCanBusFrame qf = b.device->readFrame();
    if (qf.frameType() == QCanBusFrame::ErrorFrame) {
      b.counters.rx_other.fetch_add(1, std::memory_order_relaxed);
      b.counters.error_frames.fetch_add(1, std::memory_order_relaxed);
      const std::string what = b.device->interpretErrorFrame(qf).toStdString();
      const bool bus_off = qf.error() & QCanBusFrame::BusOffError;
      event(
          bus_off ? BusEvent::Kind::kBusOff : BusEvent::Kind::kErrorPassive, bus,
          logName(bus) + (bus_off ? ": bus-off" : ": error frame") +
              (what.empty() ? "" : " (" + what + ")") +
              (bus_off ? ": check termination, wiring and that every node runs at the bus's bitrate"
                       : ""));
      continue;
    }
    if (qf.frameType() != QCanBusFrame::DataFrame || qf.hasExtendedFrameFormat() ||
        qf.hasFlexibleDataRateFormat() || qf.payload().size() > 8 || qf.hasLocalEcho()) {
      b.counters.rx_other.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    Frame f;
    f.id = qf.frameId() & 0x7FF;
    const QByteArray payload = qf.payload();
    f.dlc = static_cast<std::uint8_t>(payload.size());
    std::memcpy(f.data.data(), payload.constData(), f.dlc);
    b.counters.rx.fetch_add(1, std::memory_order_relaxed);
    for (CandumpLog* log : m_logs)
      if (log) log->write(logName(bus), f, unix_us);
    if (m_on_frame) m_on_frame(bus, f, t_us);
  }
}

void CanBusSet::onError(int bus, QCanBusDevice::CanBusError error) {
  QCanBusDevice* dev = m_buses[static_cast<std::size_t>(bus)]->device;
  const std::string what = dev ? dev->errorString().toStdString() : std::string();
  switch (error) {
    case QCanBusDevice::WriteError:
      if (m_in_write) break;  // write() reports it
      // Written asynchronously (socketcan): the frame counted as sent did not go out.
      m_buses[static_cast<std::size_t>(bus)]->counters.tx_errors.fetch_add(
          1, std::memory_order_relaxed);
      event(BusEvent::Kind::kWriteError, bus,
            logName(bus) + ": write error (" + what +
                "): " + writeErrorHint(m_options.plugin, logName(bus)));
      break;
    case QCanBusDevice::ReadError:
      event(BusEvent::Kind::kReadError, bus, logName(bus) + ": read error (" + what + ")");
      break;
    case QCanBusDevice::ConnectionError:
      event(BusEvent::Kind::kDisconnected, bus, logName(bus) + ": connection error (" + what + ")");
      break;
    default:
      event(BusEvent::Kind::kOther, bus, logName(bus) + ": " + what);
      break;
  }
}

void CanBusSet::onState(int bus, QCanBusDevice::CanBusDeviceState state) {
  Bus& b = *m_buses[static_cast<std::size_t>(bus)];
  if (state == QCanBusDevice::ConnectedState) b.was_connected = true;
  if (state == QCanBusDevice::UnconnectedState && b.was_connected) {
    b.was_connected = false;
    event(BusEvent::Kind::kDisconnected, bus,
          logName(bus) + ": the interface disconnected" +
              (m_options.plugin == "virtualcan" ? " (the process hosting the virtual bus ended?)"
                                                : ""));
  }
}

}  // namespace cdhm::can
