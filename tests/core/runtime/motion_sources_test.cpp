// Stop semantics (architecture.md, "Threads"): everything that moves the arm over time (a target
// sequence: the presets and the generator; a path) runs in the control cycle, and the cycle that
// stops the arm (Hold, a fault, E-STOP) also ends it. Afterwards no desired angle changes by
// itself; the acknowledge makes the targets the measured pose; nothing resumes. Lockstep on the
// simulated arm: every timing here is in control cycles.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "core/model/kinematics.h"
#include "core/planning/path_presets.h"
#include "core/planning/target_sequence.h"
#include "core/runtime/steer_source.h"
#include "core/runtime/control_loop.h"
#include "core/env/fixture.h"
#include "tests/core/env/independent_distance.h"
#include "tests/support/faulty_arm.h"
#include "tests/support/test_arm.h"

namespace cdhm::runtime {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using K = Command::Kind;
using End = ArmSnapshot::SequenceState::End;

struct Loop {
  const model::ArmModel& arm = test::defaultArm();
  test::FaultyArm hw{arm};
  ControlCycle cycle{arm, hw};
  ControlLoop loop{arm, cycle, arm.controller.rate_hz};
  Loop() {
    std::string err;
    EXPECT_TRUE(cycle.connect(err)) << err;
    loop.runLockstep(1);
    loop.post(Command::of(K::kLatch));
    loop.post(Command::of(K::kStart));
    run(20);
    EXPECT_EQ(snap().state, State::kRunning);
  }
  void run(long cycles) {
    loop.runLockstep(cycles);
    loop.updateSnapshot();
  }
  const ArmSnapshot& snap() const { return loop.snapshot(); }
  void startPreset(const char* name) {
    Command c = Command::of(K::kSequenceStart);
    ASSERT_TRUE(planning::presetSequence(name, c.targets_sequence));
    c.expect_stops = snap().stops;
    ASSERT_TRUE(loop.post(c));
  }
  // Runs `cycles` cycles one by one and checks that the desired angles and the feed setpoint stay
  // exactly as they are now.
  void expectFrozen(long cycles, const char* what) {
    const Eigen::VectorXd desired = cycle.desired();
    const double feed = cycle.command().feed_setpoint_m;
    for (long k = 0; k < cycles; ++k) {
      loop.runLockstep(1);
      ASSERT_EQ(cycle.desired(), desired) << what << ": desired angles changed " << k + 1 << " cycles after the stop";
      ASSERT_EQ(cycle.command().feed_setpoint_m, feed) << what << ": feed setpoint changed";
    }
    loop.updateSnapshot();
  }
  // Acknowledge (if stopped) and start: the targets are the measured pose and stay so.
  void expectNothingResumes(const char* what) {
    if (snap().state == State::kFault || snap().state == State::kEStopped) {
      loop.post(Command::of(K::kAcknowledge));
      run(1);
      EXPECT_EQ(snap().state, State::kReady) << what;
      EXPECT_EQ(snap().desired_rad, snap().angles_rad.cwiseMax(-limit()).cwiseMin(limit()))
          << what << ": after the acknowledge the targets are the measured pose";
    }
    const Eigen::VectorXd pose = cycle.desired();
    loop.post(Command::of(K::kStart));
    run(1);
    EXPECT_EQ(snap().state, State::kRunning) << what;
    run(300);  // 3 s
    EXPECT_EQ(cycle.desired(), pose) << what << ": a target changed after Start";
    EXPECT_LT((snap().angles_rad - pose).cwiseAbs().maxCoeff(), 0.5 * kDeg) << what << ": the arm moved on";
    EXPECT_FALSE(snap().targets_sequence.active) << what;
  }
  double limit() const { return arm.controller.soft_limit_rad; }
};

TEST(TargetSequence, PresetsAreThePapersAndEvaluateOnControlTime) {
  planning::TargetSequence six;
  ASSERT_TRUE(planning::presetSequence("six-joint", six));
  planning::TargetSequence none;
  EXPECT_FALSE(planning::presetSequence("nonsense", none));
  const Eigen::VectorXd base = Eigen::VectorXd::Zero(24);
  Eigen::VectorXd out(24);
  six.evaluate(1.99, base, out);
  EXPECT_EQ(out[0], 10 * kDeg);
  EXPECT_EQ(out[2], 0.0) << "joint 2 steps at 2 s";
  six.evaluate(2.0, base, out);
  EXPECT_EQ(out[2], 10 * kDeg);
  six.evaluate(10.0, base, out);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out[2 * i], 10 * kDeg);
  EXPECT_EQ(out[12], 0.0);
  EXPECT_TRUE(six.finished(10.0));
  EXPECT_FALSE(six.finished(9.99));
  // The generator's sine runs until stopped; a check names the axis that would pass the limit.
  const planning::TargetSequence sine = planning::sineSequence("gen-sine", 5, 10 * kDeg, 4.0, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(sine.finished(1e9));
  Eigen::VectorXd near_limit = base;
  near_limit[5] = 20 * kDeg;
  EXPECT_EQ(sine.check(24, 28 * kDeg, base), "");
  EXPECT_EQ(sine.check(24, 28 * kDeg, near_limit), "joint 3 β would reach 30.0°, beyond the ±28.0° soft limit");
  EXPECT_NE(planning::stepSequence("s", 30, kDeg).check(24, 28 * kDeg, base).find("axis 30 is not on this arm"), std::string::npos);
}

TEST(MotionSources, TheSixJointPresetStepsTwoSecondsApartInTheLoop) {
  Loop f;
  f.startPreset("six-joint");
  f.run(1);
  EXPECT_TRUE(f.snap().targets_sequence.active);
  EXPECT_EQ(f.snap().desired_rad[0], 10 * kDeg);
  EXPECT_EQ(f.snap().desired_rad[2], 0.0);
  f.run(199);  // t = 1.99 s of the sequence
  EXPECT_EQ(f.snap().desired_rad[2], 0.0);
  f.run(1);
  EXPECT_EQ(f.snap().desired_rad[2], 10 * kDeg) << "joint 2 at 2.00 s";
  f.run(800);
  ASSERT_FALSE(f.snap().targets_sequence.active);
  EXPECT_EQ(f.snap().targets_sequence.last_end, End::kDone);
  EXPECT_NEAR(f.snap().targets_sequence.elapsed_s, 10.0, 1e-9);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.snap().desired_rad[2 * i], 10 * kDeg);
}

