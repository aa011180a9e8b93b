#include "core/monitor/monitor.h"

#include <QFile>
#include <QMetaObject>
#include <QRegularExpression>

#include "core/monitor/monitor_worker.h"

namespace cdhm::monitor {

bool readTokenFile(const QString& path, QString& token, QString& error) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) {
    error = path + ": cannot be read: " + f.errorString();
    return false;
  }
  token = QString::fromUtf8(f.readLine(4096)).trimmed();
  if (token.size() < 8) {
    error = path + ": the token (its first line) must have at least 8 characters, it has " +
            QString::number(token.size());
    return false;
  }
  if (token.contains(QRegularExpression("[^A-Za-z0-9._~-]"))) {
    error = path +
            ": the token may hold only letters, digits and . _ ~ - (it goes into a URL as ?token=)";
    return false;
  }
  return true;
}

bool parseMonitorAddress(const QString& text, MonitorOptions& o, QString& error) {
  const int colon = static_cast<int>(text.lastIndexOf(':'));
  const QString host = colon >= 0 ? text.left(colon) : QString(),
                port = colon >= 0 ? text.mid(colon + 1) : text;
  bool ok = false;
  const int p = port.toInt(&ok);
  if (!ok || p < 0 || p > 65535) {
    error =
        "--monitor: \"" + text + "\": the port must be a number in [0, 65535] (0: any free one)";
    return false;
  }
  o.port = static_cast<quint16>(p);
  if (host.isEmpty()) {
    o.address = QHostAddress::LocalHost;
    return true;
  }
  QHostAddress a;
  if (!a.setAddress(host == "*" ? QStringLiteral("0.0.0.0") : host)) {
    error = "--monitor: \"" + host + "\" is not an IP address (or * for every interface)";
    return false;
  }
  o.address = a;
  return true;
}

Monitor::Monitor(const model::ArmModel& arm, MonitorOptions options, QObject* parent)
    : QObject(parent), m_arm(arm), m_options(std::move(options)), m_box(arm) {
  m_thread.setObjectName("cdhm-monitor");
}

Monitor::~Monitor() {
  if (m_worker) {
    QMetaObject::invokeMethod(
        m_worker, [w = m_worker] { delete w; }, Qt::BlockingQueuedConnection);
    m_worker = nullptr;
  }
  m_thread.quit();
  m_thread.wait();
}

bool Monitor::start(QString& error) {
  if (m_worker) return true;
  if (m_options.token.size() < 8) {
    error = "the monitor needs a token of at least 8 characters (--monitor-token-file FILE)";
    return false;
  }
  m_thread.start();
  m_worker = new MonitorWorker(m_box, m_arm, m_options);
  // The worker's signals, emitted on its thread, reach this one's listeners through this object.
  connect(m_worker, &MonitorWorker::message, this, &Monitor::message);
  connect(m_worker, &MonitorWorker::clientsChanged, this, &Monitor::clientsChanged);
  m_worker->moveToThread(&m_thread);
  bool ok = false;
  QMetaObject::invokeMethod(
      m_worker, [&] { m_worker->listen(&ok, &error, &m_port); }, Qt::BlockingQueuedConnection);
  if (!ok) {
    QMetaObject::invokeMethod(
        m_worker, [w = m_worker] { delete w; }, Qt::BlockingQueuedConnection);
    m_worker = nullptr;
    m_thread.quit();
    m_thread.wait();
  }
  return ok;
}

QString Monitor::url() const {
  const bool tls = !m_options.cert_file.isEmpty();
  const QString host =
      m_options.address == QHostAddress::Any || m_options.address == QHostAddress::AnyIPv4
          ? QStringLiteral("HOST")
          : m_options.address.toString();
  return QString("%1://%2:%3/?token=…").arg(tls ? "wss" : "ws", host).arg(m_port);
}

void Monitor::offer(const runtime::ArmSnapshot& s) {
  if (!m_worker) return;
  {
    std::lock_guard lock(m_box.mutex);
    if (m_box.clients.isEmpty()) return;  // nobody watching: no copy, no wake-up (the worker keeps the clients)
    m_box.latest = s;
    m_box.fresh = true;
    if (m_box.wake_pending) return;
    m_box.wake_pending = true;
  }
  QMetaObject::invokeMethod(m_worker, &MonitorWorker::publish, Qt::QueuedConnection);
}

void Monitor::offerEvent(const QString& text, int level) {
  if (!m_worker) return;
  QMetaObject::invokeMethod(
      m_worker, [w = m_worker, text, level] { w->publishEvent(text, level); },
      Qt::QueuedConnection);
}

QList<ClientInfo> Monitor::clients() const {
  std::lock_guard lock(m_box.mutex);
  return m_box.clients;
}

}  // namespace cdhm::monitor
