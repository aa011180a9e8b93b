// CanArm against the emulated nodes in the same process (LoopbackTransport, simulated time): the
// connect sequence, enabling without a jump, the bus budget, every watchdog with its timing in
// cycles (deterministic here; tests/integration repeats the faults over virtualcan), and the
// property test of the setpoints sent.

#include "core/can/can_arm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "app/armsim/simulator_plant.h"
#include "core/can/cia402.h"
#include "core/can/drive_pdo.h"
#include "core/can/emcy.h"
#include "core/can/heartbeat.h"
#include "core/can/emulation/loopback_transport.h"
#include "core/can/emulation/node_set.h"
#include "core/io/arm_file.h"
#include "core/runtime/control_cycle.h"
#include "tests/support/ideal_plant.h"
#include "tests/support/sanitizers.h"
#include "tests/support/test_arm.h"
#include "tests/core/can/can_arm_rig.h"

namespace cdhm::can {
namespace {

TEST(CanArm, ConfiguresStartsAndEnablesEveryNodeWithoutMovingAnything) {
  Rig r;
  // Where the simulated arm's motors are before anything is sent (the drives' encoders).
  auto& sim = static_cast<armsim::SimulatorPlant&>(*r.plant).simulator();
  Eigen::VectorXd motors(r.arm.cables());
  sim.motorPositions(motors);
  std::vector<std::int32_t> before;
  for (const can::DriveSpec& d : r.map.drives)
    before.push_back(static_cast<std::int32_t>(
        std::llround(d.isFeed() ? sim.feedPosition() * r.arm.feed.counts_per_m
                                : motors[d.cable] * r.arm.motors.countsPerMetre())));
  ASSERT_NE(before[0], 0) << "the test needs drives that start away from 0";
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  for (int i = 0; i < r.nodes->driveCount(); ++i) {
    const can::emulation::EmulatedDrive& d = r.nodes->drive(i);
    EXPECT_EQ(d.nmtState(), can::NmtState::kOperational);
    EXPECT_EQ(d.driveState(), can::DriveState::kOperationEnabled) << i;
    EXPECT_EQ(d.modeOfOperation(), -1);
    EXPECT_EQ(d.demandCounts(), d.actualPosition())
        << "drive " << i << ": enabling moved the servo's demand";
    EXPECT_EQ(d.lastEmergencyCode(), 0);
  }
  for (int b = 0; b < r.nodes->boardCount(); ++b)
    EXPECT_EQ(r.nodes->board(b).nmtState(), can::NmtState::kOperational);
  const hw::ArmReading reading = holdFor(r, 50);
  EXPECT_FALSE(reading.fault.active()) << reading.fault.text.data();
  // Nothing moved but the feed, which was homed (its encoder counted from 0 at power-on): it is
  // at its home position now, in the drive's counts and the plant's.
  const int feed = r.map.driveIndex(can::DriveSpec::kFeed);
  const auto home = static_cast<std::int32_t>(std::llround(r.arm.feed.homePositionM() * r.arm.feed.counts_per_m));
  EXPECT_TRUE(r.can_arm->feedHomed());
  for (int i = 0; i < r.nodes->driveCount(); ++i)
    EXPECT_NEAR(r.nodes->drive(i).actualPosition(), i == feed ? home : before[static_cast<std::size_t>(i)], 2)
        << "drive " << i << " moved";
  // (Homing ends when the motor is within 10 counts of the home point: 2.4 µm of feed.)
  EXPECT_NEAR(sim.feedPosition(), r.arm.feed.homePositionM(), 10.5 / r.arm.feed.counts_per_m);
  // Counts became metres and calibrated angles.
  const int d1 = r.driveOfCable(0);
  EXPECT_NEAR(reading.motor_m[0],
              r.nodes->drive(d1).actualPosition() / r.arm.motors.countsPerMetre(), 1e-12);
  EXPECT_EQ(r.can_arm->counters().missed, 0u);
  EXPECT_EQ(r.can_arm->counters().rejected, 0u);
}

TEST(CanArm, RefusesARateBeyondSeventyPercentBusLoadAndSaysTheLoad) {
  Rig r(true, 400);  // two virtual interfaces: 4 × 48 % at 400 Hz
  r.loop->setRecording(true);
  std::string error;
  EXPECT_FALSE(r.can_arm->connect(error));
  EXPECT_NE(error.find("refused: the control rate 400 Hz exceeds 70.0 %"), std::string::npos)
      << error;
  EXPECT_NE(error.find("can0 (buses can0, can1): 191.2 % at 400 Hz (up to 144 Hz within 70.0 %)"),
            std::string::npos)
      << error;
  EXPECT_TRUE(r.loop->sent().empty()) << "nothing may be sent at a rate the buses cannot carry";
  // The same rate on the paper's four buses is within budget.
  Rig four(true, 250, "socketcan");
  EXPECT_TRUE(four.can_arm->connect(error)) << error;
  EXPECT_NE(four.can_arm->busLoadReport().find("can3 (bus can3): 63.3 % at 250 Hz (up to 277 Hz"),
            std::string::npos)
      << four.can_arm->busLoadReport();
}

TEST(CanArm, AFeedbackFrameMissingOneCycleIsCountedThreeIsAFault) {
  Rig r;
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  const std::uint64_t s = r.can_arm->syncCount();
  r.fault(("drop,node=5,at=" + std::to_string(s + 10)).c_str());
  r.fault(("drop,node=6,at=" + std::to_string(s + 30) + ",count=3").c_str());
  holdFor(r, 20);
  const int i5 = r.can_arm->nodeIndex(0, 5);
  EXPECT_EQ(r.can_arm->nodes()[static_cast<std::size_t>(i5)].missed, 1u);
  EXPECT_FALSE(r.can_arm->fault().active()) << r.can_arm->fault().text.data();
  holdFor(r, 20);
  ASSERT_TRUE(r.can_arm->fault().active());
  EXPECT_EQ(r.can_arm->fault().kind, hw::ArmFault::Kind::kFeedbackLost);
  EXPECT_EQ(r.can_arm->fault().node, 6);
  EXPECT_EQ(r.can_arm->faultCycle(), s + 32)
      << "missing at SYNC s+30, s+31, s+32: fault at the third";
  EXPECT_STREQ(r.can_arm->fault().text.data(),
               "no feedback from drive 6 (cable 6) on can0 for 3 cycles");
}

TEST(CanArm, EveryOtherWatchdogFiresAtItsCycle) {
  struct Case {
    const char* fault;  // at SYNC s+10
    hw::ArmFault::Kind kind;
    int node;
    std::uint64_t cycles_after;  // fault cycle − injection cycle
    const char* text;
  };
  const Case cases[] = {
      {"silence,node=0x41", hw::ArmFault::Kind::kFeedbackLost, 0x41, 2,
       "no feedback from sensor board 0x41 on can0 for 3"},
      {"power-off,node=12", hw::ArmFault::Kind::kFeedbackLost, 12, 2,
       "no feedback from drive 12 (cable 12) on can1 (interface can0)"},
      {"reboot,node=20", hw::ArmFault::Kind::kBootUp, 20, 0,
       "boot-up of drive 20 (cable 20) on can2 (interface can1) mid-run"},
      {"emcy,node=7,code=0x8611", hw::ArmFault::Kind::kEmergency, 7, 0,
       "EMCY 0x8611 (following error) from drive 7"},
      {"emcy,node=37,code=0x2310", hw::ArmFault::Kind::kEmergency, 37, 0, "EMCY 0x2310 (over-current"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.fault);
    Rig r(true);
    std::string error;
    ASSERT_TRUE(r.can_arm->connect(error)) << error;
    const std::uint64_t at = r.can_arm->syncCount() + 10;
    r.fault((std::string(c.fault) + ",at=" + std::to_string(at)).c_str());
    holdFor(r, 20);
    ASSERT_TRUE(r.can_arm->fault().active());
    EXPECT_EQ(r.can_arm->fault().kind, c.kind) << r.can_arm->fault().text.data();
    EXPECT_EQ(r.can_arm->fault().node, c.node);
    EXPECT_EQ(r.can_arm->faultCycle(), at + c.cycles_after);
    EXPECT_NE(std::string(r.can_arm->fault().text.data()).find(c.text), std::string::npos)
        << r.can_arm->fault().text.data();
  }
}

TEST(CanArm, APoweredOffDriveLosesItsHeartbeatAfter250ms) {
  Rig r(true);
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  const std::uint64_t at = r.can_arm->syncCount() + 10;
  r.fault(("power-off,node=3,at=" + std::to_string(at)).c_str());
  holdFor(r, 60);
  const CanNodeStatus& s = r.can_arm->nodes()[static_cast<std::size_t>(r.can_arm->nodeIndex(0, 3))];
  ASSERT_TRUE(s.heartbeat_lost);
  const CanArmEvent* lost = nullptr;
  for (const CanArmEvent& e : r.can_arm->events())
    if (e.fault.kind == hw::ArmFault::Kind::kHeartbeatLost && e.fault.node == 3) lost = &e;
  ASSERT_NE(lost, nullptr);
  // The last heartbeat came at most 100 ms (10 cycles) before the power-off; the fault comes 26
  // cycles (> 250 ms at 100 Hz) after it.
  EXPECT_EQ(lost->cycle - s.last_heartbeat_cycle, 26u);
  EXPECT_GE(lost->cycle, at + 16);
  EXPECT_LE(lost->cycle, at + 26);
  // The feedback watchdog was first.
  EXPECT_EQ(r.can_arm->fault().kind, hw::ArmFault::Kind::kFeedbackLost);
}

TEST(CanArm, RejectsAndCountsCorruptedAndDuplicatedFrames) {
  Rig r(true);
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  const std::uint64_t s = r.can_arm->syncCount();
  r.fault(("corrupt,node=4,at=" + std::to_string(s + 5)).c_str());
  r.fault(("corrupt,node=0x42,at=" + std::to_string(s + 6) + ",mode=range").c_str());
  r.fault(("duplicate,node=9,at=" + std::to_string(s + 7) + ",count=2").c_str());
  holdFor(r, 12);
  const auto& n = r.can_arm->nodes();
  const CanNodeStatus& d4 = n[static_cast<std::size_t>(r.can_arm->nodeIndex(0, 4))];
  const CanNodeStatus& b42 = n[static_cast<std::size_t>(r.can_arm->nodeIndex(0, 0x42))];
  const CanNodeStatus& d9 = n[static_cast<std::size_t>(r.can_arm->nodeIndex(0, 9))];
  EXPECT_EQ(d4.rejected, 1u);
  EXPECT_EQ(d4.missed, 1u);  // the rejected frame is no feedback
  EXPECT_EQ(b42.rejected, 1u);
  EXPECT_EQ(d9.duplicates, 2u);
  EXPECT_EQ(d9.missed, 0u);
  EXPECT_EQ(r.can_arm->counters().rejected, 2u);
  EXPECT_EQ(r.can_arm->counters().duplicates, 2u);
  // Frames of nodes the map does not know are counted, not used.
  r.loop->injectFrame(0, can::encodeDriveFeedback(99, 0x0027, 0));
  holdFor(r, 1);
  EXPECT_EQ(r.can_arm->counters().unexpected, 1u);
  EXPECT_FALSE(r.can_arm->fault().active()) << r.can_arm->fault().text.data();
}

TEST(CanArm, BusEventsAreFaultsNamingTheInterface) {
  Rig r(true);
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  can::BusEvent e;
  e.kind = can::BusEvent::Kind::kBusOff;
  e.bus = 1;
  std::snprintf(e.text.data(), e.text.size(), "can1: bus-off");
  r.loop->injectEvent(e);
  holdFor(r, 1);
  ASSERT_TRUE(r.can_arm->fault().active());
  EXPECT_EQ(r.can_arm->fault().kind, hw::ArmFault::Kind::kBus);
  EXPECT_EQ(r.can_arm->fault().bus, 2);  // the first arm bus on interface can1
  EXPECT_STREQ(r.can_arm->fault().text.data(), "can1: bus-off");
}

TEST(CanArm, ANonFiniteCommandKeepsTheLastSetpoint) {
  Rig r(true);
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  hw::ArmReading reading(r.arm);
  r.can_arm->read(0, reading);
  r.loop->setRecording(true);
  hw::ArmCommand cmd(r.arm);
  cmd.motor_setpoint_m = reading.motor_m;
  cmd.motor_setpoint_m[4] = std::nan("");
  cmd.motor_setpoint_m[5] = 1e300;
  cmd.feed_setpoint_m = reading.feed_m;
  r.can_arm->write(0, cmd);
  const double cpm = r.arm.motors.countsPerMetre();
  for (const auto& f : r.loop->sent()) {
    const auto sp = can::decodePositionSetpoint(f.frame);
    if (!sp.ok()) continue;
    const auto one_step =
        static_cast<std::int64_t>(std::floor(r.arm.motors.max_speed_m_s * 0.01 * cpm));
    if (sp->node == 5) {
      EXPECT_EQ(sp->position_counts, std::llround(reading.motor_m[4] * cpm));
    }
    if (sp->node == 6) {
      EXPECT_EQ(sp->position_counts, std::llround(reading.motor_m[5] * cpm) + one_step);
    }
  }
}


// Property: over ≥ 10⁵ random operator inputs (10⁴ under the sanitizers: 104 s there, the longest
// test of CI's sanitize stage, for the same code), every setpoint on the bus stays within the travel
// around the latched status and changes by at most v_max·dt from the one before.
TEST(CanArmProperty, EverySetpointSentStaysWithinTravelAndSpeed) {
  Rig r(true);
  const model::ArmModel& arm = r.arm;
  runtime::ControlCycle cycle(arm, *r.can_arm);
  std::string error;
  ASSERT_TRUE(cycle.connect(error)) << error;
  const double dt = 0.01;
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long k = 0;
  cycle.step(k++ * dt, dt);
  ASSERT_TRUE(cycle.latchWithoutPretension());
  cycle.step(k++ * dt, dt);
  ASSERT_EQ(cycle.state(), runtime::State::kReady);
  const Eigen::VectorXd zero = cycle.reading().motor_m;  // the latched status
  ASSERT_TRUE(cycle.start());

  std::vector<std::int64_t> prev(r.map.drives.size(), INT64_MIN);
  const double cpm = arm.motors.countsPerMetre(), feed_cpm = arm.feed.counts_per_m;
  const std::int64_t step =
      static_cast<std::int64_t>(std::floor(arm.motors.max_speed_m_s * dt * cpm));
  const std::int64_t feed_step =
      static_cast<std::int64_t>(std::floor(arm.feed.max_speed_m_s * dt * feed_cpm));
  long checked = 0, moving = 0;
  Eigen::VectorXd desired(arm.angles());
  r.loop->setRecording(true);
  const long kInputs = ::cdhm::test::sanitizedCount(100000);
  for (long input = 0; input < kInputs; ++input) {
    // One random operator input, then a cycle.
    const double p = u(rng);
    const double lim = 1.5 * arm.controller.soft_limit_rad;
    if (p < 0.55) {
      for (int a = 0; a < arm.angles(); ++a)
        desired[a] = (u(rng) < 0.3 ? 0.0 : (2 * u(rng) - 1) * lim);
      cycle.setDesired(desired);
    } else if (p < 0.65) {
      model::ControllerParams params = arm.controller;
      params.k_theta_per_s = 20 * u(rng);
      params.k_eps_per_s = 20 * u(rng);
      params.max_speed_m_s = arm.motors.max_speed_m_s * (0.05 + 0.95 * u(rng));
      cycle.setParams(params);
    } else if (p < 0.70)
      cycle.hold();
    else if (p < 0.80)
      cycle.start();
    else if (p < 0.83)
      cycle.emergencyStop();
    else if (p < 0.88) {
      // Acknowledge, and start again as an operator would: the ideal plant's sensors walk at random
      // whatever the motors do, so the sensor-consistency monitor finds one stuck now and then and
      // holds the arm (Fault), and an acknowledge alone would leave it Ready.
      cycle.acknowledge();
      if (u(rng) < 0.5) cycle.start();
    } else if (p < 0.93)
      cycle.setFeedSetpoint(arm.feed.travel_min_m - 0.5 + 2.0 * u(rng));
    r.loop->clearSent();
    cycle.step(k++ * dt, dt);
    if (cycle.state() == runtime::State::kRunning) ++moving;
    for (const auto& f : r.loop->sent()) {
      const can::Result<can::PositionSetpoint> sp = can::decodePositionSetpoint(f.frame);
      if (!sp.ok()) continue;
      const int i = r.can_arm->nodeIndex(f.bus, sp->node);
      ASSERT_GE(i, 0);
      const CanNodeStatus& s = r.can_arm->nodes()[static_cast<std::size_t>(i)];
      const std::int64_t c = sp->position_counts;
      std::int64_t& last = prev[static_cast<std::size_t>(i)];
      if (last != INT64_MIN) {
        ASSERT_LE(std::abs(c - last), s.cable < 0 ? feed_step : step)
            << "input " << input << ": " << r.can_arm->describe(i) << " jumped from " << last
            << " to " << c;
      }
      last = c;
      if (s.cable < 0) {
        ASSERT_GE(c / feed_cpm, arm.feed.travel_min_m - 1 / feed_cpm);
        ASSERT_LE(c / feed_cpm, arm.feed.travel_max_m + 1 / feed_cpm);
      } else {
        const double l = c / cpm - zero[s.cable];
        ASSERT_GE(l, arm.motors.travel_min_m - 1 / cpm)
            << "input " << input << " cable " << s.cable + 1;
        ASSERT_LE(l, arm.motors.travel_max_m + 1 / cpm)
            << "input " << input << " cable " << s.cable + 1;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 37 * kInputs);
  EXPECT_GT(moving, kInputs / 10)
      << "the random inputs must keep the arm running often enough to test anything";
  EXPECT_FALSE(r.can_arm->fault().active()) << r.can_arm->fault().text.data();
}


}  // namespace
}  // namespace cdhm::can