TEST(MotionSources, EStopDuringThePresetEndsItInTheSameCycle) {
  Loop f;
  f.startPreset("six-joint");
  f.run(300);  // joints 1 and 2 stepped; 3–6 to come
  ASSERT_TRUE(f.snap().targets_sequence.active);
  f.loop.emergencyStop();
  f.run(1);
  EXPECT_EQ(f.snap().state, State::kEStopped);
  EXPECT_FALSE(f.snap().targets_sequence.active);
  EXPECT_EQ(f.snap().targets_sequence.last_end, End::kCancelled);
  EXPECT_STREQ(f.snap().targets_sequence.last_cause.data(), "E-STOP");
  EXPECT_EQ(f.snap().desired_rad, f.snap().angles_rad.cwiseMax(-f.limit()).cwiseMin(f.limit()))
      << "the stop makes the targets the measured pose";
  f.expectFrozen(1000, "E-STOP during six-joint");  // past the 10 s of the sequence
  for (int i = 2; i < 6; ++i) EXPECT_LT(std::abs(f.snap().desired_rad[2 * i]), 1 * kDeg) << "joint " << i + 1;
  f.expectNothingResumes("E-STOP during six-joint");
}

TEST(MotionSources, AFaultDuringTheSinePresetEndsItAndNamesTheFault) {
  Loop f;
  f.startPreset("sine");
  f.run(150);
  f.hw.injectFault(17, 0, "no feedback from drive 17 for 3 cycles");
  f.run(1);
  EXPECT_EQ(f.snap().state, State::kFault);
  EXPECT_EQ(f.snap().targets_sequence.last_end, End::kCancelled);
  EXPECT_STREQ(f.snap().targets_sequence.last_cause.data(), "fault: no feedback from drive 17 for 3 cycles");
  f.expectFrozen(500, "fault during the sine");
  f.expectNothingResumes("fault during the sine");
}

