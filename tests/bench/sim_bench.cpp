// The simulated arm: one simulated second of the full arm at 1 kHz physics (goal: ≥ 20× real time,
// i.e. ≤ 50 ms per simulated second on the 2-core development machine).

#include <benchmark/benchmark.h>

#include "core/sim/arm_simulator.h"
#include "tests/bench/simulated_second.h"
#include "tests/support/test_arm.h"

namespace {

void BM_SimulatedSecond(benchmark::State& state) {
  cdhm::sim::ArmSimulator sim(cdhm::test::defaultArm());
  cdhm::bench::SimulatedSecond second(sim);
  for (auto _ : state) second.run();
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatedSecond)->Unit(benchmark::kMillisecond);

}  // namespace
