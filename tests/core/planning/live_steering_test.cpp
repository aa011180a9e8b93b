// Tests of core/planning/live_steering: following the leader while feeding, clamping counted,
// stops short of the cable travel, the soft limit and the stroke with their reasons, retracing,
// input latency and the dead-man's braking counted in cycles, and the property that no setpoint
// beyond the limits ever leaves it, over 10⁴ random command sequences.

#include "core/planning/live_steering.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "core/model/kinematics.h"
#include "tests/support/malloc_counter.h"
#include "tests/support/test_arm.h"

namespace cdhm::planning {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.01;

const model::ArmModel& arm() { return test::defaultArm(); }


Eigen::VectorXd lengthsAt(const Eigen::VectorXd& angles) {
  Eigen::VectorXd l(arm().cables());
  model::cablePathLengths(arm(), angles, l);
  return l;
}

// A steering begun from `angles` at `feed`, stepped with its outputs kept.
struct Rig {
  explicit Rig(const Eigen::VectorXd& angles = Eigen::VectorXd::Zero(arm().angles()), double feed = 0.0)
      : l0(lengthsAt(Eigen::VectorXd::Zero(arm().angles()))), st(arm(), l0), desired(angles), feed_sp(feed) {
    SteerStop why;
    began = st.begin(angles, feed, why);
    EXPECT_TRUE(began) << why.reason.data();
  }
  void step() { st.step(kDt, desired, feed_sp); }
  // Steps under `c` until `cycles` have run or the feed has stopped (after moving), whichever first.
  int runUntilStopped(const SteerCommand& c, int cycles) {
    st.setCommand(c);
    bool moved = false;
    for (int k = 0; k < cycles; ++k) {
      step();
      moved = moved || st.feedSpeed() != 0.0;
      if (moved && st.feedSpeed() == 0.0) return k + 1;
    }
    return cycles;
  }
  Eigen::VectorXd l0;
  LiveSteering st;
  Eigen::VectorXd desired;
  double feed_sp;
  bool began = false;
};

SteerCommand cmd(double feed_mm_s, double yaw_deg_per_m = 0, double pitch_deg_per_m = 0) {
  return {feed_mm_s / 1000.0, yaw_deg_per_m * kDeg, pitch_deg_per_m * kDeg};
}

TEST(LiveSteering, FeedsAtTheCommandedSpeedWithinItsAccelerationAndTheBodyStaysOnTheLeader) {
  Rig r;
  r.st.setCommand(cmd(20, 60, -30));
  double last_v = 0, last_f = 0;
  for (int k = 0; k < 1500; ++k) {
    r.step();
    const double v = (r.feed_sp - last_f) / kDt;
    ASSERT_LE(std::abs(v - last_v), arm().feed.max_accel_m_s2 * kDt + 1e-9) << k;
    ASSERT_LE(v, 0.02 + 1e-12);
    ASSERT_EQ(r.desired, r.st.plan().angles_rad);
    ASSERT_LT(r.st.plan().max_deviation_m, 1e-9) << k;
    // The leader ends at the distal end's target: it grows with the tip.
    ASSERT_NEAR(r.st.leader().length(), r.st.plan().tip_s_m, 1e-12);
    last_v = v;
    last_f = r.feed_sp;
  }
  // 15 s at 20 mm/s less half the 0.1 s ramp.
  EXPECT_NEAR(r.feed_sp, 0.02 * 15.0 - 0.5 * 0.02 * 0.1, 1e-9);
  // The arm the setpoints make (forward kinematics) lies on the leader, every centre and the tip.
  const PathDeviation d = r.st.deviation(r.desired, r.feed_sp);
  EXPECT_LT(d.max_center_m, 1e-9);
  EXPECT_LT(d.tip_m, 1e-9);
  EXPECT_EQ(r.st.stopCount(), 0);
  // The grown part turns as commanded: 0.3 m at 67 deg/m, about 20 deg off the feed axis.
  const Eigen::Vector3d t = r.st.leader().endFrame().col(0);
  EXPECT_NEAR(std::acos(t.x()), std::hypot(60, 30) * kDeg * (r.st.leader().length() - r.st.leader().grownFrom()), 1e-6);
}

TEST(LiveSteering, ACurvatureAboveTheLimitIsClampedAndCountedOncePerEpisode) {
  Rig r;
  const double limit = r.st.curvatureLimit();
  EXPECT_NEAR(limit, 0.999 * 2 * std::sin(0.5 * arm().controller.soft_limit_rad) / arm().geometry.linkPitch(), 1e-12);
  r.st.setCommand(cmd(20, 400, 0));
  EXPECT_TRUE(r.st.curvatureClamped());
  EXPECT_NEAR(r.st.command().yaw_rad_per_m, limit, 1e-12);
  r.st.setCommand(cmd(20, 300, 300));  // still beyond: the same episode, scaled along its direction
  EXPECT_NEAR(std::hypot(r.st.command().yaw_rad_per_m, r.st.command().pitch_rad_per_m), limit, 1e-12);
  EXPECT_NEAR(r.st.command().yaw_rad_per_m, r.st.command().pitch_rad_per_m, 1e-12);
  EXPECT_EQ(r.st.clampCount(), 1);
  r.st.setCommand(cmd(20, 100, 0));
  EXPECT_FALSE(r.st.curvatureClamped());
  r.st.setCommand(cmd(20, -500, 0));
  EXPECT_EQ(r.st.clampCount(), 2);
  // Fed at the clamped curvature, no joint goes beyond its soft limit.
  for (int k = 0; k < 1000; ++k) {
    r.step();
    ASSERT_LE(r.desired.cwiseAbs().maxCoeff(), arm().controller.soft_limit_rad);
  }
}

TEST(LiveSteering, AFeedIntoTheCableTravelStopsShortOfItWithTheReason) {
  Rig r;
  const double lo = arm().motors.travel_min_m, hi = arm().motors.travel_max_m;
  r.st.setCommand(cmd(20, 400, 0));
  int k = 0;
  for (; k < 20000 && r.st.stopCount() == 0; ++k) r.step();
  ASSERT_EQ(r.st.stopCount(), 1) << "no stop in " << k << " cycles";
  EXPECT_EQ(r.st.lastStop().kind, SteerStopKind::kCableTravel) << r.st.lastStop().reason.data();
  const std::string why = r.st.lastStop().reason.data();
  EXPECT_NE(why.find("cable "), std::string::npos) << why;
  EXPECT_NE(why.find("would need"), std::string::npos) << why;
  // It brakes and holds, every cable inside its travel less the margin all the way.
  for (int j = 0; j < 300; ++j) {
    r.step();
    const Eigen::VectorXd pull = r.l0 - lengthsAt(r.desired);
    ASSERT_LE(pull.maxCoeff(), hi - LiveSteering::kCableMargin_m + 1e-12);
    ASSERT_GE(pull.minCoeff(), lo + LiveSteering::kCableMargin_m - 1e-12);
  }
  EXPECT_EQ(r.st.feedSpeed(), 0.0);
  const double held = r.feed_sp;
  // Within a braking distance of the limit: the probe ran that far ahead.
  EXPECT_GT(r.st.cableTravel().cwiseAbs().maxCoeff(), hi - LiveSteering::kCableMargin_m - 0.002);
  EXPECT_EQ(r.st.stopCount(), 1);
  // Backing out is allowed and moves.
  r.st.setCommand(cmd(-20, 0, 0));
  for (int j = 0; j < 100; ++j) r.step();
  EXPECT_LT(r.feed_sp, held - 0.01);
}

TEST(LiveSteering, AFeedIntoTheSoftLimitStopsShortOfItWithTheReason) {
  // A leader grown within the curvature clamp never needs more than θ_soft (consecutive chords of a
  // curve of curvature ≤ κ turn by ≤ κp, and κ_max·p < θ_soft), so the soft limit is met from a bent
  // start: joints 7–12 bent in both axes (a shape a random walk found), backed out past where
  // steering began. Its corners retract onto the feed axis and combine at joint 12.
  const double deg[] = {-14.42, 17.99, -2.26, 1.94, 1.38, 1.80, 16.04, 12.40, 20.13, -24.72, -24.78, 4.58};
  Eigen::VectorXd q = Eigen::VectorXd::Zero(arm().angles());
  for (int k = 0; k < 12; ++k) q[12 + k] = deg[k] * kDeg;
  Rig r(q, 0.5);
  r.st.setCommand(cmd(-20));
  for (int k = 0; k < 5000 && r.st.stopCount() == 0; ++k) {
    r.step();
    ASSERT_LE(r.desired.cwiseAbs().maxCoeff(), arm().controller.soft_limit_rad);
  }
  ASSERT_EQ(r.st.stopCount(), 1);
  EXPECT_EQ(r.st.lastStop().kind, SteerStopKind::kJointLimit) << r.st.lastStop().reason.data();
  const std::string why = r.st.lastStop().reason.data();
  EXPECT_NE(why.find("joint 12 would need -28.0"), std::string::npos) << why;
  for (int k = 0; k < 300; ++k) {
    r.step();
    ASSERT_LE(r.desired.cwiseAbs().maxCoeff(), arm().controller.soft_limit_rad);
  }
  EXPECT_EQ(r.st.feedSpeed(), 0.0);
  EXPECT_LT(r.feed_sp, 0.4);  // it backed out some way before stopping
  EXPECT_EQ(r.st.stopCount(), 1);
  // Feeding in again goes back the way it came.
  const double held = r.feed_sp;
  r.st.setCommand(cmd(20));
  for (int k = 0; k < 100; ++k) r.step();
  EXPECT_GT(r.feed_sp, held + 0.015);
  EXPECT_EQ(r.st.stopCount(), 1);
}

TEST(LiveSteering, TheFeedStopsAtTheEndOfItsStrokeWithTheReason) {
  Rig r(Eigen::VectorXd::Zero(arm().angles()), arm().feed.travel_max_m - 0.05);
  r.runUntilStopped(cmd(50), 5000);
  EXPECT_EQ(r.st.lastStop().kind, SteerStopKind::kFeedStroke);
  EXPECT_NE(std::string(r.st.lastStop().reason.data()).find("end of its stroke"), std::string::npos);
  EXPECT_LE(r.feed_sp, arm().feed.travel_max_m);
  EXPECT_GT(r.feed_sp, arm().feed.travel_max_m - 0.001);
  for (int k = 0; k < 100; ++k) r.step();  // held there while the command still asks for more
  EXPECT_LE(r.feed_sp, arm().feed.travel_max_m);
  EXPECT_EQ(r.st.stopCount(), 1);
}

TEST(LiveSteering, FeedingBackRetracesTheLeaderToTheShapeItBeganFrom) {
  Rig r;
  r.st.setCommand(cmd(20, 120, 40));
  for (int k = 0; k < 1000; ++k) r.step();
  r.st.setCommand(cmd(0));
  for (int k = 0; k < 50; ++k) r.step();
  const double length = r.st.leader().length();
  const Eigen::VectorXd at_far = r.desired;
  EXPECT_GT(at_far.cwiseAbs().maxCoeff(), 5 * kDeg);
  // Out at the same speed for as long as it went in (symmetric ramps): back to where it began.
  r.st.setCommand(cmd(-20, -100, 0));  // the curvature means nothing while backing out
  for (int k = 0; k < 1000; ++k) r.step();
  r.st.setCommand(cmd(0));
  for (int k = 0; k < 50; ++k) r.step();
  EXPECT_NEAR(r.feed_sp, 0.0, 1e-9);
  EXPECT_LT(r.desired.cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_DOUBLE_EQ(r.st.leader().length(), length);  // kept while backing out
  EXPECT_EQ(r.st.stopCount(), 0);
}

TEST(LiveSteering, ACommandReachesTheSetpointsInTheCycleItIsGiven) {
  // Two identical runs; at cycle 300 one of them gets a new yaw.
  Rig a, b;
  a.st.setCommand(cmd(20, 30, 0));
  b.st.setCommand(cmd(20, 30, 0));
  for (int k = 0; k < 300; ++k) {
    a.step();
    b.step();
  }
  ASSERT_EQ(a.desired, b.desired);
  b.st.setCommand(cmd(20, 90, 0));
  a.step();
  b.step();
  EXPECT_GT((a.desired - b.desired).cwiseAbs().maxCoeff(), 1e-9) << "not changed in the first cycle";
  // From rest, a feed command moves the feed setpoint in the first cycle.
  Rig c;
  c.step();
  const double before = c.feed_sp;
  c.st.setCommand(cmd(20));
  c.step();
  EXPECT_GT(c.feed_sp, before);
}

TEST(LiveSteering, ReleasingTheDeadManStopsTheFeedWithinItsBrakingDistanceAndHolds) {
  Rig r;
  r.st.setCommand(cmd(40, 50, 0));
  for (int k = 0; k < 200; ++k) r.step();
  const double v = r.st.feedSpeed(), at_release = r.feed_sp;
  ASSERT_NEAR(v, 0.04, 1e-12);
  r.st.release();
  int cycles = 0;
  while (r.st.feedSpeed() != 0.0 && cycles < 1000) {
    r.step();
    ++cycles;
  }
  EXPECT_EQ(cycles, static_cast<int>(std::ceil(v / (arm().feed.max_accel_m_s2 * kDt) - 1e-9)));
  EXPECT_LE(r.feed_sp - at_release, v * v / (2 * arm().feed.max_accel_m_s2) + v * kDt);
  const double stopped = r.feed_sp;
  for (int k = 0; k < 100; ++k) r.step();
  EXPECT_EQ(r.feed_sp, stopped);
}

TEST(LiveSteering, ACycleAllocatesNothingGrowingRetracingOrStopping) {
#ifndef CDHM_COUNT_MALLOC
  GTEST_SKIP() << "malloc is not counted here (AddressSanitizer owns it)";
#else
  Rig r;
  r.st.setCommand(cmd(20, 100, 50));
  for (int k = 0; k < 100; ++k) r.step();
  g_mallocs = 0;
  g_count_malloc = true;
  // Growing with a new heading every cycle, into the cable travel's stop, backing out, beginning again.
  for (int k = 0; k < 4000; ++k) {
    r.st.setCommand(cmd(k < 3000 ? 30 : -30, 180 + 50 * std::sin(0.01 * k), 40 * std::cos(0.01 * k)));
    r.step();
  }
  const int stops = r.st.stopCount();
  const SteerStopKind kind = r.st.lastStop().kind;
  SteerStop why;
  const bool again = r.st.begin(r.desired, r.feed_sp, why);
  for (int k = 0; k < 100; ++k) r.step();
  g_count_malloc = false;
  EXPECT_EQ(g_mallocs.load(), 0);
  EXPECT_TRUE(again) << why.reason.data();
  EXPECT_EQ(stops, 1);  // the stop was met on the way (and cost nothing either)
  EXPECT_EQ(kind, SteerStopKind::kCableTravel);
#endif
}

TEST(LiveSteering, NoSetpointBeyondTheLimitsOverTenThousandRandomCommandSequences) {
  const double soft = arm().controller.soft_limit_rad;
  const double a_max = arm().feed.max_accel_m_s2, v_max = arm().feed.max_speed_m_s;
  const Eigen::VectorXd l0 = lengthsAt(Eigen::VectorXd::Zero(arm().angles()));
  LiveSteering st(arm(), l0);
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> hold(1, 15);
  Eigen::VectorXd desired = Eigen::VectorXd::Zero(arm().angles());
  double feed_sp = 0, last_feed = 0, last_v = 0;
  std::array<int, 6> stops{};
  int begun = 0, sequences = 0, refused = 0;
  long steps = 0;
  double heading_yaw = 0, heading_pitch = 0, bias = 0;
  // Episodes of 40 sequences share a heading and a feed bias (so growth at one curvature lasts long
  // enough to reach the cable travel); some begin again from a random shape at a random feed.
  while (sequences < 10000) {
    if (sequences % 40 == 0) {
      heading_yaw = 250 * u(rng) * kDeg;
      heading_pitch = 250 * u(rng) * kDeg;
      bias = std::round(u(rng) * 1.4);  // −1, 0 or +1
      if (begun == 0 || u(rng) > 0.4) {
        // A shape beyond a limit is refused (and steering is off until a begin succeeds): try another.
        Eigen::VectorXd q(arm().angles());
        double f = 0;
        SteerStop why;
        int tries = 0;
        do {
          for (int k = 0; k < q.size(); ++k) q[k] = 0.9 * soft * u(rng) * (u(rng) > 0.3 ? 0.2 : 1.0);
          f = arm().feed.travel_min_m + (0.5 + 0.5 * u(rng)) * (arm().feed.travel_max_m - arm().feed.travel_min_m);
          ASSERT_LT(++tries, 1000);
        } while (!st.begin(q, f, why));
        ++begun;
        desired = q;
        feed_sp = last_feed = f;
        last_v = 0;
      }
    }
    ++sequences;
    for (int c = 0; c < 3; ++c) {
      const bool follow = u(rng) < 0.6;
      st.setCommand({(bias * 30 + 30 * u(rng)) / 1000.0, follow ? heading_yaw : 300 * u(rng) * kDeg,
                     follow ? heading_pitch : 300 * u(rng) * kDeg});
      const int n = hold(rng);
      for (int k = 0; k < n; ++k) {
        const int before = st.stopCount();
        st.step(kDt, desired, feed_sp);
        ++steps;
        if (st.stopCount() != before) ++stops[static_cast<int>(st.lastStop().kind)];
        // Every setpoint inside every limit, computed here from the setpoints alone.
        ASSERT_LE(desired.cwiseAbs().maxCoeff(), soft + 1e-12) << "step " << steps;
        const Eigen::VectorXd pull = l0 - lengthsAt(desired);
        ASSERT_LE(pull.maxCoeff(), arm().motors.travel_max_m) << "step " << steps;
        ASSERT_GE(pull.minCoeff(), arm().motors.travel_min_m) << "step " << steps;
        ASSERT_GE(feed_sp, arm().feed.travel_min_m);
        ASSERT_LE(feed_sp, arm().feed.travel_max_m);
        const double v = (feed_sp - last_feed) / kDt;
        ASSERT_LE(std::abs(v), v_max + 1e-9) << "step " << steps;
        // The feed's acceleration stays within its limit, except where a step was refused (a new
        // curvature failed within the braking distance: it holds at once) and at an end of the
        // stroke: the last cycle of the braking arrives there (cut short) at under 5 mm/s, and the
        // reference may leave it again at once.
        const bool at_end = last_feed == arm().feed.travel_min_m || last_feed == arm().feed.travel_max_m ||
                            feed_sp == arm().feed.travel_min_m || feed_sp == arm().feed.travel_max_m;
        if (std::abs(v - last_v) > a_max * kDt + 1e-9) {
          ASSERT_TRUE(v == 0.0) << at_end << " step " << steps << " v " << v << " last_v " << last_v << " speed " << st.feedSpeed()
                            << " feed " << feed_sp << " stops " << st.stopCount() << " " << st.lastStop().reason.data();
          ASSERT_EQ(st.feedSpeed(), 0.0) << "step " << steps;
          ++refused;
        }
        ASSERT_LE(st.plan().max_deviation_m, LiveSteering::kLeaveLeader_m);
        last_v = v;
        last_feed = feed_sp;
      }
    }
  }
  // The walk met every limit it is about, several times (distinct stops: the same stop met again
  // while pushing counts once).
  EXPECT_GE(stops[static_cast<int>(SteerStopKind::kCableTravel)], 3);
  EXPECT_GE(stops[static_cast<int>(SteerStopKind::kJointLimit)], 3);
  EXPECT_GE(stops[static_cast<int>(SteerStopKind::kFeedStroke)], 3);
  EXPECT_GE(stops[static_cast<int>(SteerStopKind::kLeavesLeader)], 3);
  EXPECT_EQ(stops[static_cast<int>(SteerStopKind::kLeaderFull)], 0);
  std::printf("%ld steps, %d begun; stops: cable %d, joint %d, leader %d, stroke %d; refused steps %d\n", steps,
              begun, stops[1], stops[2], stops[3], stops[4], refused);
}

}  // namespace
}  // namespace cdhm::planning
