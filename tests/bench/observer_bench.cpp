// One update of the state observer (core/observer/observer.h, docs/observer.md), every control
// cycle: fusion, kinematics and Jacobian at the fused angles, tensions, the momentum residual and,
// where the residual is beyond its noise, the whitened comparison of every hypothesis (12 links,
// 36 cables, 24 sensors). Goal (issue 30): ≤ 50 µs per cycle.

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/observer/observer.h"
#include "core/runtime/control_cycle.h"
#include "core/sim/simulated_arm.h"
#include "tests/support/test_arm.h"

namespace {

// What the observer is given each cycle: the sensors' angles and the motors.
struct Cycle {
  Eigen::VectorXd angles, motors;
};

// The simulated arm pretensioned, latched and stepping joint 1 by 5°: 300 cycles of its readings
// (made once, outside the timing), and the latch.
struct Recorded {
  Eigen::VectorXd theta0, motor0, tension0;
  std::vector<Cycle> cycles;
  Recorded() {
    const auto& arm = cdhm::test::defaultArm();
    cdhm::sim::SimulatedArm hw(arm);
    cdhm::runtime::ControlCycle cycle(arm, hw);
    std::string error;
    cycle.connect(error);
    const double dt = 1.0 / arm.controller.rate_hz;
    long k = 0;
    cycle.step(0, dt);
    ++k;
    cycle.beginPretension();
    while (cycle.state() == cdhm::runtime::State::kPretensioning) cycle.step(dt * k++, dt);
    theta0 = cycle.reading().angles_rad;
    motor0 = cycle.reading().motor_m;
    tension0 = cycle.reading().tension_N;
    cycle.start();
    Eigen::VectorXd desired = Eigen::VectorXd::Zero(arm.angles());
    desired[0] = 5.0 * 3.14159265358979323846 / 180.0;
    cycle.setDesired(desired);
    for (int c = 0; c < 300; ++c) {
      cycle.step(dt * k++, dt);
      cycles.push_back({cycle.reading().angles_rad, cycle.reading().motor_m});
    }
  }
};

const Recorded& recorded() {
  static const Recorded r;
  return r;
}

// The recorded step, replayed (re-latched at each pass): the quiet cycles and the motion's.
void BM_ObserverUpdate(benchmark::State& state) {
  const auto& arm = cdhm::test::defaultArm();
  const Recorded& r = recorded();
  cdhm::observer::Observer obs(arm, arm.observer);
  const double dt = 1.0 / arm.controller.rate_hz;
  std::size_t i = 0;
  double t = 0;
  long deciding = 0, updates = 0;
  for (auto _ : state) {
    if (i == 0) {
      state.PauseTiming();
      obs.latch(r.theta0, r.motor0, r.tension0);
      state.ResumeTiming();
    }
    obs.update(t, dt, r.cycles[i].angles, r.cycles[i].motors, 0.0, nullptr);
    deciding += obs.estimate().chi2 >= arm.angles() + 30.0;
    ++updates;
    benchmark::DoNotOptimize(obs.estimate().ext_torque_Nm.data());
    t += dt;
    i = (i + 1) % r.cycles.size();
  }
  state.counters["deciding_share"] = updates ? static_cast<double>(deciding) / updates : 0.0;
}
BENCHMARK(BM_ObserverUpdate);

// The worst cycle: motors that move against sensors that do not, so that every cycle's residual
// is beyond its noise and every hypothesis is compared (the allocation test's inputs).
void BM_ObserverUpdateDeciding(benchmark::State& state) {
  const auto& arm = cdhm::test::defaultArm();
  cdhm::observer::Observer obs(arm, arm.observer);
  Eigen::VectorXd q(arm.angles());
  for (int k = 0; k < q.size(); ++k) q[k] = 0.3 * std::sin(1.7 * k + 0.4);
  Eigen::VectorXd sensors = q, motors = Eigen::VectorXd::Zero(arm.cables());
  obs.latch(q, motors, Eigen::VectorXd::Constant(arm.cables(), 50.0));
  long c = 0, deciding = 0;
  for (auto _ : state) {
    ++c;
    for (int j = 0; j < arm.cables(); ++j) motors[j] += 1e-5 * std::sin(0.1 * c + j);
    for (int k = 0; k < arm.angles(); ++k) sensors[k] = q[k] + 1e-4 * std::cos(0.3 * c + k);
    obs.update(0.01 * c, 0.01, sensors, motors, 0.0, nullptr);
    deciding += obs.estimate().chi2 >= arm.angles() + 30.0;
    benchmark::DoNotOptimize(obs.estimate().ext_torque_Nm.data());
  }
  state.counters["deciding_share"] = c ? static_cast<double>(deciding) / c : 0.0;
}
BENCHMARK(BM_ObserverUpdateDeciding);

}  // namespace
