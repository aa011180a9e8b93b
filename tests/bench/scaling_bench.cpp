// Cost against the number of joints N (issue 31, docs/performance.md "Cost against N"): arms of the
// family 1.8 m long like the paper's, N = 6, 12, 24, 36 (the shipped file with N joints, tubes of
// 1.8/N − 2h, links of 1.2 kg/N, a pretension the loader accepts): the path Jacobian, each
// controller's update, the observer's update, one simulated second. scripts/scaling.sh fits the
// exponents.

#include <benchmark/benchmark.h>

#include <QJsonObject>
#include <cmath>
#include <map>
#include <random>

#include "core/control/cable_controller.h"
#include "core/model/kinematics.h"
#include "core/observer/observer.h"
#include "core/sim/arm_simulator.h"
#include "tests/bench/simulated_second.h"
#include "tests/support/edited_arm.h"

namespace {

const cdhm::model::ArmModel& familyArm(int joints) {
  static std::map<int, cdhm::model::ArmModel> arms;
  auto it = arms.find(joints);
  if (it != arms.end()) return it->second;
  // Pretension within the chain's buckling margin and above what holding it takes (docs/arms.md).
  const double pretension = joints <= 6 ? 70.0 : joints <= 12 ? 50.0 : joints <= 24 ? 30.0 : 20.0;
  const cdhm::model::ArmModel arm = cdhm::test::editedArm([&](QJsonObject& root) {
    cdhm::test::makeFamilyArm(root, joints, 1.8 / joints - 0.03, 1.2 / joints);
    cdhm::test::setArmField(root, "cables", "pretension_N", pretension);
    cdhm::test::setArmField(root, "controller", "ff_min_tension_N", std::min(15.0, 0.3 * pretension));
  });
  return arms.emplace(joints, arm).first->second;
}

Eigen::VectorXd someAngles(int n, unsigned seed, double amplitude) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Eigen::VectorXd q(n);
  for (int k = 0; k < n; ++k) q[k] = u(rng);
  return q;
}

void BM_ScalingPathJacobian(benchmark::State& state) {
  const auto& arm = familyArm(static_cast<int>(state.range(0)));
  const Eigen::VectorXd q = someAngles(arm.angles(), 1, 0.5);
  Eigen::VectorXd L(arm.cables());
  Eigen::MatrixXd J(arm.cables(), arm.angles());
  for (auto _ : state) {
    cdhm::model::cablePathJacobian(arm, q, L, J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_ScalingPathJacobian)->Arg(6)->Arg(12)->Arg(24)->Arg(36);

// The target moving every cycle (each joint on a 2 s sine of ±10°), as controllerUpdateMoving.
void scalingController(benchmark::State& state, cdhm::model::ControllerType type) {
  const auto& arm = familyArm(static_cast<int>(state.range(0)));
  cdhm::model::ControllerParams params = arm.controller;
  params.type = type;
  cdhm::control::CableController c(arm, params);
  const Eigen::VectorXd q = someAngles(arm.angles(), 1, 0.1);
  Eigen::VectorXd d(arm.angles()), m = Eigen::VectorXd::Zero(arm.cables());
  c.latch(Eigen::VectorXd::Zero(arm.angles()), m);
  long k = 0;
  for (auto _ : state) {
    const double phase = 2.0 * 3.14159265358979323846 * 0.5 * 0.001 * static_cast<double>(++k);
    for (int a = 0; a < arm.angles(); ++a) d[a] = 0.1745 * std::sin(phase + 0.3 * a);
    c.update(0.001, q, d, m);
    benchmark::DoNotOptimize(c.setpoints().data());
  }
}
BENCHMARK_CAPTURE(scalingController, puller_follower, cdhm::model::ControllerType::kPullerFollower)->Arg(6)->Arg(12)->Arg(24)->Arg(36);
BENCHMARK_CAPTURE(scalingController, puller_follower_ff, cdhm::model::ControllerType::kPullerFollowerFf)
    ->Arg(6)->Arg(12)->Arg(24)->Arg(36);

// The observer's update on quiet readings (the arm holding a pose, sensor noise of a count): the
// cost of every cycle that decides nothing.
void BM_ScalingObserver(benchmark::State& state) {
  const auto& arm = familyArm(static_cast<int>(state.range(0)));
  cdhm::observer::Observer obs(arm, arm.observer);
  const Eigen::VectorXd q = someAngles(arm.angles(), 2, 0.1);
  Eigen::VectorXd sensors = q, motors = Eigen::VectorXd::Zero(arm.cables());
  obs.latch(q, motors, Eigen::VectorXd::Constant(arm.cables(), arm.cable.pretension_N));
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02 * 3.14159265358979323846 / 180.0);
  long c = 0;
  for (auto _ : state) {
    ++c;
    state.PauseTiming();
    for (int a = 0; a < arm.angles(); ++a) sensors[a] = q[a] + noise(rng);
    state.ResumeTiming();
    obs.update(0.01 * static_cast<double>(c), 0.01, sensors, motors, 0.0, nullptr);
    benchmark::DoNotOptimize(obs.estimate().ext_torque_Nm.data());
  }
}
BENCHMARK(BM_ScalingObserver)->Arg(6)->Arg(12)->Arg(24)->Arg(36);

// One simulated second: 100 control cycles of setpoints in, physics, sensors out (BM_SimulatedSecond
// on each arm; its physics step cut where the arm needs it: core/sim/arm_physics.h).
void BM_ScalingSimulatedSecond(benchmark::State& state) {
  const auto& arm = familyArm(static_cast<int>(state.range(0)));
  cdhm::sim::ArmSimulator sim(arm);
  cdhm::bench::SimulatedSecond second(sim);
  for (auto _ : state) second.run();
  state.counters["physics_steps_per_ms"] = sim.physics().substeps();
}
BENCHMARK(BM_ScalingSimulatedSecond)->Arg(6)->Arg(12)->Arg(24)->Arg(36)->Unit(benchmark::kMillisecond);

}  // namespace
