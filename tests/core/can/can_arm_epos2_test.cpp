// CanArm against EPOS2-faithful emulated drives (issue 18): transient states, 0x6007, the limits
// before enabling, the feed's homing. In process, simulated time (can_arm_rig.h).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/can/cia402.h"
#include "core/can/drive_pdo.h"
#include "core/can/emcy.h"
#include "core/can/heartbeat.h"
#include "tests/core/can/can_arm_rig.h"

namespace cdhm::can {
namespace {

// ---- The EPOS2's ways (issue 18): transient states, 0x6007, the limits before enabling.

namespace epos2 {

void setTransitions(Rig& r, int syncs) {
  for (int i = 0; i < r.nodes->driveCount(); ++i) r.nodes->drive(i).setTransitionSyncs(syncs);
}

TEST(CanArmEpos2, ConnectsRunsAndDisconnectsThroughTransientStatesOfFiveSyncs) {
  Rig r(true);
  setTransitions(r, 5);
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  // Shutdown, switch on and enable operation each take 5 SYNCs: 15 after the first one.
  EXPECT_GE(r.can_arm->syncCount(), 16u);
  for (int i = 0; i < r.nodes->driveCount(); ++i) {
    EXPECT_EQ(r.nodes->drive(i).driveState(), DriveState::kOperationEnabled) << i;
    EXPECT_EQ(r.nodes->drive(i).demandCounts(), r.nodes->drive(i).actualPosition()) << i;
    EXPECT_EQ(r.nodes->drive(i).lastEmergencyCode(), 0) << i;
  }
  const hw::ArmReading reading = holdFor(r, 50);
  EXPECT_FALSE(reading.fault.active()) << reading.fault.text.data();
  r.can_arm->disconnect();
  for (int i = 0; i < r.nodes->driveCount(); ++i)
    EXPECT_FALSE(r.nodes->drive(i).motorEnabled()) << "drive " << i << " still enabled after disconnect";
}

TEST(CanArmEpos2, ADriveThatNeverGetsThereIsNamedWithWhatItReads) {
  Rig r(true);
  setTransitions(r, 5);
  r.nodes->drive(4).setTransitionSyncs(100000);  // stuck on the way
  std::string error;
  EXPECT_FALSE(r.can_arm->connect(error));
  EXPECT_NE(error.find("after shutdown (0x06), expected ready to switch on within 100 SYNCs (1.00 s)"), std::string::npos)
      << error;
  EXPECT_NE(error.find(r.can_arm->describe(4) + " is in switch on disabled (statusword 0x"), std::string::npos) << error;
}

TEST(CanArmEpos2, ALostConsoleHeartbeatFaultsTheDrivesAndAReconnectRecovers) {
  Rig r(true);
  setTransitions(r, 5);
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  for (int i = 0; i < r.nodes->driveCount(); ++i)
    EXPECT_EQ(r.nodes->drive(i).statusword() & 0x6F, 0x27) << i;
  // The console's heartbeat stops (its process hangs, say): 0x6007 = 1, every drive faults.
  r.can_arm->transport().setHeartbeat(kConsoleNodeId, NmtState::kOperational, 0);
  const hw::ArmReading reading = holdFor(r, 30);
  ASSERT_TRUE(reading.fault.active());
  for (int i = 0; i < r.nodes->driveCount(); ++i) {
    EXPECT_EQ(r.nodes->drive(i).driveState(), DriveState::kFault) << i;
    EXPECT_EQ(r.nodes->drive(i).lastEmergencyCode(), emcy_code::kHeartbeatLost) << i;
  }
  // Connecting again (the drives stay powered, in Fault) resets each fault through its transient
  // (EMCY 0x0000 from every drive) and enables without a jump.
  r.can_arm->disconnect();
  r.nodes->takeEvents();
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  const std::vector<std::string> events = r.nodes->takeEvents();
  for (int i = 0; i < r.nodes->driveCount(); ++i) {
    EXPECT_EQ(r.nodes->drive(i).driveState(), DriveState::kOperationEnabled) << i;
    EXPECT_EQ(r.nodes->drive(i).demandCounts(), r.nodes->drive(i).actualPosition()) << i;
    const std::string reset = "node " + std::to_string(r.nodes->drive(i).node()) + " sent EMCY 0x0000";
    EXPECT_TRUE(std::any_of(events.begin(), events.end(), [&](const std::string& e) { return e.rfind(reset, 0) == 0; }))
        << "no fault reset of drive " << i;
  }
  EXPECT_FALSE(holdFor(r, 20).fault.active());
}

TEST(CanArmEpos2, ADriveInQuickStopActiveIsFaultedThenRecoveredByDisableVoltage) {
  Rig r(true);
  setTransitions(r, 5);
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  // What a drive whose 0x6007 says quick stop does on a lost heartbeat (set by hand, say).
  emulation::FrameOut ignored;
  r.nodes->drive(2).receive(encodeControlword(r.nodes->drive(2).node(), controlword::kQuickStop), 0, ignored);
  ASSERT_EQ(r.nodes->drive(2).driveState(), DriveState::kQuickStopActive);
  const hw::ArmReading reading = holdFor(r, 3);
  ASSERT_TRUE(reading.fault.active());
  EXPECT_NE(std::string(reading.fault.text.data()).find("no longer enabled"), std::string::npos)
      << reading.fault.text.data();
  r.can_arm->disconnect();
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  EXPECT_EQ(r.nodes->drive(2).driveState(), DriveState::kOperationEnabled);
}

TEST(CanArmEpos2, ADriveOutsideItsSoftwareLimitsIsRefusedBeforeEnablingWithItsPosition) {
  Rig r(true);
  setTransitions(r, 5);
  auto& plant = static_cast<test::IdealPlant&>(*r.plant);
  const int d = r.driveOfCable(6);
  const double cpm = r.arm.motors.countsPerMetre();
  const auto over = static_cast<std::int32_t>(std::floor(r.map.drive.cable_software_limit_max_m * cpm)) + 25;
  plant.pos[static_cast<std::size_t>(d)] = over;
  std::string error;
  EXPECT_FALSE(r.can_arm->connect(error));
  EXPECT_NE(error.find(r.can_arm->describe(d) + " is at " + std::to_string(over) + " counts"), std::string::npos)
      << error;
  EXPECT_NE(error.find("outside its software limits"), std::string::npos) << error;
  EXPECT_NE(error.find("refused before enabling"), std::string::npos) << error;
  for (int i = 0; i < r.nodes->driveCount(); ++i) {
    EXPECT_FALSE(r.nodes->drive(i).motorEnabled()) << i;
    EXPECT_NE(r.nodes->drive(i).lastEmergencyCode(), emcy_code::kSoftwarePositionLimit) << i;
  }
}

// ---- The feed's homing and the margin before enabling.

struct FeedRig {
  explicit FeedRig(double feed_at_m, bool home_feed = true) : r(true, 100, "virtualcan:can0,can1", home_feed) {
    setTransitions(r, 5);
    feed = r.map.driveIndex(DriveSpec::kFeed);
    cpm = r.arm.feed.counts_per_m;
    plant().pos[static_cast<std::size_t>(feed)] = static_cast<std::int32_t>(std::llround(feed_at_m * cpm));
    plant().demand = plant().pos;
  }
  test::IdealPlant& plant() { return static_cast<test::IdealPlant&>(*r.plant); }
  std::int32_t plantFeed() { return plant().pos[static_cast<std::size_t>(feed)]; }
  const emulation::EmulatedDrive& drive() { return r.nodes->drive(feed); }
  std::int32_t counts(double m) const { return static_cast<std::int32_t>(std::llround(m * cpm)); }
  Rig r;
  int feed = -1;
  double cpm = 0;
};

TEST(CanArmEpos2, AFeedNotHomedSincePowerOnIsRefusedUnlessHomingIsAllowed) {
  // Powered on 0.3 m into its travel: its incremental encoder reads 0 there.
  FeedRig f(0.3, /*home_feed=*/false);
  std::string error;
  EXPECT_FALSE(f.r.can_arm->connect(error));
  EXPECT_EQ(f.drive().actualPosition(), 0);
  EXPECT_NE(error.find(f.r.can_arm->describe(f.feed) + " has not been homed since power-on"), std::string::npos) << error;
  EXPECT_NE(error.find("bit 15 clear"), std::string::npos) << error;
  EXPECT_NE(error.find("--home-feed"), std::string::npos) << error;
  for (int i = 0; i < f.r.nodes->driveCount(); ++i) EXPECT_FALSE(f.r.nodes->drive(i).motorEnabled()) << i;
  EXPECT_EQ(f.plantFeed(), f.counts(0.3)) << "the feed moved";
}

TEST(CanArmEpos2, TheFeedIsHomedAgainstItsStopOnceAndNotAgainOnReconnect) {
  FeedRig f(0.02);
  std::string error;
  ASSERT_TRUE(f.r.can_arm->connect(error)) << error;
  EXPECT_TRUE(f.r.can_arm->feedHomed());
  // Method −4: against the stop at the start of the travel (0 m), then 5 mm off it; the drive's
  // position is its home position there, referenced (bit 15), back in Position Mode holding.
  const std::int32_t home = f.counts(f.r.arm.feed.homePositionM());
  EXPECT_EQ(f.drive().actualPosition(), home);
  EXPECT_NEAR(f.plantFeed(), f.counts(f.r.arm.feed.travel_min_m + f.r.arm.feed.homing.offset_m), 2);
  EXPECT_TRUE(f.drive().homed());
  EXPECT_EQ(f.drive().modeOfOperation(), -1);
  EXPECT_EQ(f.drive().demandCounts(), f.drive().actualPosition());
  // 20 mm at 10 mm/s, then 5 mm back: at least 2.5 s of SYNCs.
  EXPECT_GE(f.r.can_arm->syncCount(), 250u);
  hw::ArmReading reading = holdFor(f.r, 30);
  EXPECT_FALSE(reading.fault.active()) << reading.fault.text.data();
  EXPECT_NEAR(reading.feed_m, f.r.arm.feed.homePositionM(), 1e-6);
  // Moved on by the console, then reconnected (the drive stayed powered): not homed again.
  hw::ArmCommand cmd(f.r.arm);
  for (int k = 0; k < 200; ++k) {
    f.r.can_arm->read(0, reading);
    cmd.motor_setpoint_m = reading.motor_m;
    cmd.feed_setpoint_m = 0.1;
    f.r.can_arm->write(0, cmd);
  }
  const std::int32_t moved = f.plantFeed();
  EXPECT_GT(moved, f.counts(0.02));
  f.r.can_arm->disconnect();
  ASSERT_TRUE(f.r.can_arm->connect(error)) << error;
  EXPECT_FALSE(f.r.can_arm->feedHomed());
  EXPECT_EQ(f.plantFeed(), moved) << "a homed feed was homed again";
}

TEST(CanArmEpos2, TheFeedHomesOnItsLimitSwitchWhenTheArmFileSaysSo) {
  FeedRig f(0.02);
  f.r.arm.feed.homing.method = model::FeedHoming::Method::kSwitchNegative;  // CanArm reads it at connect
  std::string error;
  ASSERT_TRUE(f.r.can_arm->connect(error)) << error;
  // The switch closes within 1 mm of the end of travel (the ideal plant's): found where it opens
  // again on the way back, then 5 mm on. The drive counts from there.
  EXPECT_EQ(f.drive().actualPosition(), f.counts(f.r.arm.feed.homePositionM()));
  EXPECT_NEAR(f.plantFeed(), f.counts(0.001 + f.r.arm.feed.homing.offset_m), f.counts(0.0002));
  EXPECT_FALSE(holdFor(f.r, 20).fault.active());
}

TEST(CanArmEpos2, AHomingThatCannotReachItsCurrentThresholdEndsInTheDrivesFollowingErrorNamed) {
  FeedRig f(0.02);
  // Above the output current limit (the arm file refuses this; here the model is changed behind
  // its back): the drive pushes into the stop until its following error trips.
  f.r.arm.feed.homing.current_threshold_mA = f.r.map.drive.peak_current_mA + 1000.0;
  std::string error;
  EXPECT_FALSE(f.r.can_arm->connect(error));
  EXPECT_NE(error.find(f.r.can_arm->describe(f.feed) + " went to Fault while homing"), std::string::npos) << error;
  EXPECT_NE(error.find("EMCY 0x8611"), std::string::npos) << error;
  EXPECT_EQ(f.plantFeed(), 0) << "it is held at the stop";
}

TEST(CanArmEpos2, ADriveWithinTheEnableMarginOfALimitIsRefusedSayingSo) {
  Rig r(true);
  setTransitions(r, 5);
  auto& plant = static_cast<test::IdealPlant&>(*r.plant);
  const int d = r.driveOfCable(10);
  const double cpm = r.arm.motors.countsPerMetre();
  const auto near = static_cast<std::int32_t>(std::ceil(r.map.drive.cable_software_limit_min_m * cpm)) + 100;
  plant.pos[static_cast<std::size_t>(d)] = near;
  plant.demand = plant.pos;
  std::string error;
  EXPECT_FALSE(r.can_arm->connect(error));
  EXPECT_NE(error.find(r.can_arm->describe(d) + " is at " + std::to_string(near) + " counts"), std::string::npos) << error;
  EXPECT_NE(error.find("within the enable margin of its software limits"), std::string::npos) << error;
  EXPECT_NE(error.find("(1.0 mm)"), std::string::npos) << error;
  for (int i = 0; i < r.nodes->driveCount(); ++i) EXPECT_FALSE(r.nodes->drive(i).motorEnabled()) << i;
}

}  // namespace epos2

}  // namespace
}  // namespace cdhm::can
