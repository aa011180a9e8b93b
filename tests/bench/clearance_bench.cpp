// One clearance cycle (core/env): the 12-link arm's 13 capsules against each shipped environment,
// in the pose of a real run (goal: ≤ 100 µs, issue 16), and one fixture admission.

#include <benchmark/benchmark.h>

#include "core/env/clearance.h"
#include "core/env/environment_file.h"
#include "core/env/fixture.h"
#include "tests/support/test_arm.h"

namespace {

// A pose each environment sees in use: in the pipe the tip in the elbow; in the cell and the
// engine's port the arm fed half way with a gentle bend.
Eigen::VectorXd pose(const char* env, double& feed) {
  const auto& arm = cdhm::test::defaultArm();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(arm.angles());
  feed = 0.3;
  if (std::string(env) == "pipe-elbow")
    for (int i = 9; i < 12; ++i) q[2 * i] = 0.25;  // joints 10–12 yawed into the elbow
  else
    for (int i = 0; i < 12; ++i) q[2 * i + 1] = 0.01;
  return q;
}

void BM_ClearanceCycle(benchmark::State& state, const char* env_name) {
  const auto& arm = cdhm::test::defaultArm();
  const cdhm::env::Environment env =
      cdhm::env::loadEnvironment(cdhm::test::resourcePath(std::string("environments/") + env_name + ".json"));
  cdhm::env::Clearance clearance(env, arm);
  double feed = 0;
  const Eigen::VectorXd q = pose(env_name, feed);
  cdhm::model::ArmPose p;
  p.resize(arm.joints());
  cdhm::env::ArmBody body;
  cdhm::env::ClearanceResult out;
  for (auto _ : state) {
    clearance.compute(q, feed, p, body, out);
    benchmark::DoNotOptimize(out.distance_m);
  }
}
BENCHMARK_CAPTURE(BM_ClearanceCycle, pipe_elbow, "pipe-elbow")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ClearanceCycle, cluttered_cell, "cluttered-cell")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ClearanceCycle, engine_annulus, "engine-annulus")->Unit(benchmark::kMicrosecond);

}  // namespace
