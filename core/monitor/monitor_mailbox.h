#pragma once
// What the monitor (monitor.h) and its server on the monitor's thread (monitor_worker.h) share:
// the options, what a client looks like, and the mailbox between the two threads. The worker knows
// this and not the Monitor, so neither needs the other's header.

#include <QHostAddress>
#include <QList>
#include <QString>
#include <mutex>

#include "core/model/arm_model.h"
#include "core/runtime/arm_snapshot.h"

namespace cdhm::monitor {

/// What a client may have handed to its socket and not yet written to the network.
inline constexpr qint64 kMonitorMaxInFlightBytes = 256 * 1024;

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

/// The newest snapshot the owner's thread offered and the clients the worker last reported, under
/// one mutex.
struct MonitorMailbox {
  explicit MonitorMailbox(const model::ArmModel& arm) : latest(arm) {}
  std::mutex mutex;
  runtime::ArmSnapshot latest;
  bool fresh = false;         ///< `latest` not yet taken by the worker
  bool wake_pending = false;  ///< the worker has been asked to publish and has not yet
  QList<ClientInfo> clients;  ///< as the worker last said
};

}  // namespace cdhm::monitor
