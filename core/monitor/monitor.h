#pragma once
// The live, read-only monitor (docs/monitor.md): the console's snapshots served over the Foxglove
// WebSocket protocol (foxglove.websocket.v1, Qt WebSockets) to Foxglove, Lichtblick or any client
// of the protocol, on the recording's topics (mcap_recording.h) as JSON.
//
// Read-only: the server advertises no capability (no clientPublish, parameters, services, time,
// assets); a client's advertise, message, service call, parameter or asset request is answered with
// an error status, logged, and changes nothing. A token is required: the client gives it as
// `?token=` in the URL, and a connection without it, or with another, is closed before any data
// (close code 1008). Loopback unless an address is given; TLS (wss://) with a certificate and key;
// at most `max_clients` at once. The server runs on a thread of its own and takes the newest
// snapshot the GUI thread offers (never the control loop's time); each client has a bounded queue:
// a slow client loses its oldest messages, and what it has not read yet stays under
// kMaxInFlightBytes. QtCore, QtNetwork and QtWebSockets only.

#include <QHostAddress>
#include <QObject>
#include <QString>
#include <QStringList>
#include <QThread>
#include <memory>
#include <mutex>

#include "core/model/arm_model.h"
#include "core/runtime/arm_snapshot.h"

namespace cdhm::monitor {

struct MonitorOptions {
  QHostAddress address = QHostAddress::LocalHost;
  quint16 port = 8765;          ///< 0: any free port (tests)
  QString token;                ///< required, at least 8 characters
  QString cert_file, key_file;  ///< both given: TLS (wss://)
  int max_clients = 20;
  int client_queue = 64;  ///< messages waiting per client before its oldest are dropped
};

/// What a client sees: a row of the console's "watching" list.
struct ClientInfo {
  QString peer;  ///< address:port
  int subscriptions = 0;
  quint64 sent = 0, dropped = 0;
};

class MonitorWorker;

/// Reads `path`'s token (the first line, trimmed); false with `error` naming the file.
bool readTokenFile(const QString& path, QString& token, QString& error);
/// "ADDR:PORT" or "PORT" (loopback) into `options`; false with `error`.
bool parseMonitorAddress(const QString& text, MonitorOptions& options, QString& error);

class Monitor : public QObject {
  Q_OBJECT
 public:
  static constexpr qint64 kMaxInFlightBytes = 256 * 1024;

  Monitor(const model::ArmModel& arm, MonitorOptions options, QObject* parent = nullptr);
  ~Monitor() override;

  /// Listens (on the monitor's thread); false with `error` (the address, the certificate or key
  /// file and why).
  bool start(QString& error);
  /// The port listened on (after start; useful with port 0).
  quint16 port() const { return m_port; }
  QString url() const;

  /// Any thread: the newest snapshot (copied; the server sends it at its next turn).
  void offer(const runtime::ArmSnapshot& snapshot);
  /// Any thread: an event for /arm/events.
  void offerEvent(const QString& text, int level = 2);

  /// The clients connected now.
  QList<ClientInfo> clients() const;

 signals:
  /// The clients changed (connected, subscribed, left): on the owner's thread.
  void clientsChanged();
  /// A line for the event log: who connected, who was refused and why.
  void message(const QString& text);

 private:
  friend class MonitorWorker;
  const model::ArmModel& m_arm;
  MonitorOptions m_options;
  QThread m_thread;
  MonitorWorker* m_worker = nullptr;  // lives on m_thread
  quint16 m_port = 0;
  // The newest snapshot, and whether the worker has been told of it.
  mutable std::mutex m_mutex;
  runtime::ArmSnapshot m_latest;
  bool m_fresh = false, m_wake_pending = false;
  QList<ClientInfo> m_clients;  // as the worker last said (guarded by m_mutex)
};

}  // namespace cdhm::monitor
