// The simulated arm: one simulated second of the full arm at 1 kHz physics (goal: ≥ 20× real time,
// i.e. ≤ 50 ms per simulated second on the 2-core development machine).

#include <benchmark/benchmark.h>

#include "core/sim/arm_simulator.h"
#include "tests/support/test_arm.h"

namespace {

void BM_SimulatedSecond(benchmark::State& state) {
  cdhm::sim::ArmSimulator sim(cdhm::test::defaultArm());
  const auto& arm = sim.model();
  Eigen::VectorXd sp(arm.cables());
  Eigen::VectorXi counts(arm.angles());
  sim.motorPositions(sp);
  double t = 0;
  for (auto _ : state) {
    // 100 control cycles of 10 ms: setpoints in, physics, sensors out.
    for (int cycle = 0; cycle < 100; ++cycle) {
      sp[0] += 1e-6;
      sim.setMotorSetpoints(sp);
      t += 0.01;
      sim.advanceTo(t);
      sim.sampleSensors(counts);
    }
    benchmark::DoNotOptimize(counts.data());
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatedSecond)->Unit(benchmark::kMillisecond);

}  // namespace
