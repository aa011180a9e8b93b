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
#include "core/monitor/monitor_mailbox.h"
#include "core/runtime/arm_snapshot.h"

namespace cdhm::monitor {

class MonitorWorker;

/// Reads `path`'s token (the first line, trimmed); false with `error` naming the file.
bool readTokenFile(const QString& path, QString& token, QString& error);
/// "ADDR:PORT" or "PORT" (loopback) into `options`; false with `error`.
bool parseMonitorAddress(const QString& text, MonitorOptions& options, QString& error);

class Monitor : public QObject {
  Q_OBJECT
 public:
  static constexpr qint64 kMaxInFlightBytes = kMonitorMaxInFlightBytes;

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
  const model::ArmModel& m_arm;
  MonitorOptions m_options;
  QThread m_thread;
  MonitorWorker* m_worker = nullptr;  // lives on m_thread
  quint16 m_port = 0;
  // The newest snapshot and the clients, between this thread and the worker's.
  mutable MonitorMailbox m_box;
};

}  // namespace cdhm::monitor
