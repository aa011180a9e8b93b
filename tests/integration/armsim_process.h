#pragma once
// The integration tests' two sides: cdhm-armsim as a separate process hosting a virtualcan bus on a
// port of its own (so that parallel test runs and other users of virtualcan do not meet), and the
// console side (CanArm on QtCanTransport) in the test process, cycling in real time.

#include <gtest/gtest.h>

#include <QProcess>
#include <QStringList>
#include <QTcpServer>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "core/can/can_transport.h"
#include "tests/support/test_arm.h"
#include "core/can/interface_spec.h"
#include "core/io/arm_file.h"
#include "core/can/can_arm.h"
#include "core/runtime/control_cycle.h"

namespace cdhm::test {

inline QString binPath(const char* name) { return QString(CDHM_BIN_DIR) + "/" + name; }

/// A TCP port nobody listens on now.
inline int freePort() {
  QTcpServer s;
  EXPECT_TRUE(s.listen(QHostAddress::LocalHost, 0));
  return s.serverPort();
}

inline const io::ArmFile& shippedArm() {
  static const io::ArmFile f =
      io::loadArmFileWithBusMap(resourcePath("arms/sjtu-cdhm12.json"));
  return f;
}

/// cdhm-armsim on virtualcan channels can0 and can1 of 127.0.0.1:port.
class Armsim {
 public:
  Armsim() : m_port(freePort()) {}
  ~Armsim() { stop(); }

  /// The --can / --hardware argument for this bus.
  std::string spec() const {
    const std::string base = "tcp://127.0.0.1:" + std::to_string(m_port);
    return "virtualcan:" + base + "/can0," + base + "/can1";
  }
  /// Starts it with `extra` arguments and waits for its "ready" line.
  bool start(const QStringList& extra = {}) {
    m_process.setProcessChannelMode(QProcess::MergedChannels);
    m_process.start(binPath("cdhm-armsim"),
                    QStringList{"--can", QString::fromStdString(spec()), "--exit-with-parent"} + extra);
    if (!m_process.waitForStarted(10000)) return false;
    return waitFor("cdhm-armsim: ready", 15000);
  }
  /// Waits until a line of its output contains `text`.
  bool waitFor(const QString& text, int timeout_ms) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < until) {
      if (m_output.contains(text)) return true;
      if (m_process.state() == QProcess::NotRunning) {
        m_output += QString::fromUtf8(m_process.readAll());
        return m_output.contains(text);
      }
      m_process.waitForReadyRead(50);
      m_output += QString::fromUtf8(m_process.readAll());
    }
    return m_output.contains(text);
  }
  /// SIGTERM, then what it printed.
  QString stop() {
    if (m_process.state() != QProcess::NotRunning) {
      m_process.terminate();
      if (!m_process.waitForFinished(5000)) m_process.kill();
      m_process.waitForFinished(2000);
    }
    m_output += QString::fromUtf8(m_process.readAll());
    return m_output;
  }
  const QString& output() const { return m_output; }
  int port() const { return m_port; }

 private:
  int m_port;
  QProcess m_process;
  QString m_output;
};

/// The console side: CanArm on QtCanTransport for the shipped arm on `spec`, in a control cycle.
struct Console {
  explicit Console(const std::string& spec, const std::string& log_path = {},
                   double rate_hz = 100, can::DriveMode mode = can::DriveMode::kPosition) {
    const io::ArmFile& f = shippedArm();
    arm = f.model;
    std::string error;
    EXPECT_TRUE(can::parseBusLayout(spec, *f.bus_map, layout, error)) << error;
    can::QtCanTransport::Options t;
    t.plugin = layout.plugin;
    t.interfaces = layout.interfaces;
    t.log_path = log_path;
    auto transport = std::make_unique<can::QtCanTransport>(t);
    qt = transport.get();
    can::CanArmOptions o;
    o.rate_hz = rate_hz;
    o.home_feed = true;  // cdhm-armsim's feed counts from 0 at power-on
    can::BusMap map = *f.bus_map;  // CanArm keeps a copy
    map.drive_mode = mode;
    can_arm = std::make_unique<can::CanArm>(arm, map, layout, std::move(transport), o);
    cycle = std::make_unique<runtime::ControlCycle>(arm, *can_arm);
    period_s = 1.0 / rate_hz;
  }
  /// Connects, latches the arm as found and starts holding the latched angles (`run`), or only
  /// connects: every motor then holds where the first reading found it.
  bool start(std::string& error, bool run = true) {
    if (!cycle->connect(error)) return false;
    if (!run) {
      m_start = std::chrono::steady_clock::now();
      step();
      return cycle->state() == runtime::State::kConnected;
    }
    m_start = std::chrono::steady_clock::now();
    step();
    cycle->latchWithoutPretension();
    step();
    return cycle->start();
  }
  /// One cycle at its slot of the steady clock (late slots are skipped, as the runner does).
  void step() {
    using namespace std::chrono;
    auto slot = m_start + duration_cast<steady_clock::duration>(duration<double>(m_k * period_s));
    if (steady_clock::now() >
        slot + duration_cast<steady_clock::duration>(duration<double>(period_s))) {
      m_k = static_cast<long>(duration<double>(steady_clock::now() - m_start).count() / period_s);
      slot = m_start + duration_cast<steady_clock::duration>(duration<double>(m_k * period_s));
    }
    std::this_thread::sleep_until(slot);
    cycle->step(m_k * period_s, period_s);
    ++m_k;
  }
  /// Runs until SYNC number `sync` has been sent and handled; returns the SYNC at which the control
  /// cycle entered Fault (0 if it did not).
  std::uint64_t runUntilSync(std::uint64_t sync) {
    while (can_arm->syncCount() < sync) {
      const bool was_fault = cycle->state() == runtime::State::kFault;
      step();
      if (!was_fault && cycle->state() == runtime::State::kFault && fault_sync == 0)
        fault_sync = can_arm->syncCount();
    }
    return fault_sync;
  }

  model::ArmModel arm;
  can::BusLayout layout;
  can::QtCanTransport* qt = nullptr;
  std::unique_ptr<can::CanArm> can_arm;
  std::unique_ptr<runtime::ControlCycle> cycle;
  double period_s = 0.01;
  std::uint64_t fault_sync = 0;

 private:
  std::chrono::steady_clock::time_point m_start;
  long m_k = 0;
};

}  // namespace cdhm::test
