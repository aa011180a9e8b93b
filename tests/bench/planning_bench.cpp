// Tip following: one plan of the 12 joints on the paper-like curve (goal: ≤ 50 µs).

#include <benchmark/benchmark.h>

#include "core/planning/path_presets.h"
#include "core/planning/tip_following_planner.h"
#include "tests/support/test_arm.h"

namespace {

void BM_TipFollowingPlanner(benchmark::State& state) {
  const auto& arm = cdhm::test::defaultArm();
  const cdhm::planning::TipFollowingPlanner planner(
      arm, cdhm::planning::paperLikePath(cdhm::planning::straightTipX(arm)));
  cdhm::planning::TipFollowingPlan plan;
  plan.resize(arm.joints());
  // The end of the feed travel: the tip at M6, joints 7–12 on the curve, 1–6 on the feed axis.
  const double feed = 1.0;
  for (auto _ : state) {
    planner.plan(feed, plan);
    benchmark::DoNotOptimize(plan.angles_rad.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_TipFollowingPlanner);

// The worst case: a helix starting at joint 1's centre, so that all 12 joints are on the curve.
void BM_TipFollowingPlannerWholeArmOnHelix(benchmark::State& state) {
  const auto& arm = cdhm::test::defaultArm();
  const double x1 = arm.geometry.base_tube_length_m + arm.geometry.disk_height_m;
  const cdhm::planning::TipFollowingPlanner planner(arm,
                                                    cdhm::planning::helixPath(0.3, 1.2, 1.5, x1));
  cdhm::planning::TipFollowingPlan plan;
  plan.resize(arm.joints());
  for (auto _ : state) {
    planner.plan(0.0, plan);
    benchmark::DoNotOptimize(plan.angles_rad.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_TipFollowingPlannerWholeArmOnHelix);

}  // namespace
