#pragma once
// One simulated second for the benchmarks (sim_bench.cpp, scaling_bench.cpp): 100 control cycles
// of 10 ms, setpoints in, physics, sensors out, a cable's setpoint creeping so the servo works.

#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "core/sim/arm_simulator.h"

namespace cdhm::bench {

class SimulatedSecond {
 public:
  explicit SimulatedSecond(cdhm::sim::ArmSimulator& sim)
      : m_sim(sim), m_setpoint(sim.model().cables()), m_counts(sim.model().angles()) {
    sim.motorPositions(m_setpoint);
  }
  void run() {
    for (int cycle = 0; cycle < 100; ++cycle) {
      m_setpoint[0] += 1e-6;
      m_sim.setMotorSetpoints(m_setpoint);
      m_t += 0.01;
      m_sim.advanceTo(m_t);
      m_sim.sampleSensors(m_counts);
    }
    benchmark::DoNotOptimize(m_counts.data());
  }

 private:
  cdhm::sim::ArmSimulator& m_sim;
  Eigen::VectorXd m_setpoint;
  Eigen::VectorXi m_counts;
  double m_t = 0;
};

}  // namespace cdhm::bench