TEST(MotionSources, HoldDuringTheGeneratorEndsItAndStartDoesNotResumeIt) {
  Loop f;
  Command c = Command::of(K::kSequenceStart);
  c.targets_sequence = planning::sineSequence("gen-sine", 3, 8 * kDeg, 2.0, std::numeric_limits<double>::infinity());
  c.base_is_desired = true;
  f.loop.post(c);
  f.run(120);
  ASSERT_TRUE(f.snap().targets_sequence.active);
  EXPECT_NE(f.snap().desired_rad[3], 0.0);
  f.loop.post(Command::of(K::kHold));
  f.run(1);
  EXPECT_EQ(f.snap().state, State::kHolding);
  EXPECT_STREQ(f.snap().targets_sequence.last_cause.data(), "Hold");
  f.expectFrozen(400, "Hold during the generator");
  f.expectNothingResumes("Hold during the generator");
}

TEST(MotionSources, EStopDuringAPathStopsItForGoodAndTheFeedWhereItIs) {
  Loop f;
  planning::FeedSettings feed;
  feed.speed_m_s = 0.05;
  f.loop.setPath(std::make_unique<planning::PathExecution>(f.arm, planning::paperLikePath(planning::straightTipX(f.arm)), feed));
  f.run(100);  // the arm, enabled hanging, settles at the straight targets first
  f.loop.post(Command::of(K::kPathStart));
  f.run(200);
  ASSERT_EQ(f.snap().path.phase, planning::PathPhase::kFeedingIn) << f.snap().path.refusal.data();
  ASSERT_GT(f.snap().feed_m, 0.03);
  f.loop.emergencyStop();
  f.run(1);
  EXPECT_EQ(f.snap().path.phase, planning::PathPhase::kStopped);
  EXPECT_EQ(f.cycle.command().feed_setpoint_m, f.cycle.reading().feed_m) << "the feed is held where it is";
  const double ref = f.snap().path.feed_ref_m;
  f.expectFrozen(300, "E-STOP during a path");
  EXPECT_EQ(f.snap().path.feed_ref_m, ref);
  // Resume is refused (the run is over); the acknowledge and Start leave the arm where it is.
  f.loop.post(Command::of(K::kPathResume));
  f.expectNothingResumes("E-STOP during a path");
  EXPECT_EQ(f.snap().path.phase, planning::PathPhase::kStopped);
  EXPECT_EQ(f.snap().path.feed_ref_m, ref);
  // The way out is explicit: reverse retraces the path to its start.
  f.loop.post(Command::of(K::kPathReverse));
  f.run(2000);
  EXPECT_EQ(f.snap().path.phase, planning::PathPhase::kDone);
  EXPECT_EQ(f.snap().path.feed_ref_m, 0.0);
  EXPECT_LT(f.snap().feed_m, 0.002);
}

