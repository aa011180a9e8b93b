#pragma once
// The TCP relay behind Qt's virtualcan plugin, hosted by cdhm-armsim itself. virtualcan's own
// server (started by the first device opened in a process) sends every frame as its own small TCP
// segment without TCP_NODELAY: Nagle's algorithm and the peer's delayed ACK then hold frames back
// for 40 ms and more once traffic goes both ways, far beyond a 10 ms control period. This relay
// speaks the same line protocol ("connect:canN", "disconnect:canN", "canN:<id>#<flags>#<hex>"),
// forwards each frame to every other client of the same channel, and sets TCP_NODELAY. The
// plugin's own server then finds the port taken and stays out of the way.

#include <QObject>
#include <QTcpServer>
#include <string>

namespace cdhm::can {

class VirtualBusHost : public QObject {
  Q_OBJECT
 public:
  explicit VirtualBusHost(QObject* parent = nullptr);
  /// Listens on 127.0.0.1:`port`; false with the reason (e.g. the port is taken by another host).
  bool listen(quint16 port, std::string& error);
  int clients() const;

 private:
  void onConnection();
  void onReadyRead(QTcpSocket* socket);
  QTcpServer m_server;
};

/// The port a virtualcan interface name uses: a tcp:// URL's port, or the plugin's default 35468.
quint16 virtualCanPort(const std::string& interface_name);

}  // namespace cdhm::can
