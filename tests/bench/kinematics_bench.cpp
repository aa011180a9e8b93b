// Kinematics: all 36 path lengths + the tip for one configuration (goal: far below 1 % of 1 ms).

#include <benchmark/benchmark.h>

#include <random>

#include "core/model/kinematics.h"
#include "tests/support/test_arm.h"

namespace {

Eigen::VectorXd someAngles(const cdhm::model::ArmModel& arm) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Eigen::VectorXd q(arm.angles());
  for (int k = 0; k < arm.angles(); ++k) q[k] = u(rng);
  return q;
}

void BM_CablePathsAndTip(benchmark::State& state) {
  const auto& arm = cdhm::test::defaultArm();
  const Eigen::VectorXd q = someAngles(arm);
  Eigen::VectorXd L(arm.cables());
  cdhm::model::ArmPose pose;
  pose.resize(arm.joints());
  for (auto _ : state) {
    cdhm::model::cablePathLengths(arm, q, L);
    cdhm::model::forwardKinematics(arm, q, 0.1, pose);
    benchmark::DoNotOptimize(L.data());
    benchmark::DoNotOptimize(pose.tip_m.data());
  }
}
BENCHMARK(BM_CablePathsAndTip);

void BM_CablePathJacobian(benchmark::State& state) {
  const auto& arm = cdhm::test::defaultArm();
  const Eigen::VectorXd q = someAngles(arm);
  Eigen::VectorXd L(arm.cables());
  Eigen::MatrixXd J(arm.cables(), arm.angles());
  for (auto _ : state) {
    cdhm::model::cablePathJacobian(arm, q, L, J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_CablePathJacobian);

}  // namespace