// The virtual fixture in the loop (issue 16): a path fed into a ball on the feed axis is held at
// the margin, the path pauses (nothing runs on ahead of the arm), and Reverse out backs away.
TEST(MotionSources, AtTheFixturesMarginAPathPausesAndReverseOutBacksAway) {
  Loop f;
  const env::Environment ball = env::test::oneBall({2.35, 0, 0}, 0.05);  // its surface 0.30 m ahead of the tip at 2.0 m
  env::Clearance clearance(ball, f.arm);
  env::Fixture fixture(clearance, env::FixtureSettings{.margin_m = 0.02});
  f.cycle.setFixture(&fixture);
  f.loop.setEnvironment(&clearance, &fixture);
  planning::FeedSettings feed;
  feed.speed_m_s = 0.05;
  f.loop.setPath(std::make_unique<planning::PathExecution>(f.arm, planning::straightPath(0.5, planning::straightTipX(f.arm)), feed));
  f.run(100);
  EXPECT_NEAR(f.snap().clearance.now.distance_m, 0.35 - 0.05 - 0.04, 0.002);
  f.loop.post(Command::of(K::kPathStart));
  int cycles = 0;
  while (!f.snap().clearance.fixture_holding && cycles < 3000) {
    f.run(1);
    ++cycles;
  }
  ASSERT_TRUE(f.snap().clearance.fixture_holding) << "feed " << f.snap().feed_m;
  EXPECT_EQ(f.snap().clearance.fixture_stops, 1u);
  EXPECT_EQ(f.snap().state, State::kRunning);  // held under control, not stopped
  f.run(200);  // the path's feed reference brakes to rest
  EXPECT_EQ(f.snap().path.phase, planning::PathPhase::kPaused);
  EXPECT_GE(f.snap().clearance.now.distance_m, 0.02);  // the measured body, outside the margin
  EXPECT_LT(f.snap().clearance.now.distance_m, 0.02 + 0.003 + 0.002);
  EXPECT_EQ(std::string(f.snap().clearance.fixture_text.data()).rfind("link 12 would come within", 0), 0u);
  // Backing out is admitted: the path retraces to its start.
  f.loop.post(Command::of(K::kPathReverse));
  f.run(1500);
  EXPECT_EQ(f.snap().path.phase, planning::PathPhase::kDone);
  EXPECT_FALSE(f.snap().clearance.fixture_holding);
  EXPECT_LT(f.snap().feed_m, 0.002);
}

TEST(MotionSources, WhatWasAskedBeforeAStopIsRefusedAfterIt) {
  Loop f;
  const std::uint64_t seen = f.snap().stops;
  f.loop.emergencyStop();
  f.run(1);
  f.loop.post(Command::of(K::kAcknowledge));
  f.loop.post(Command::of(K::kStart));
  f.run(5);
  ASSERT_EQ(f.snap().state, State::kRunning);
  // A demo's next stage, sent with the stop count it saw before the E-STOP.
  Command late = Command::of(K::kSequenceStart);
  ASSERT_TRUE(planning::presetSequence("alpha-step", late.targets_sequence));
  late.expect_stops = seen;
  f.loop.post(late);
  f.run(100);
  EXPECT_FALSE(f.snap().targets_sequence.active);
  EXPECT_EQ(f.snap().stale_commands, 1u);
  EXPECT_LT(std::abs(f.snap().desired_rad[0]), 1 * kDeg) << "α1 stays where it was";
  // Sent with the present count, it runs.
  late.expect_stops = f.snap().stops;
  f.loop.post(late);
  f.run(1);
  EXPECT_EQ(f.snap().desired_rad[0], 10 * kDeg);
  EXPECT_EQ(f.snap().targets_sequence.last_end, End::kDone);
}

TEST(MotionSources, SequencesAreRefusedWithTheReasonAndTargetsWaitForTheAcknowledge) {
  Loop f;
  // Beyond the soft limit from the present targets: refused, nothing moves.
  Command c = Command::of(K::kSequenceStart);
  c.targets_sequence = planning::stepSequence("gen-step", 0, 30 * kDeg);
  c.base_is_desired = true;
  f.loop.post(c);
  f.run(1);
  EXPECT_EQ(f.snap().targets_sequence.last_end, End::kRefused);
  EXPECT_STREQ(f.snap().targets_sequence.last_cause.data(), "joint 1 α would reach 30.0°, beyond the ±28.0° soft limit");
  EXPECT_EQ(f.snap().desired_rad[0], 0.0);
  // The operator's own targets take over from a running sequence.
  f.startPreset("sine");
  f.run(50);
  Command t = Command::of(K::kSetTargets);
  t.targets_rad[4] = 2 * kDeg;
  f.loop.post(t);
  f.run(50);
  EXPECT_FALSE(f.snap().targets_sequence.active);
  EXPECT_STREQ(f.snap().targets_sequence.last_cause.data(), "operator: new targets");
  EXPECT_EQ(f.snap().desired_rad[4], 2 * kDeg);
  EXPECT_EQ(f.snap().desired_rad[0], 0.0);
  // E-stopped: targets and sequences are refused until the acknowledge.
  f.loop.emergencyStop();
  f.run(1);
  t.targets_rad[4] = 5 * kDeg;
  f.loop.post(t);
  f.startPreset("alpha-step");
  f.run(10);
  EXPECT_EQ(f.snap().refused_targets, 1u);
  EXPECT_EQ(f.snap().targets_sequence.last_end, End::kRefused);
  EXPECT_STREQ(f.snap().targets_sequence.last_cause.data(), "the arm is not running: start it first");
  EXPECT_LT(std::abs(f.snap().desired_rad[4] - 2 * kDeg), 0.5 * kDeg);
}

