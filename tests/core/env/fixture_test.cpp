// The virtual fixture: a motion toward a solid is slowed in the band and stopped at the margin,
// naming part, solid and distance; backing away is admitted; it never allocates.
#include <gtest/gtest.h>

#include "core/env/fixture.h"
#include "tests/core/env/independent_distance.h"
#include "tests/support/test_arm.h"

namespace cdhm::env {
namespace {

const model::ArmModel& arm() { return cdhm::test::defaultArm(); }

// A ball on the feed axis 0.3 m beyond the straight arm's tip at feed 0.
Environment ballAhead() { return test::oneBall({2.3, 0, 0}, 0.05); }

TEST(Fixture, FeedingIntoABallSlowsInTheBandAndStopsAtTheMargin) {
  const Environment env = ballAhead();
  Clearance clearance(env, arm());
  FixtureSettings set;
  Fixture fixture(clearance, set);
  const Eigen::VectorXd straight = Eigen::VectorXd::Zero(arm().angles());
  fixture.reset(straight, 0.0);
  EXPECT_NEAR(fixture.clearance().distance_m, 0.3 - 0.05 - 0.04, 1e-6);
  const double dt = 0.01;
  int cycles = 0, slowed = 0;
  Fixture::Verdict v = Fixture::Verdict::kFree;
  double last = fixture.feed(), before = fixture.clearance().distance_m;
  for (; cycles < 2000; ++cycles) {
    v = fixture.admit(straight, 0.3, dt);  // wants the feed at once where the tip would be inside the ball
    if (v == Fixture::Verdict::kStopped) break;
    // Never more than max_step_m a cycle; inside the band never faster than the approach speed.
    EXPECT_LE(fixture.feed() - last, set.max_step_m + 1e-12);
    if (before < fixture.stopDistance() + set.slow_band_m) {
      EXPECT_LE(fixture.feed() - last, set.approach_speed_m_s * dt + 1e-12);
    }
    slowed += v == Fixture::Verdict::kSlowed;
    last = fixture.feed();
    before = fixture.clearance().distance_m;
  }
  ASSERT_EQ(v, Fixture::Verdict::kStopped);
  EXPECT_GT(slowed, 10);
  // Stopped at the margin, not in it, and within the last admitted step of it.
  EXPECT_GE(fixture.clearance().distance_m, set.margin_m + set.tracking_m);
  EXPECT_LT(fixture.clearance().distance_m, set.margin_m + set.tracking_m + set.approach_speed_m_s * set.min_speed_fraction * dt + 1e-9);
  EXPECT_EQ(fixture.stops(), 1u);
  const std::string text = fixture.stopText();
  EXPECT_EQ(text.rfind("link 12 would come within ", 0), 0u) << text;
  EXPECT_NE(text.find(" mm of ball (margin 20 mm + 3 mm for tracking)"), std::string::npos) << text;
  // Asked again it stays stopped and where it was.
  const double at = fixture.feed();
  EXPECT_EQ(fixture.admit(straight, 0.3, dt), Fixture::Verdict::kStopped);
  EXPECT_EQ(fixture.feed(), at);
  // Backing away is admitted at once (up to max_step_m).
  EXPECT_EQ(fixture.admit(straight, at - 0.004, dt), Fixture::Verdict::kFree);
  EXPECT_DOUBLE_EQ(fixture.feed(), at - 0.004);
}

TEST(Fixture, AJointStepIsAdmittedAtMostMaxStepAtAnyPointOfTheBody) {
  Environment env = ballAhead();
  env.solids[0].center_m = {0.5, 1.5, 0};  // far away
  Clearance clearance(env, arm());
  Fixture fixture(clearance, FixtureSettings{});
  Eigen::VectorXd want = Eigen::VectorXd::Zero(arm().angles());
  fixture.reset(want, 0.0);
  want[0] = 10 * M_PI / 180;  // joint 1's α: the tip swings 0.31 m
  int cycles = 0;
  while (fixture.angles() != want && cycles < 1000) {
    ASSERT_EQ(fixture.admit(want, 0.0, 0.01), Fixture::Verdict::kFree);
    ++cycles;
  }
  // 1.8 m × 10° = 0.314 m of tip travel at 5 mm a cycle.
  EXPECT_GE(cycles, 62);
  EXPECT_LE(cycles, 64);
}

}  // namespace
}  // namespace cdhm::env
