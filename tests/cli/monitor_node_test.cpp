// The console's live monitor (core/monitor, docs/monitor.md) against an independent client from the
// npm registry: @foxglove/ws-protocol's FoxgloveClient over `ws` under Node
// (tests/node/check_monitor.mjs), the console running offscreen as a process with --monitor.

#include <gtest/gtest.h>

#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QThread>

#include "tests/support/run_program.h"

namespace {

const QString kNodeDir = QStringLiteral(CDHM_SOURCE_DIR "/tests/node");
const QString kToken = QStringLiteral("monitor-test-token-1");

// cdhm-console offscreen running the sine, serving on a free loopback port.
struct Console {
  QTemporaryDir dir;
  QProcess process;
  QString url;
  explicit Console(QStringList extra = {}) {
    QFile token(dir.filePath("token"));
    EXPECT_TRUE(token.open(QIODevice::WriteOnly));
    token.write(kToken.toUtf8() + "\n");
    token.close();
    process.setProcessEnvironment(cdhm::test::programEnvironment(dir.path()));
    process.start(cdhm::test::programPath("cdhm-console"),
                  QStringList{"--run", "--preset", "sine", "--monitor", "127.0.0.1:0",
                              "--monitor-token-file", dir.filePath("token")} +
                      extra);
    const QRegularExpression line("monitor on (wss?://127\\.0\\.0\\.1:\\d+)/");
    QByteArray err;
    for (int k = 0; k < 600 && url.isEmpty(); ++k) {
      process.waitForReadyRead(100);
      err += process.readAllStandardError();
      if (const auto m = line.match(QString::fromUtf8(err)); m.hasMatch()) url = m.captured(1);
      if (process.state() == QProcess::NotRunning) break;
    }
    EXPECT_FALSE(url.isEmpty()) << err.toStdString();
    QThread::msleep(1500);  // pretensioned and running
  }
  ~Console() {
    process.terminate();
    if (!process.waitForFinished(10000)) process.kill();
  }
  long rssKb() const {
    QFile f(QString("/proc/%1/status").arg(process.processId()));
    if (!f.open(QIODevice::ReadOnly)) return -1;
    for (const QByteArray& l : f.readAll().split('\n'))
      if (l.startsWith("VmRSS:")) return l.mid(6).trimmed().split(' ').front().toLong();
    return -1;
  }
};

QJsonObject runClient(const QStringList& args) {
  if (!QFileInfo::exists(kNodeDir + "/node_modules/@foxglove/ws-protocol")) {
    ADD_FAILURE() << "tests/node/node_modules has no @foxglove/ws-protocol: run scripts/setup.sh";
    return {};
  }
  QProcess node;
  node.start("node", QStringList{kNodeDir + "/check_monitor.mjs"} + args);
  if (!node.waitForFinished(120000)) node.kill();
  const QByteArray out = node.readAllStandardOutput(), err = node.readAllStandardError();
  EXPECT_EQ(node.exitCode(), 0) << err.toStdString() << out.toStdString();
  return QJsonDocument::fromJson(out).object();
}

TEST(MonitorNode, RefusesWithoutTheTokenServesReadOnlyAndRefusesEveryWrite) {
  Console console;
  ASSERT_FALSE(console.url.isEmpty());
  const QJsonObject r = runClient({console.url + "/", kToken});
  ASSERT_FALSE(r.isEmpty());
  // Without the token, and with another: closed (1008) before any message.
  EXPECT_EQ(r["refused"]["none"]["code"].toInt(), 1008);
  EXPECT_EQ(r["refused"]["wrong"]["code"].toInt(), 1008);
  EXPECT_TRUE(r["capabilities"].toArray().isEmpty());
  EXPECT_TRUE(r["topics"].toArray().contains("/arm/joints"));
  EXPECT_TRUE(r["topics"].toArray().contains("/arm/scene"));
  // Messages at the snapshot rate (30 Hz; at least a third of it on a loaded machine).
  EXPECT_GE(r["rate_hz"].toDouble(), 10) << QJsonDocument(r).toJson().toStdString();
  EXPECT_LE(r["rate_hz"].toDouble(), 36);  // 30 Hz, and the messages queued when the window opened
  // The console's state: the sine running, before and after the refusals, the loop going on.
  EXPECT_EQ(r["before"]["state"].toString(), "Running");
  EXPECT_EQ(r["after"]["state"].toString(), "Running");
  EXPECT_GT(r["after"]["cycles"].toDouble(), r["before"]["cycles"].toDouble());
  EXPECT_EQ(r["refusals"].toArray().size(), 4);
  EXPECT_EQ(r["counts"]["/robot_description"].toInt(), 1);
}

// --monitor-clients 3: a fourth client is refused, naming why.
TEST(MonitorNode, AClientBeyondTheMostIsRefused) {
  Console console({"--monitor-clients", "3"});
  const QJsonObject r = runClient({console.url + "/", kToken, "--max", "3"});
  ASSERT_FALSE(r.isEmpty());
  EXPECT_EQ(r["refused"]["code"].toInt(), 1008);
  EXPECT_TRUE(r["refused"]["reason"].toString().contains("3 clients already watching"))
      << r["refused"]["reason"].toString().toStdString();
}

// wss:// with a certificate and key (a self-signed one made here by openssl).
TEST(MonitorNode, ServesOverTlsWithACertificate) {
  QTemporaryDir keys;
  QProcess openssl;
  openssl.start("openssl", {"req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout",
                            keys.filePath("key.pem"), "-out", keys.filePath("cert.pem"), "-days",
                            "2", "-subj", "/CN=localhost"});
  ASSERT_TRUE(openssl.waitForFinished(60000));
  ASSERT_EQ(openssl.exitCode(), 0) << openssl.readAllStandardError().toStdString();
  Console console(
      {"--monitor-cert", keys.filePath("cert.pem"), "--monitor-key", keys.filePath("key.pem")});
  ASSERT_TRUE(console.url.startsWith("wss://")) << console.url.toStdString();
  const QJsonObject r = runClient({console.url + "/", kToken});
  ASSERT_FALSE(r.isEmpty());
  EXPECT_EQ(r["refused"]["wrong"]["code"].toInt(), 1008);
  EXPECT_TRUE(r["capabilities"].toArray().isEmpty());
  EXPECT_GT(r["counts"]["/arm/joints"].toInt(), 0);
  EXPECT_EQ(r["after"]["state"].toString(), "Running");
}

TEST(MonitorNode, TwentyClientsOneNeverReadingLeaveTheLoopAndMemoryAlone) {
  Console console;
  ASSERT_FALSE(console.url.isEmpty());
  const QJsonObject quiet = runClient({console.url + "/", kToken, "--load", "1", "4"});
  const long rss0 = console.rssKb();
  const QJsonObject loaded = runClient({console.url + "/", kToken, "--load", "20", "8"});
  const long rss1 = console.rssKb();
  ASSERT_FALSE(loaded.isEmpty());
  const QJsonArray counts = loaded["counts"].toArray();
  ASSERT_EQ(counts.size(), 20);
  for (int k = 0; k < 19; ++k)
    EXPECT_GT(counts[k].toInt(), 8 * 4 * 10) << "client " << k;  // ≥ 10 Hz on 4 topics
  EXPECT_EQ(counts[19].toInt(), 0);
  // The stalled client's messages are dropped, oldest first: memory stays bounded.
  EXPECT_LT(rss1 - rss0, 32 * 1024) << rss0 << " → " << rss1 << " kB";
  // The loop: its rate and its deadline kept with twenty watchers.
  EXPECT_EQ(loaded["state"].toString(), "Running");
  EXPECT_NEAR(loaded["loop"]["achieved_rate_hz"].toDouble(), 100, 1);
  EXPECT_LT(loaded["loop"]["jitter_p99_s"].toDouble(), 1e-3);
  EXPECT_EQ(loaded["loop"]["overruns"].toDouble(), quiet["loop"]["overruns"].toDouble());
  std::printf("monitor load: quiet %s\nmonitor load: 20 clients %s\nrss %ld -> %ld kB\n",
              QJsonDocument(quiet["loop"].toObject()).toJson(QJsonDocument::Compact).constData(),
              QJsonDocument(loaded["loop"].toObject()).toJson(QJsonDocument::Compact).constData(),
              rss0, rss1);
}

}  // namespace
