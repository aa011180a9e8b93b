// One controller update for all 12 joints and 36 cables (goal ≤ 10 µs: ≤ 1 % of a 1 kHz period).

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "core/control/cable_controller.h"
#include "tests/support/test_arm.h"

namespace {

void controllerUpdate(benchmark::State& state, cdhm::model::ControllerType type) {
  const auto& arm = cdhm::test::defaultArm();
  cdhm::model::ControllerParams params = arm.controller;
  params.type = type;
  cdhm::control::CableController c(arm, params);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Eigen::VectorXd q(arm.angles()), d(arm.angles()), m = Eigen::VectorXd::Zero(arm.cables());
  for (int k = 0; k < arm.angles(); ++k) {
    q[k] = u(rng);
    d[k] = u(rng);
  }
  c.latch(Eigen::VectorXd::Zero(arm.angles()), m);
  for (auto _ : state) {
    c.update(0.001, q, d, m);
    benchmark::DoNotOptimize(c.setpoints().data());
  }
}
BENCHMARK_CAPTURE(controllerUpdate, puller_follower, cdhm::model::ControllerType::kPullerFollower);
BENCHMARK_CAPTURE(controllerUpdate, puller_follower_ff, cdhm::model::ControllerType::kPullerFollowerFf);

// The same with a target that moves every cycle (every joint on a 2 s sine of ±10° at 1 kHz): the
// reference moves, so its path Jacobian and every cable norm are computed each cycle (the update
// above reaches its constant target and holds, as the arm does most of the time).
void controllerUpdateMoving(benchmark::State& state, cdhm::model::ControllerType type) {
  const auto& arm = cdhm::test::defaultArm();
  cdhm::model::ControllerParams params = arm.controller;
  params.type = type;
  cdhm::control::CableController c(arm, params);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(arm.angles()), d(arm.angles()), m = Eigen::VectorXd::Zero(arm.cables());
  c.latch(q, m);
  long k = 0;
  for (auto _ : state) {
    d.setConstant(0.1745 * std::sin(2.0 * 3.14159265358979 * 0.5 * 0.001 * static_cast<double>(k++)));
    q = 0.9 * d;
    c.update(0.001, q, d, m);
    benchmark::DoNotOptimize(c.setpoints().data());
  }
}
BENCHMARK_CAPTURE(controllerUpdateMoving, puller_follower_ff, cdhm::model::ControllerType::kPullerFollowerFf);

}  // namespace
