// CanArm with its drives in Interpolated Position Mode (the bus map's drive_mode "interpolated")
// against the emulated EPOS2s: the buffers filled and the interpolation enabled at connect, the
// setpoints reaching the motors kIpmLeadPoints cycles later, and a console that stops sending
// points: the drives' buffers underflow and the arm faults, counted in cycles. In process,
// simulated time (can_arm_rig.h).

#include <gtest/gtest.h>

#include <cmath>

#include "core/can/cia402.h"
#include "core/can/emcy.h"
#include "core/can/epos2_config.h"
#include "tests/core/can/can_arm_rig.h"

namespace cdhm::can {
namespace {

Rig ipmRig() { return Rig(true, 100, "virtualcan:can0,can1", true, DriveMode::kInterpolated); }

TEST(CanArmIpm, ConnectsWithEveryDriveInterpolatingAndHoldsWithoutMoving) {
  Rig r = ipmRig();
  for (int i = 0; i < r.nodes->driveCount(); ++i) r.nodes->drive(i).setTransitionSyncs(5);
  auto& plant = static_cast<test::IdealPlant&>(*r.plant);
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  const std::vector<std::int32_t> at_connect = plant.pos;
  for (int i = 0; i < r.nodes->driveCount(); ++i) {
    const emulation::EmulatedDrive& d = r.nodes->drive(i);
    EXPECT_EQ(d.modeOfOperation(), kEpos2InterpolatedMode) << i;
    EXPECT_EQ(d.driveState(), DriveState::kOperationEnabled) << i;
    EXPECT_NE(d.statusword() & ipm::kActive, 0) << "drive " << i << " is not interpolating";
    EXPECT_EQ(d.lastEmergencyCode(), 0) << i;
  }
  const hw::ArmReading reading = holdFor(r, 100);
  EXPECT_FALSE(reading.fault.active()) << reading.fault.text.data();
  EXPECT_EQ(plant.pos, at_connect) << "holding moved a motor";
}

TEST(CanArmIpm, ASetpointReachesTheMotorTheLeadLaterAlongTheInterpolatedPath) {
  Rig r = ipmRig();
  auto& plant = static_cast<test::IdealPlant&>(*r.plant);
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  hw::ArmReading reading = holdFor(r, 10);
  const int d = r.driveOfCable(3);
  const double cpm = r.arm.motors.countsPerMetre();
  const double start = reading.motor_m[3];
  // A ramp of cable 4 at 5 mm/s (half its speed limit) for 1 s, then held.
  hw::ArmCommand cmd(r.arm);
  std::vector<double> sent;
  for (int k = 0; k < 150; ++k) {
    r.can_arm->read(0, reading);
    ASSERT_FALSE(reading.fault.active()) << reading.fault.text.data();
    cmd.motor_setpoint_m = reading.motor_m;
    cmd.feed_setpoint_m = reading.feed_m;
    // The others hold where they were at the start (reading.motor_m lags the ramp: not for cable 4).
    cmd.motor_setpoint_m[3] = start + 0.005 * std::min(k, 100) * 0.01;
    sent.push_back(cmd.motor_setpoint_m[3]);
    r.can_arm->write(0.01 * k, cmd);
    // The motor as sampled at this cycle's SYNC is where the point sent kIpmLeadPoints + 1
    // cycles before said, along the ramp: the lead's points, and the cycle a demand takes to
    // reach a sample (in Position Mode a setpoint is sampled 2 cycles after it is written: 1 +
    // the one SYNC it waits for). Off by one cycle is off by a whole step, five times the
    // tolerance.
    if (k >= kIpmLeadPoints + 2 && k < 100) {
      const double want = sent[static_cast<std::size_t>(k - kIpmLeadPoints - 1)];
      EXPECT_NEAR(plant.pos[static_cast<std::size_t>(d)] / cpm, want, 0.00001) << "cycle " << k;  // a fifth of a cycle's step
    }
  }
  EXPECT_NEAR(plant.pos[static_cast<std::size_t>(d)] / cpm, start + 0.005, 1.5 / cpm);
  EXPECT_FALSE(holdFor(r, 10).fault.active());
}

TEST(CanArmIpm, AConsoleThatStopsSendingPointsUnderflowsTheBuffersAndTheArmFaultsWithinTheLead) {
  Rig r = ipmRig();
  std::string error;
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  holdFor(r, 20);
  const std::uint64_t last_point = r.can_arm->syncCount();
  // The console reads on but sends no point (its setpoint path stalled).
  hw::ArmReading reading(r.arm);
  for (int k = 0; k < 10 && !reading.fault.active(); ++k) r.can_arm->read(0, reading);
  ASSERT_TRUE(reading.fault.active());
  // Fewer than two points left at the fourth SYNC after the last one sent (five ahead, one used a
  // SYNC): the drives fault there with EMCY 0xFF0C, and the arm in that cycle.
  EXPECT_EQ(r.can_arm->faultCycle(), last_point + kIpmLeadPoints - 1);
  EXPECT_NE(std::string(reading.fault.text.data()).find("0xFF0C"), std::string::npos) << reading.fault.text.data();
  for (int i = 0; i < r.nodes->driveCount(); ++i) {
    EXPECT_EQ(r.nodes->drive(i).driveState(), DriveState::kFault) << i;
    EXPECT_EQ(r.nodes->drive(i).lastEmergencyCode(), 0xFF0C) << i;
    EXPECT_FALSE(r.nodes->drive(i).motorEnabled()) << i;
  }
  // A reconnect resets the faults and starts the interpolation again.
  r.can_arm->disconnect();
  ASSERT_TRUE(r.can_arm->connect(error)) << error;
  EXPECT_FALSE(holdFor(r, 20).fault.active());
}

}  // namespace
}  // namespace cdhm::can
