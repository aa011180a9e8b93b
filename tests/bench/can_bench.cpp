// The console's latency over virtualcan: from the last feedback frame of a cycle (as the CAN I/O
// thread takes it from the device) to the last setpoint frame of that cycle handed to the device,
// with cdhm-armsim as a separate process and the real control cycle at 100 Hz (goal: ≤ 1 ms).

#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QProcess>
#include <QTcpServer>
#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "core/can/can_bus.h"
#include "core/can/can_transport.h"
#include "core/io/arm_file.h"
#include "core/can/can_arm.h"
#include "core/runtime/control_cycle.h"
#include "tests/bench/bench_app.h"

namespace {

using namespace cdhm;

void BM_CanFeedbackToSetpoint(benchmark::State& state) {
  bench::app();  // the event loop QtCanTransport and QProcess need
  can::quietCanPluginLogging();
  const io::ArmFile f =
      io::loadArmFileWithBusMap(std::string(CDHM_RESOURCE_DIR) + "/arms/sjtu-cdhm12.json");
  for (auto _ : state) {
    // The simulated arm's nodes in their own process, on a bus of their own.
    QTcpServer probe;
    probe.listen(QHostAddress::LocalHost, 0);
    const std::string base = "tcp://127.0.0.1:" + std::to_string(probe.serverPort());
    probe.close();
    const std::string spec = "virtualcan:" + base + "/can0," + base + "/can1";
    QProcess sim;
    sim.setProcessChannelMode(QProcess::MergedChannels);
    sim.start(QString(CDHM_BIN_DIR) + "/cdhm-armsim", {"--can", QString::fromStdString(spec)});
    QByteArray said;
    while (!said.contains("ready") && sim.waitForReadyRead(10000)) said += sim.readAll();
    if (!said.contains("ready")) {
      state.SkipWithError("cdhm-armsim did not start");
      return;
    }
    can::BusLayout layout;
    std::string error;
    can::parseBusLayout(spec, *f.bus_map, layout, error);
    can::QtCanTransport::Options t;
    t.plugin = layout.plugin;
    t.interfaces = layout.interfaces;
    can::CanArm arm(f.model, *f.bus_map, layout, std::make_unique<can::QtCanTransport>(t), {.home_feed = true});
    runtime::ControlCycle cycle(f.model, arm);
    if (!cycle.connect(error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    // 5 s at 100 Hz, latched as found, joint 1 stepping to 5°: the controller works every cycle.
    const double dt = 0.01;
    Eigen::VectorXd desired = Eigen::VectorXd::Zero(f.model.angles());
    std::vector<double> latency;
    const auto start = std::chrono::steady_clock::now();
    for (long k = 0; k < 500; ++k) {
      std::this_thread::sleep_until(start + std::chrono::microseconds(10000 * k));
      if (k == 1) cycle.latchWithoutPretension();
      if (k == 3) cycle.start();
      if (k == 50) desired[0] = 5.0 * 3.14159265358979 / 180;
      cycle.setDesired(desired);
      cycle.step(k * dt, dt);
      if (k > 3 && arm.lastFeedbackToSetpointUs() >= 0)
        latency.push_back(arm.lastFeedbackToSetpointUs());
    }
    arm.disconnect();
    sim.terminate();
    sim.waitForFinished(5000);
    std::sort(latency.begin(), latency.end());
    auto at = [&](double q) {
      return latency.empty() ? 0.0 : latency[static_cast<std::size_t>(q * (latency.size() - 1))];
    };
    state.counters["latency_p50_us"] = at(0.5);
    state.counters["latency_p99_us"] = at(0.99);
    state.counters["latency_max_us"] = latency.empty() ? 0.0 : latency.back();
    state.counters["cycles"] = static_cast<double>(latency.size());
    state.counters["missed"] = static_cast<double>(arm.counters().missed);
    state.counters["faulted"] = arm.fault().active() ? 1 : 0;
  }
}
BENCHMARK(BM_CanFeedbackToSetpoint)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