// Steering live (steer_source.h): the loop's third motion source.
planning::SteerCommand steerCmd(double feed_mm_s, double yaw_deg_per_m = 0) {
  return {feed_mm_s / 1000.0, yaw_deg_per_m * kDeg, 0.0};
}
void steer(Loop& f, const planning::SteerCommand& c) {
  Command k = Command::of(K::kSteerInput);
  k.steer = c;
  ASSERT_TRUE(f.loop.post(k));
}

TEST(MotionSources, SteeringFollowsTheInputAndANewCommandReachesTheSetpointsInTheNextCycle) {
  // Two identical lockstep runs (the simulated arm is deterministic); one of them gets a new yaw.
  Loop a, b;
  for (Loop* f : {&a, &b}) {
    f->run(100);
    f->loop.post(Command::of(K::kSteerBegin));
    f->run(1);
    ASSERT_TRUE(f->snap().steer.active) << f->snap().steer.refusal.data();
    // From rest, a feed command moves the feed setpoint in the cycle that takes it.
    const double before = f->cycle.command().feed_setpoint_m;
    steer(*f, steerCmd(20, 30));
    f->loop.runLockstep(1);
    EXPECT_GT(f->cycle.command().feed_setpoint_m, before);
  }
  for (int k = 0; k < 150; ++k) {
    if (k % 5 == 0) {  // the console sends the held input again every 50 ms
      steer(a, steerCmd(20, 30));
      steer(b, steerCmd(20, 30));
    }
    a.loop.runLockstep(1);
    b.loop.runLockstep(1);
  }
  ASSERT_EQ(a.cycle.desired(), b.cycle.desired());
  steer(a, steerCmd(20, 30));
  steer(b, steerCmd(20, 120));
  int cycles = 0;
  while (a.cycle.desired() == b.cycle.desired() && cycles < 10) {
    a.loop.runLockstep(1);
    b.loop.runLockstep(1);
    ++cycles;
  }
  EXPECT_LE(cycles, 2) << "the new yaw reached the joint targets " << cycles << " cycles after it was posted";
  EXPECT_EQ(cycles, 1);
  b.run(0);
  EXPECT_TRUE(b.snap().steer.active);
  EXPECT_GT(b.snap().steer.leader_points, 0);
  EXPECT_NEAR(b.snap().steer.applied.yaw_rad_per_m, 120 * kDeg, 1e-12);
}

TEST(MotionSources, SteeringInputThatStopsArrivingReleasesItAndTheFeedBrakesToRest) {
  Loop f;
  f.run(100);
  f.loop.post(Command::of(K::kSteerBegin));
  steer(f, steerCmd(40));
  f.run(20);  // at speed (0.2 s at 0.2 m/s² reaches 40 mm/s)
  ASSERT_NEAR(f.snap().steer.feed_speed_m_s, 0.04, 1e-9);
  // No more input: released after kInputTimeout_s, then braked at the feed's acceleration limit.
  const long timeout = static_cast<long>(std::ceil(SteerSource::kInputTimeout_s * f.arm.controller.rate_hz));
  const long braking = static_cast<long>(std::ceil(0.04 / (f.arm.feed.max_accel_m_s2 / f.arm.controller.rate_hz)));
  f.run(timeout - 20);  // the cycle that took the input, then the timeout's cycles
  EXPECT_FALSE(f.snap().steer.input_timed_out);
  f.run(1);
  EXPECT_TRUE(f.snap().steer.input_timed_out);
  f.run(braking);
  EXPECT_EQ(f.snap().steer.feed_speed_m_s, 0.0);
  f.expectFrozen(100, "steering released by the timeout");
  EXPECT_TRUE(f.snap().steer.active);  // still steering, at rest: a new input goes on
  steer(f, steerCmd(20));
  f.run(10);
  EXPECT_GT(f.snap().steer.feed_speed_m_s, 0.0);
}

