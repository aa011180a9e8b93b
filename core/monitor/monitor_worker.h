#pragma once
// The monitor's server (monitor.h), on the monitor's thread: the WebSocket server, its clients,
// the protocol. Internal to core/monitor; it shares only the mailbox with the Monitor.

#include <QObject>
#include <QWebSocket>
#include <QWebSocketServer>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/model/kinematics.h"
#include "core/monitor/monitor_mailbox.h"

namespace cdhm::monitor {

/// A channel the monitor advertises.
struct MonitorChannel {
  int id;
  const char* topic;
  const char* schema_name;
  std::string schema;
};

class MonitorWorker : public QObject {
  Q_OBJECT
 public:
  MonitorWorker(MonitorMailbox& mailbox, const model::ArmModel& arm, const MonitorOptions& options);
  ~MonitorWorker() override;

 signals:
  /// A line for the event log (Monitor::message).
  void message(const QString& text);
  /// The clients changed (Monitor::clientsChanged).
  void clientsChanged();

 public slots:
  /// Listens; the result in `ok` and `error` (called blocking from Monitor::start).
  void listen(bool* ok, QString* error, quint16* port);
  /// Sends the newest snapshot to every subscriber.
  void publish();
  void publishEvent(const QString& text, int level);

 private:
  struct Client {
    QWebSocket* socket = nullptr;
    std::map<quint32, int> subscriptions;  // subscription id → channel id
    std::deque<QByteArray> queue;          // frames not yet handed to the socket
    qint64 in_flight = 0;                  // handed, not yet written to the network
    quint64 sent = 0, dropped = 0;
  };
  void accept();
  void onText(Client& c, const QString& text);
  void refuse(Client& c, const QString& what);
  void send(Client& c, int channel, std::uint64_t t_ns, const std::string& payload);
  void pump(Client& c);
  void status(Client& c, int level, const QString& message);
  void drop(QWebSocket* socket);
  void reportClients();
  Client* find(QWebSocket* socket);

  MonitorMailbox& m_box;
  const model::ArmModel& m_arm;
  MonitorOptions m_options;
  std::unique_ptr<QWebSocketServer> m_server;
  std::vector<std::unique_ptr<Client>> m_clients;
  std::vector<MonitorChannel> m_channels;
  std::string m_urdf;
  model::ArmPose m_pose;
  double m_last_t = -1, m_last_scene_t = -1e300;
  std::string m_buf;
};

}  // namespace cdhm::monitor
