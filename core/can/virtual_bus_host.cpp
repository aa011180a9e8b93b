#include "core/can/virtual_bus_host.h"

#include <QTcpSocket>
#include <QUrl>

namespace cdhm::can {
namespace {
constexpr quint16 kVirtualCanDefaultPort = 35468;
const char* kChannels = "channels";  // socket property: the channels it registered for
}  // namespace

quint16 virtualCanPort(const std::string& interface_name) {
  const QUrl url(QString::fromStdString(interface_name));
  return static_cast<quint16>(url.port(kVirtualCanDefaultPort));
}

VirtualBusHost::VirtualBusHost(QObject* parent) : QObject(parent) {
  connect(&m_server, &QTcpServer::newConnection, this, &VirtualBusHost::onConnection);
}

bool VirtualBusHost::listen(quint16 port, std::string& error) {
  if (m_server.listen(QHostAddress::LocalHost, port)) return true;
  error = "127.0.0.1:" + std::to_string(port) + ": " + m_server.errorString().toStdString();
  return false;
}

int VirtualBusHost::clients() const {
  return static_cast<int>(m_server.findChildren<QTcpSocket*>().size());
}

void VirtualBusHost::onConnection() {
  while (QTcpSocket* s = m_server.nextPendingConnection()) {
    s->setSocketOption(QAbstractSocket::LowDelayOption, 1);
    connect(s, &QTcpSocket::readyRead, this, [this, s] { onReadyRead(s); });
    connect(s, &QTcpSocket::disconnected, s, &QObject::deleteLater);
  }
}

void VirtualBusHost::onReadyRead(QTcpSocket* from) {
  while (from->canReadLine()) {
    const QByteArray line = from->readLine().trimmed();
    if (line.startsWith("connect:")) {
      QStringList channels = from->property(kChannels).toStringList();
      channels.append(QString::fromLatin1(line.mid(8)));
      from->setProperty(kChannels, channels);
      continue;
    }
    if (line.startsWith("disconnect:")) {
      QStringList channels = from->property(kChannels).toStringList();
      channels.removeAll(QString::fromLatin1(line.mid(11)));
      from->setProperty(kChannels, channels);
      from->disconnectFromHost();
      continue;
    }
    // "canN:<frame>": to every other client of channel canN, as "<frame>".
    const int colon = line.indexOf(':');
    if (colon <= 0) continue;
    const QString channel = QString::fromLatin1(line.left(colon));
    const QByteArray frame = line.mid(colon + 1) + '\n';
    for (QTcpSocket* to : m_server.findChildren<QTcpSocket*>()) {
      if (to == from || to->state() != QAbstractSocket::ConnectedState) continue;
      if (to->property(kChannels).toStringList().contains(channel)) to->write(frame);
    }
  }
}

}  // namespace cdhm::can