TEST(MotionSources, EStopWhileSteeringEndsItForGoodWithTheFeedWhereItIs) {
  Loop f;
  f.run(100);
  f.loop.post(Command::of(K::kSteerBegin));
  for (int k = 0; k < 40; ++k) {
    steer(f, steerCmd(30, 90));
    f.run(5);
  }
  ASSERT_GT(f.snap().feed_m, 0.03);
  f.loop.emergencyStop();
  steer(f, steerCmd(30, 90));  // still held: the stop is final anyway
  f.run(1);
  EXPECT_FALSE(f.snap().steer.active);
  EXPECT_STREQ(f.snap().steer.end_cause.data(), "E-STOP");
  EXPECT_EQ(f.cycle.command().feed_setpoint_m, f.cycle.reading().feed_m) << "the feed is held where it is";
  f.expectFrozen(300, "E-STOP while steering");
  f.expectNothingResumes("E-STOP while steering");
  EXPECT_FALSE(f.snap().steer.active);
}

TEST(MotionSources, SteeringIsOneSourceAtATime) {
  Loop f;
  f.run(100);
  // Not while a preset runs.
  f.startPreset("sine");
  f.run(2);
  f.loop.post(Command::of(K::kSteerBegin));
  f.run(1);
  EXPECT_FALSE(f.snap().steer.active);
  EXPECT_EQ(f.snap().steer.refusals, 1u);
  EXPECT_STREQ(f.snap().steer.refusal.data(), "a target sequence is running: stop it first");
  f.loop.post(Command::of(K::kSequenceStop));
  f.run(100);
  f.loop.post(Command::of(K::kSteerBegin));
  f.run(1);
  ASSERT_TRUE(f.snap().steer.active);
  // While it moves the arm: a preset and joint targets are refused, the feed too.
  steer(f, steerCmd(20));
  f.run(5);
  f.startPreset("sine");
  Command t = Command::of(K::kSetTargets);
  t.targets_rad[0] = 5 * kDeg;
  f.loop.post(t);
  f.run(1);
  EXPECT_FALSE(f.snap().targets_sequence.active);
  EXPECT_STREQ(f.snap().targets_sequence.last_cause.data(), "steering is active: end it first");
  EXPECT_EQ(f.snap().steer.refusals, 2u);
  EXPECT_NE(f.cycle.desired()[0], 5 * kDeg);
  // End: released, it ends once the feed is at rest, and the operator's targets rule again.
  f.loop.post(Command::of(K::kSteerEnd));
  f.run(1);
  EXPECT_TRUE(f.snap().steer.active);
  f.run(20);
  EXPECT_FALSE(f.snap().steer.active);
  EXPECT_STREQ(f.snap().steer.end_cause.data(), "operator: end");
  f.loop.post(t);
  f.run(1);
  EXPECT_EQ(f.cycle.desired()[0], 5 * kDeg);
}

// Tip pointing and Cartesian jog on the simulated arm (the simulator's true angles): the tip moves
// along the commanded axis within 5 % of the commanded distance, the base-side joints stay.
Eigen::Vector3d trueTip(Loop& f, Eigen::Vector3d* direction = nullptr) {
  model::ArmPose pose;
  model::forwardKinematics(f.arm, f.hw.truth()->angles_rad, f.cycle.reading().feed_m, pose);
  if (direction) *direction = pose.link_rotation.back().col(0);
  return pose.tip_m;
}
void tipInput(Loop& f, const Eigen::Vector3d& c) {
  Command k = Command::of(K::kSteerInput);
  k.tip_command = {c.x(), c.y(), c.z()};
  ASSERT_TRUE(f.loop.post(k));
}
// `c` for `seconds` (sent again every 50 ms, as the console does), then released; 3 s to settle.
void holdTipInput(Loop& f, const Eigen::Vector3d& c, double seconds) {
  for (int k = 0; k < std::lround(seconds / 0.05); ++k) {
    tipInput(f, c);
    f.run(5);
  }
  tipInput(f, Eigen::Vector3d::Zero());
  f.run(300);
}

