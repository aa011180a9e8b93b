// Tests of core/planning/feed_profile: the trapezoid starts and ends at rest at its ends and never
// exceeds its speed and acceleration limits.

#include "core/planning/feed_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace cdhm::planning {
namespace {

// Samples the profile finely and checks position, speed and acceleration against the limits.
void expectWithinLimits(const FeedProfile& f, double v_max, double a_max) {
  const double dt = 1e-4;
  double prev_x = f.position(0.0), prev_v = 0.0;
  for (double t = dt; t <= f.duration() + 10 * dt; t += dt) {
    const double x = f.position(t);
    const double v_fd = (x - prev_x) / dt;
    EXPECT_LE(std::abs(v_fd), v_max * (1 + 1e-9)) << "t = " << t;
    EXPECT_LE(std::abs(f.velocity(t)), v_max * (1 + 1e-12)) << "t = " << t;
    EXPECT_LE(std::abs(f.acceleration(t)), a_max * (1 + 1e-12)) << "t = " << t;
    EXPECT_LE(std::abs(v_fd - prev_v) / dt, a_max * (1 + 1e-6) + 1e-9) << "t = " << t;
    // The reported speed is the derivative of the position (to first order in dt).
    EXPECT_NEAR(f.velocity(t - 0.5 * dt), v_fd, a_max * dt) << "t = " << t;
    prev_x = x;
    prev_v = v_fd;
  }
}

TEST(FeedProfile, TrapezoidOverTheFullTravel) {
  // The paper's linear actuator: 50 mm/s, 0.2 m/s².
  const FeedProfile f(0.0, 1.0, 0.05, 0.2);
  EXPECT_DOUBLE_EQ(f.peakSpeed(), 0.05);
  EXPECT_NEAR(f.duration(), 2 * 0.25 + (1.0 - 0.05 * 0.05 / 0.2) / 0.05, 1e-12);
  EXPECT_EQ(f.position(-1.0), 0.0);
  EXPECT_EQ(f.position(0.0), 0.0);
  EXPECT_EQ(f.position(f.duration()), 1.0);
  EXPECT_EQ(f.position(f.duration() + 5.0), 1.0);
  EXPECT_NEAR(f.position(0.25), 0.5 * 0.2 * 0.25 * 0.25, 1e-15);  // end of the ramp
  EXPECT_NEAR(f.velocity(10.0), 0.05, 1e-15);                     // cruising
  EXPECT_NEAR(f.position(0.5 * f.duration()), 0.5, 1e-12);        // symmetric
  EXPECT_EQ(f.velocity(f.duration()), 0.0);
  expectWithinLimits(f, 0.05, 0.2);
}

TEST(FeedProfile, TriangleWhenTooShortForFullSpeed) {
  const FeedProfile f(0.1, 0.105, 0.05, 0.2);
  EXPECT_NEAR(f.peakSpeed(), std::sqrt(0.005 * 0.2), 1e-15);
  EXPECT_LT(f.peakSpeed(), 0.05);
  EXPECT_NEAR(f.duration(), 2 * f.peakSpeed() / 0.2, 1e-15);
  EXPECT_NEAR(f.position(0.5 * f.duration()), 0.1025, 1e-15);
  expectWithinLimits(f, 0.05, 0.2);
}

TEST(FeedProfile, ReverseOutRunsBackward) {
  const FeedProfile f(0.8, 0.2, 0.02, 0.1);
  EXPECT_LT(f.velocity(0.5 * f.duration()), 0.0);
  EXPECT_NEAR(f.velocity(0.5 * f.duration()), -0.02, 1e-15);
  EXPECT_GT(f.acceleration(0.01), -0.1 - 1e-15);
  EXPECT_LT(f.acceleration(0.01), 0.0);
  EXPECT_EQ(f.position(f.duration()), 0.2);
  for (double t = 0; t < f.duration(); t += 0.1) EXPECT_LE(f.position(t + 0.1), f.position(t));
  expectWithinLimits(f, 0.02, 0.1);
}

TEST(FeedProfile, NoMotionTakesNoTime) {
  const FeedProfile f(0.3, 0.3, 0.05, 0.2);
  EXPECT_EQ(f.duration(), 0.0);
  EXPECT_EQ(f.position(1.0), 0.3);
  EXPECT_EQ(f.velocity(0.0), 0.0);
}

TEST(FeedProfile, RefusesBadLimits) {
  EXPECT_THROW(FeedProfile(0, 1, 0.0, 0.2), std::invalid_argument);
  EXPECT_THROW(FeedProfile(0, 1, 0.05, -1.0), std::invalid_argument);
  EXPECT_THROW(FeedProfile(0, 1, std::nan(""), 0.2), std::invalid_argument);
  EXPECT_THROW(FeedProfile(0, INFINITY, 0.05, 0.2), std::invalid_argument);
}

}  // namespace
}  // namespace cdhm::planning
