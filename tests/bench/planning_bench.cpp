// Tip following: one plan of the 12 joints on the paper-like curve, and one cycle of live steering
// (goals: ≤ 50 µs).

#include <benchmark/benchmark.h>

#include <cmath>

#include "core/model/kinematics.h"
#include "core/planning/live_steering.h"
#include "core/planning/path_presets.h"
#include "core/planning/tip_motion.h"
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

// One cycle of live steering (follow the leader, issue 15) for 12 joints: a new command, the probe
// one braking distance ahead, the leader grown (or retraced), the plan, the limits (cable lengths).
// From a body 0.4 m into a climbing turn, fed in and out by 10 mm around there with the curvature
// changing every cycle (a gamepad).
void BM_LiveSteeringCycle(benchmark::State& state) {
  using namespace cdhm::planning;
  const auto& arm = cdhm::test::defaultArm();
  Eigen::VectorXd l0(arm.cables());
  cdhm::model::cablePathLengths(arm, Eigen::VectorXd::Zero(arm.angles()), l0);
  LiveSteering st(arm, l0);
  SteerStop why;
  if (!st.begin(Eigen::VectorXd::Zero(arm.angles()), 0.0, why)) state.SkipWithError(why.reason.data());
  Eigen::VectorXd desired(arm.angles());
  double feed = 0;
  st.setCommand({0.02, 1.4, 0.7});
  for (int k = 0; k < 2000; ++k) st.step(0.01, desired, feed);
  long k = 0;
  for (auto _ : state) {
    const double phase = 0.01 * static_cast<double>(k);
    st.setCommand({(k / 50) % 2 ? -0.02 : 0.02, 1.4 + 0.5 * std::sin(phase), 0.7 * std::cos(phase)});
    st.step(0.01, desired, feed);
    benchmark::DoNotOptimize(desired.data());
    benchmark::ClobberMemory();
    ++k;
  }
  state.counters["leader_pieces"] = st.leader().pieces();
}
BENCHMARK(BM_LiveSteeringCycle);

// One Cartesian jog step for 12 joints and the feed (issue 15): the analytic tip Jacobian, the
// weighted damped least-squares step, the limits (cable lengths) and the forward kinematics. From a
// tip jogged 30 mm sideways, the velocity turning every cycle (a stick).
void BM_CartesianJogStep(benchmark::State& state) {
  using namespace cdhm::planning;
  const auto& arm = cdhm::test::defaultArm();
  Eigen::VectorXd l0(arm.cables());
  cdhm::model::cablePathLengths(arm, Eigen::VectorXd::Zero(arm.angles()), l0);
  TipMotion jog(arm, l0);
  SteerStop why;
  if (!jog.begin(TipMotion::Mode::kJog, Eigen::VectorXd::Zero(arm.angles()), 0.3, why)) state.SkipWithError(why.reason.data());
  Eigen::VectorXd desired(arm.angles());
  double feed = 0;
  jog.setCommand(Eigen::Vector3d(0, 0.01, 0.005));
  for (int k = 0; k < 300; ++k) jog.step(0.01, desired, feed);
  long k = 0;
  for (auto _ : state) {
    const double phase = 0.05 * static_cast<double>(k++);
    jog.setCommand(0.01 * Eigen::Vector3d(0.3 * std::sin(phase), std::cos(phase), std::sin(phase)));
    jog.step(0.01, desired, feed);
    benchmark::DoNotOptimize(desired.data());
    benchmark::ClobberMemory();
  }
  if (jog.stopCount() > 0) state.SkipWithError(jog.lastStop().reason.data());
}
BENCHMARK(BM_CartesianJogStep);

}  // namespace