TEST(MotionSources, CartesianJogMovesTheTrueTipAlongTheAxisWithinFivePercent) {
  for (int axis = 1; axis < 3; ++axis) {
    Loop f;
    f.run(300);  // settled at the straight targets
    Command b = Command::of(K::kSteerBegin);
    b.steer_mode = static_cast<std::uint8_t>(ArmSnapshot::SteerState::Mode::kJog);
    f.loop.post(b);
    f.run(1);
    ASSERT_TRUE(f.snap().steer.active) << f.snap().steer.refusal.data();
    ASSERT_EQ(f.snap().steer.mode, ArmSnapshot::SteerState::Mode::kJog);
    const Eigen::Vector3d start = trueTip(f);
    const Eigen::VectorXd base_start = f.hw.truth()->angles_rad.head(12);
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    v[axis] = 0.01;
    holdTipInput(f, v, 4.0);  // 40 mm
    const Eigen::Vector3d moved = trueTip(f) - start;
    EXPECT_NEAR(moved[axis], 0.04, 0.04 * 0.05) << "axis " << axis;
    EXPECT_LT((moved - moved[axis] * Eigen::Vector3d::Unit(axis)).norm(), 0.04 * 0.05) << "axis " << axis;
    const double base_deg = (f.hw.truth()->angles_rad.head(12) - base_start).cwiseAbs().maxCoeff() / kDeg;
    EXPECT_LT(base_deg, 0.5) << "axis " << axis;
    std::printf("jog along %c: moved %.2f mm (of 40), off the axis %.2f mm, base-side joints %.3f deg\n", "xyz"[axis],
                1000 * moved[axis], 1000 * (moved - moved[axis] * Eigen::Vector3d::Unit(axis)).norm(), base_deg);
  }
}

TEST(MotionSources, TipPointingTurnsTheTrueTipAndHoldsTheRestOfTheBody) {
  Loop f;
  f.run(300);
  Command b = Command::of(K::kSteerBegin);
  b.steer_mode = static_cast<std::uint8_t>(ArmSnapshot::SteerState::Mode::kPoint);
  f.loop.post(b);
  f.run(1);
  ASSERT_TRUE(f.snap().steer.active) << f.snap().steer.refusal.data();
  Eigen::Vector3d d0, d;
  trueTip(f, &d0);
  const Eigen::VectorXd body_start = f.hw.truth()->angles_rad.head(18);
  const double feed = f.cycle.command().feed_setpoint_m;
  holdTipInput(f, Eigen::Vector3d(0, 0.2, 0), 1.0);  // yaw 0.2 rad/s for 1 s: 0.2 rad
  trueTip(f, &d);
  const double turned = std::acos(std::clamp(d.dot(d0), -1.0, 1.0));
  EXPECT_NEAR(turned, 0.2, 0.2 * 0.05);
  EXPECT_GT(d.y(), 0.0);  // toward the tip's +y
  std::printf("pointing: turned %.4f rad (of 0.2), joints 1-9 moved %.3f deg\n", turned,
              (f.hw.truth()->angles_rad.head(18) - body_start).cwiseAbs().maxCoeff() / kDeg);
  EXPECT_LT((f.hw.truth()->angles_rad.head(18) - body_start).cwiseAbs().maxCoeff(), 0.5 * kDeg);
  EXPECT_EQ(f.cycle.command().feed_setpoint_m, feed);
  // Modes switch only at rest: at rest now, follow the leader begins from here.
  Command g = Command::of(K::kSteerBegin);
  g.steer_mode = static_cast<std::uint8_t>(ArmSnapshot::SteerState::Mode::kFollow);
  f.loop.post(g);
  f.run(1);
  EXPECT_EQ(f.snap().steer.mode, ArmSnapshot::SteerState::Mode::kFollow);
  EXPECT_TRUE(f.snap().steer.active);
}

}  // namespace
}  // namespace cdhm::runtime
