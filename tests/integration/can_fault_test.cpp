// The console's reactions to bus faults, end to end over virtualcan: cdhm-armsim (a separate
// process) injects each fault at a given SYNC, the console (CanArm in a control cycle, real time at
// 100 Hz) must react, and the timing is asserted in cycles: SYNC numbers, which both sides count.
// A fault holds every axis (the control cycle goes to Fault) and names the node, the bus, the
// cause.

#include <gtest/gtest.h>

#include "core/can/cia402.h"
#include "core/can/can_arm.h"
#include "core/sim/arm_simulator.h"
#include "tests/integration/armsim_process.h"

namespace cdhm::test {
namespace {

using hw::ArmFault;

// SYNC number at which the faults are injected: well after connect() (about 80 SYNCs: the
// enabling steps' transients, and the feed homed from its stop, 5 mm at 10 mm/s).
constexpr std::uint64_t kAt = 150;

struct FaultRun {
  Armsim sim;
  std::unique_ptr<Console> console;
  // Starts cdhm-armsim with `faults` and the console, and runs until SYNC `until`.
  bool go(const QStringList& faults, std::uint64_t until, bool run = true) {
    QStringList args;
    for (const QString& f : faults) args << "--fault" << f;
    if (!sim.start(args)) {
      ADD_FAILURE() << "cdhm-armsim did not start: " << sim.output().toStdString();
      return false;
    }
    console = std::make_unique<Console>(sim.spec());
    std::string error;
    if (!console->start(error, run)) {
      ADD_FAILURE() << "the console did not start: " << error;
      return false;
    }
    EXPECT_LT(console->can_arm->syncCount(), kAt)
        << "connect() took more SYNCs than the test expects";
    console->runUntilSync(until);
    return true;
  }
  const can::CanNodeStatus& node(int interface, std::uint8_t id) const {
    return console->can_arm
        ->nodes()[static_cast<std::size_t>(console->can_arm->nodeIndex(interface, id))];
  }
  std::string fault() const { return console->can_arm->fault().text.data(); }
};

QString at(const char* fault, std::uint64_t sync = kAt) {
  return QString("%1,at=%2").arg(fault).arg(sync);
}

TEST(CanFaults, ASensorBoardSilentForThreeCyclesIsAFaultAtTheThird) {
  FaultRun r;
  ASSERT_TRUE(r.go({at("silence,node=0x43,count=3")}, kAt + 10));
  const can::CanArm& arm = *r.console->can_arm;
  ASSERT_TRUE(arm.fault().active());
  EXPECT_EQ(arm.fault().kind, ArmFault::Kind::kFeedbackLost);
  EXPECT_EQ(arm.fault().node, 0x43);
  EXPECT_EQ(arm.fault().bus, 1);  // the arm file's can1
  EXPECT_EQ(r.fault(), "no feedback from sensor board 0x43 on can1 (interface can0) for 3 cycles");
  EXPECT_EQ(arm.faultCycle(), kAt + 2) << "silent at SYNC kAt, kAt + 1, kAt + 2: the fault comes at the third";
  EXPECT_EQ(r.console->fault_sync, kAt + 2) << "and holds every axis in that same cycle";
  EXPECT_EQ(r.console->cycle->state(), runtime::State::kFault);
  EXPECT_TRUE(r.sim.waitFor(QString("fault: board 67 silent at SYNC %1 of interface 0 for 3 SYNCs").arg(kAt), 2000))
      << r.sim.output().toStdString();
}

TEST(CanFaults, ADriveFeedbackMissingOneCycleIsCountedThreeCyclesIsAFault) {
  FaultRun r;
  ASSERT_TRUE(r.go({at("drop,node=5"), at("drop,node=6,count=3", kAt + 20)}, kAt + 30));
  const can::CanArm& arm = *r.console->can_arm;
  // One cycle without feedback is counted (beyond what its neighbour on the bus missed, if a loaded
  // machine delayed a whole cycle's answers past the deadline).
  EXPECT_EQ(r.node(0, 5).missed - r.node(0, 4).missed, 1u);
  EXPECT_EQ(r.node(0, 5).missed_in_a_row, 0);
  ASSERT_TRUE(arm.fault().active());
  EXPECT_EQ(arm.fault().kind, ArmFault::Kind::kFeedbackLost);
  EXPECT_EQ(arm.fault().node, 6) << "the single miss of drive 5 was no fault: " << r.fault();
  EXPECT_EQ(arm.faultCycle(), kAt + 22);
  EXPECT_EQ(r.fault(), "no feedback from drive 6 (cable 6) on can0 for 3 cycles");
  EXPECT_EQ(r.console->fault_sync, kAt + 22);
}

TEST(CanFaults, ADrivePoweredOffLosesFeedbackThenHeartbeat) {
  FaultRun r;
  ASSERT_TRUE(r.go({at("power-off,node=12")}, kAt + 40));
  const can::CanArm& arm = *r.console->can_arm;
  ASSERT_TRUE(arm.fault().active());
  EXPECT_EQ(arm.fault().kind, ArmFault::Kind::kFeedbackLost);
  EXPECT_EQ(arm.fault().node, 12);
  EXPECT_EQ(arm.faultCycle(), kAt + 2);
  // Its heartbeat (every 100 ms) is missed too: 250 ms = 25 cycles after the last one seen.
  const can::CanNodeStatus& s = r.node(0, 12);
  ASSERT_TRUE(s.heartbeat_lost);
  const can::CanArmEvent* lost = nullptr;
  for (const auto& e : arm.events())
    if (e.fault.kind == ArmFault::Kind::kHeartbeatLost && e.fault.node == 12) lost = &e;
  ASSERT_NE(lost, nullptr);
  EXPECT_EQ(lost->cycle - s.last_heartbeat_cycle, 26u) << lost->fault.text.data();
  EXPECT_LE(lost->cycle, kAt + 26) << "its last heartbeat came before the power-off";
  EXPECT_NE(
      std::string(lost->fault.text.data()).find("no heartbeat from drive 12 (cable 12) on can1"),
      std::string::npos);
}

TEST(CanFaults, ABootUpMidRunIsAFaultInTheCycleItArrives) {
  FaultRun r;
  ASSERT_TRUE(r.go({at("reboot,node=20")}, kAt + 5));
  const can::CanArm& arm = *r.console->can_arm;
  ASSERT_TRUE(arm.fault().active());
  EXPECT_EQ(arm.fault().kind, ArmFault::Kind::kBootUp) << r.fault();
  EXPECT_EQ(arm.fault().node, 20);
  // Sent in answer to SYNC kAt: seen in that cycle, or the next when it is late.
  EXPECT_GE(arm.faultCycle(), kAt);
  EXPECT_LE(arm.faultCycle(), kAt + 1);
  EXPECT_EQ(r.fault(),
            "boot-up of drive 20 (cable 20) on can2 (interface can1) mid-run: it restarted and "
            "lost its configuration");
}

TEST(CanFaults, Emcy8611IsAFaultWithItsMeaning) {
  FaultRun r;
  ASSERT_TRUE(r.go({at("emcy,node=7,code=0x8611")}, kAt + 5));
  const can::CanArm& arm = *r.console->can_arm;
  ASSERT_TRUE(arm.fault().active());
  EXPECT_EQ(arm.fault().kind, ArmFault::Kind::kEmergency);
  EXPECT_EQ(arm.fault().node, 7);
  EXPECT_GE(arm.faultCycle(), kAt);
  EXPECT_LE(arm.faultCycle(), kAt + 1);
  EXPECT_NE(r.fault().find("EMCY 0x8611 (following error) from drive 7 (cable 7) on can0"),
            std::string::npos)
      << r.fault();
  EXPECT_EQ(r.console->cycle->state(), runtime::State::kFault);
}

TEST(CanFaults, CorruptedAndDuplicatedFramesAreRejectedAndCounted) {
  FaultRun r;
  ASSERT_TRUE(r.go({at("corrupt,node=4"), at("corrupt,node=0x42,mode=range", kAt + 1),
                    at("duplicate,node=9,count=2", kAt + 2)},
                   kAt + 10));
  const can::CanArm& arm = *r.console->can_arm;
  EXPECT_EQ(r.node(0, 4).rejected, 1u);                      // one byte short
  EXPECT_EQ(r.node(0, 4).missed - r.node(0, 3).missed, 1u);  // a rejected frame is no feedback
  EXPECT_EQ(r.node(0, 0x42).rejected, 1u);                   // an ADC count of 65535
  EXPECT_EQ(r.node(0, 9).duplicates, 2u);
  EXPECT_EQ(arm.counters().rejected, 2u);
  EXPECT_EQ(arm.counters().duplicates, 2u);
  EXPECT_FALSE(arm.fault().active()) << r.fault();
  EXPECT_EQ(r.console->cycle->state(), runtime::State::kRunning);
}

TEST(CanFaults, EnablingFromANonZeroPositionMovesNothing) {
  // Where cdhm-armsim's motors stand before anything is sent: the assembled arm, every cable pulled
  // in by its pretension (not 0), the feed at the start of its travel.
  const io::ArmFile& f = shippedArm();
  sim::ArmSimulator fresh(f.model);
  Eigen::VectorXd motors(f.model.cables());
  fresh.motorPositions(motors);
  std::vector<std::int32_t> before;
  for (const can::DriveSpec& d : f.bus_map->drives)
    before.push_back(static_cast<std::int32_t>(
        std::llround(d.isFeed() ? fresh.feedPosition() * f.model.feed.counts_per_m
                                : motors[d.cable] * f.model.motors.countsPerMetre())));
  ASSERT_NE(before[0], 0);
  // Connect (enable), then hold for 40 SYNCs: a jump to the drive's power-on setpoint 0 would move
  // a motor 900 counts a cycle and fault it on its following error.
  FaultRun r;
  ASSERT_TRUE(r.go({}, 40, false));
  // (The feed was homed: it is at its home position, 5 mm off its stop at the start of travel.)
  const auto home = static_cast<std::int32_t>(std::llround(f.model.feed.homePositionM() * f.model.feed.counts_per_m));
  std::size_t d = 0;
  for (const auto& n : r.console->can_arm->nodes()) {
    if (!n.is_drive) continue;
    EXPECT_NEAR(n.position_counts, n.cable < 0 ? home : before[d], n.cable < 0 ? 11 : 2)
        << r.console->can_arm->describe(static_cast<int>(d));
    EXPECT_EQ(can::driveState(n.statusword), can::DriveState::kOperationEnabled);
    ++d;
  }
  EXPECT_EQ(d, before.size());
  EXPECT_FALSE(r.console->can_arm->fault().active()) << r.fault();
  EXPECT_EQ(r.console->can_arm->counters().emergencies, 0u);
  EXPECT_FALSE(r.sim.waitFor("EMCY", 200)) << r.sim.output().toStdString();
}

}  // namespace
}  // namespace cdhm::test
