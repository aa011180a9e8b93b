#include "core/monitor/monitor_worker.h"

#include <Eigen/Geometry>
#include <QDateTime>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSslCertificate>
#include <QSslConfiguration>
#include <QSslKey>
#include <QUrlQuery>

#include "core/io/urdf.h"
#include "core/runtime/control_cycle.h"
#include "core/record/mcap_recording.h"
#include "core/record/mcap_schemas.h"

namespace cdhm::monitor {
namespace {

using record::mcap_json::Out;
constexpr const char* kSubprotocol = "foxglove.websocket.v1";
enum Channel { kJoints = 1, kCables, kTip, kState, kScene, kEvents, kRobot };

std::uint64_t nowNs() {
  return static_cast<std::uint64_t>(QDateTime::currentMSecsSinceEpoch()) * 1000000u;
}

// Compares without stopping at the first difference (the token's length leaks; its content not).
bool sameToken(const QString& a, const QString& b) {
  const QByteArray x = a.toUtf8(), y = b.toUtf8();
  unsigned diff = x.size() == y.size() ? 0u : 1u;
  for (qsizetype k = 0; k < std::min(x.size(), y.size()); ++k)
    diff |= static_cast<unsigned>(x[k] ^ y[k]);
  return diff == 0;
}

QString compact(const QJsonObject& o) {
  return QString::fromUtf8(QJsonDocument(o).toJson(QJsonDocument::Compact));
}

}  // namespace

MonitorWorker::MonitorWorker(MonitorMailbox& mailbox, const model::ArmModel& arm,
                             const MonitorOptions& options)
    : m_box(mailbox), m_arm(arm), m_options(options) {
  using namespace record::mcap_json;
  m_channels = {{kJoints, "/arm/joints", "cdhm.JointState", jointSchema()},
                {kCables, "/arm/cables", "cdhm.CableState", cableSchema()},
                {kTip, "/arm/tip", "foxglove.PoseInFrame", tipSchema()},
                {kState, "/arm/state", "cdhm.ArmState", stateSchema()},
                {kScene, "/arm/scene", "foxglove.SceneUpdate", sceneSchema()},
                {kEvents, "/arm/events", "foxglove.Log", logSchema()},
                {kRobot, "/robot_description", "std_msgs/msg/String", robotDescriptionSchema()}};
  m_urdf.clear();
  Out(m_urdf).open('{').key("data").str(io::armUrdf(arm)).close('}');
}

MonitorWorker::~MonitorWorker() {
  for (auto& c : m_clients) {
    c->socket->disconnect(this);
    c->socket->abort();
    delete c->socket;
  }
}

void MonitorWorker::listen(bool* ok, QString* error, quint16* port) {
  const bool tls = !m_options.cert_file.isEmpty() || !m_options.key_file.isEmpty();
  m_server = std::make_unique<QWebSocketServer>(
      "cdhm", tls ? QWebSocketServer::SecureMode : QWebSocketServer::NonSecureMode);
  m_server->setSupportedSubprotocols({kSubprotocol});
  if (tls) {
    if (m_options.cert_file.isEmpty() || m_options.key_file.isEmpty()) {
      *error = "TLS needs both a certificate and a key (--monitor-cert FILE --monitor-key FILE)";
      *ok = false;
      return;
    }
    const QList<QSslCertificate> certs = QSslCertificate::fromPath(m_options.cert_file, QSsl::Pem);
    QFile key_file(m_options.key_file);
    if (certs.isEmpty()) {
      *error = m_options.cert_file + ": no PEM certificate in it";
      *ok = false;
      return;
    }
    if (!key_file.open(QIODevice::ReadOnly)) {
      *error = m_options.key_file + ": cannot be read: " + key_file.errorString();
      *ok = false;
      return;
    }
    const QByteArray pem = key_file.readAll();
    QSslKey key(pem, QSsl::Rsa, QSsl::Pem);
    if (key.isNull()) key = QSslKey(pem, QSsl::Ec, QSsl::Pem);
    if (key.isNull()) {
      *error = m_options.key_file + ": no unencrypted PEM RSA or EC private key in it";
      *ok = false;
      return;
    }
    QSslConfiguration ssl = QSslConfiguration::defaultConfiguration();
    ssl.setLocalCertificate(certs.front());
    ssl.setPrivateKey(key);
    ssl.setPeerVerifyMode(QSslSocket::VerifyNone);  // clients authenticate with the token
    m_server->setSslConfiguration(ssl);
  }
  m_server->setMaxPendingConnections(m_options.max_clients + 4);
  if (!m_server->listen(m_options.address, m_options.port)) {
    *error = "--monitor: cannot listen on " + m_options.address.toString() + ":" +
             QString::number(m_options.port) + ": " + m_server->errorString();
    *ok = false;
    return;
  }
  connect(m_server.get(), &QWebSocketServer::newConnection, this, &MonitorWorker::accept);
  connect(m_server.get(), &QWebSocketServer::sslErrors, this,
          [this](const QList<QSslError>& errors) {
            if (!errors.isEmpty())
              emit message(
                  tr("Monitor: a TLS handshake failed: %1").arg(errors.front().errorString()));
          });
  *port = m_server->serverPort();
  *ok = true;
}

MonitorWorker::Client* MonitorWorker::find(QWebSocket* socket) {
  for (auto& c : m_clients)
    if (c->socket == socket) return c.get();
  return nullptr;
}

void MonitorWorker::accept() {
  while (QWebSocket* s = m_server->nextPendingConnection()) {
    const QString peer = s->peerAddress().toString() + ":" + QString::number(s->peerPort());
    const QString token = QUrlQuery(s->requestUrl()).queryItemValue("token", QUrl::FullyDecoded);
    QString why;
    if (token.isEmpty())
      why = "no token (?token= in the URL)";
    else if (!sameToken(token, m_options.token))
      why = "a wrong token";
    else if (s->subprotocol() != kSubprotocol)
      why = "not the " + QString(kSubprotocol) + " subprotocol";
    else if (static_cast<int>(m_clients.size()) >= m_options.max_clients)
      why = QString("%1 clients already watching (at most %1)").arg(m_options.max_clients);
    if (!why.isEmpty()) {
      // Closed before anything is sent: no serverInfo, no channel, no data.
      s->close(QWebSocketProtocol::CloseCodePolicyViolated, why);
      connect(s, &QWebSocket::disconnected, s, &QObject::deleteLater);
      emit message(tr("Monitor: refused %1: %2").arg(peer, why));
      continue;
    }
    auto client = std::make_unique<Client>();
    client->socket = s;
    m_clients.push_back(std::move(client));
    connect(s, &QWebSocket::textMessageReceived, this, [this, s](const QString& text) {
      if (Client* c = find(s)) onText(*c, text);
    });
    connect(s, &QWebSocket::binaryMessageReceived, this, [this, s](const QByteArray& data) {
      Client* c = find(s);
      if (!c) return;
      const int op = data.isEmpty() ? -1 : static_cast<unsigned char>(data[0]);
      refuse(*c, op == 2   ? QStringLiteral("a service call")
                 : op == 1 ? QStringLiteral("a message to publish")
                           : QStringLiteral("a binary message"));
    });
    connect(s, &QWebSocket::bytesWritten, this, [this, s](qint64 n) {
      if (Client* c = find(s)) {
        c->in_flight = std::max<qint64>(0, c->in_flight - n);
        pump(*c);
      }
    });
    connect(s, &QWebSocket::disconnected, this, [this, s] { drop(s); });
    // serverInfo: no capability (read-only), then the channels.
    QJsonObject info{{"op", "serverInfo"},
                     {"name", "cdhm"},
                     {"capabilities", QJsonArray()},
                     {"supportedEncodings", QJsonArray{"json"}},
                     {"metadata", QJsonObject{{"arm", QString::fromStdString(m_arm.name)},
                                              {"read_only", "true"}}},
                     {"sessionId", QString::number(QDateTime::currentMSecsSinceEpoch())}};
    s->sendTextMessage(compact(info));
    QJsonArray channels;
    for (const MonitorChannel& ch : m_channels)
      channels.append(QJsonObject{{"id", ch.id},
                                  {"topic", ch.topic},
                                  {"encoding", "json"},
                                  {"schemaName", ch.schema_name},
                                  {"schema", QString::fromStdString(ch.schema)},
                                  {"schemaEncoding", "jsonschema"}});
    s->sendTextMessage(compact(QJsonObject{{"op", "advertise"}, {"channels", channels}}));
    emit message(tr("Monitor: %1 is watching").arg(peer));
    reportClients();
  }
}

void MonitorWorker::onText(Client& c, const QString& text) {
  const QJsonObject o = QJsonDocument::fromJson(text.toUtf8()).object();
  const QString op = o.value("op").toString();
  if (op == "subscribe") {
    for (const QJsonValue& v : o.value("subscriptions").toArray()) {
      const QJsonObject sub = v.toObject();
      const int channel = sub.value("channelId").toInt(-1);
      const double id = sub.value("id").toDouble(-1);
      if (channel < kJoints || channel > kRobot || id < 0 || id > 4294967295.0) {
        status(c, 2, "subscribe: no channel " + QString::number(channel));
        continue;
      }
      c.subscriptions[static_cast<quint32>(id)] = channel;
      if (channel == kRobot)
        send(c, kRobot, nowNs(), m_urdf);  // the URDF at once (it does not change)
    }
    reportClients();
  } else if (op == "unsubscribe") {
    for (const QJsonValue& v : o.value("subscriptionIds").toArray())
      c.subscriptions.erase(static_cast<quint32>(v.toDouble()));
    reportClients();
  } else {
    refuse(c, op.isEmpty() ? QStringLiteral("a message that is not JSON with an op")
                           : "\"" + op + "\"");
  }
}

void MonitorWorker::refuse(Client& c, const QString& what) {
  status(c, 2, "refused: this monitor is read-only (" + what + ")");
  emit message(tr("Monitor: refused %1 from %2 (read-only)")
                           .arg(what, c.socket->peerAddress().toString() + ":" +
                                          QString::number(c.socket->peerPort())));
}

void MonitorWorker::status(Client& c, int level, const QString& message) {
  c.socket->sendTextMessage(
      compact(QJsonObject{{"op", "status"}, {"level", level}, {"message", message}}));
}

void MonitorWorker::send(Client& c, int channel, std::uint64_t t_ns, const std::string& payload) {
  for (const auto& [sub, ch] : c.subscriptions) {
    if (ch != channel) continue;
    QByteArray frame(1 + 4 + 8, '\0');
    frame[0] = 1;  // message data
    for (int k = 0; k < 4; ++k) frame[1 + k] = static_cast<char>((sub >> (8 * k)) & 0xFF);
    for (int k = 0; k < 8; ++k) frame[5 + k] = static_cast<char>((t_ns >> (8 * k)) & 0xFF);
    frame.append(payload.data(), static_cast<qsizetype>(payload.size()));
    c.queue.push_back(std::move(frame));
    // A slow client loses its oldest messages: its queue never grows past client_queue.
    while (static_cast<int>(c.queue.size()) > m_options.client_queue) {
      c.queue.pop_front();
      ++c.dropped;
    }
  }
  pump(c);
}

void MonitorWorker::pump(Client& c) {
  while (!c.queue.empty() && c.in_flight < kMonitorMaxInFlightBytes) {
    const QByteArray frame = std::move(c.queue.front());
    c.queue.pop_front();
    c.in_flight += c.socket->sendBinaryMessage(frame);
    ++c.sent;
  }
}

void MonitorWorker::publish() {
  runtime::ArmSnapshot s;
  {
    std::lock_guard lock(m_box.mutex);
    m_box.wake_pending = false;
    if (!m_box.fresh) return;
    m_box.fresh = false;
    s = m_box.latest;
  }
  if (m_clients.empty() || s.t_s == m_last_t || s.angles_rad.size() != m_arm.angles()) return;
  m_last_t = s.t_s;
  const std::uint64_t t = nowNs();
  const int n = static_cast<int>(s.angles_rad.size()), c = static_cast<int>(s.eps_m.size());
  auto begin = [&](Out& o) -> Out& {
    m_buf.clear();
    return o.open('{').key("timestamp").time(t).key("t_s").num(s.t_s);
  };
  auto toAll = [&](int channel) {
    for (auto& cl : m_clients) send(*cl, channel, t, m_buf);
  };
  {
    Out o(m_buf);
    begin(o)
        .key("desired_rad")
        .quantities(s.desired_rad, n)
        .key("measured_rad")
        .quantities(s.angles_rad, n)
        .close('}');
    toAll(kJoints);
  }
  {
    Out o(m_buf);
    std::string roles;
    for (control::CableRole r : s.roles) roles += r == control::CableRole::kFollower ? 'F' : 'P';
    begin(o)
        .key("motor_m")
        .quantities(s.motor_m, c)
        .key("eps_m")
        .quantities(s.eps_m, c)
        .key("role")
        .str(roles);
    o.key("tension_N").quantities(s.tension_N, static_cast<int>(s.tension_N.size())).close('}');
    toAll(kCables);
  }
  model::forwardKinematics(m_arm, s.angles_rad, s.feed_m, m_pose);
  {
    Out o(m_buf);
    record::tipFields(begin(o), m_pose, s.tip_m, s.feed_m).close('}');
    toAll(kTip);
  }
  {
    Out o(m_buf);
    begin(o).key("state").str(runtime::stateName(s.state)).key("loop").open('{');
    o.key("cycles").integer(s.loop.cycles).key("overruns").integer(s.loop.overruns);
    o.key("achieved_rate_hz")
        .num(s.loop.achieved_rate_hz)
        .key("jitter_p99_s")
        .num(s.loop.jitter_p99_s);
    o.key("jitter_max_s")
        .num(s.loop.jitter_max_s)
        .close('}')
        .key("fault")
        .str(s.fault.text.data())
        .close('}');
    toAll(kState);
  }
  if (s.t_s - m_last_scene_t >= 1.0 / record::kSceneHz - 1e-9) {
    record::sceneMessage(m_buf, m_arm, m_pose, s.eps_m.data(), c, t);
    toAll(kScene);
    m_last_scene_t = s.t_s;
  }
}

void MonitorWorker::publishEvent(const QString& text, int level) {
  const std::uint64_t t = nowNs();
  record::logMessage(m_buf, t, level, text.toStdString());
  for (auto& cl : m_clients) send(*cl, kEvents, t, m_buf);
}

void MonitorWorker::drop(QWebSocket* socket) {
  for (auto it = m_clients.begin(); it != m_clients.end(); ++it)
    if ((*it)->socket == socket) {
      emit message(
          tr("Monitor: %1 left (%2 messages sent, %3 dropped)")
              .arg(socket->peerAddress().toString() + ":" + QString::number(socket->peerPort()))
              .arg((*it)->sent)
              .arg((*it)->dropped));
      m_clients.erase(it);
      socket->deleteLater();
      reportClients();
      return;
    }
}

void MonitorWorker::reportClients() {
  QList<ClientInfo> list;
  for (const auto& c : m_clients)
    list.append({c->socket->peerAddress().toString() + ":" + QString::number(c->socket->peerPort()),
                 static_cast<int>(c->subscriptions.size()), c->sent, c->dropped});
  {
    std::lock_guard lock(m_box.mutex);
    m_box.clients = list;
  }
  emit clientsChanged();
}

}  // namespace cdhm::monitor
