// Tests of the sensor board emulation and of core/can/emulation/node_set: the nodes of a bus map
// on a plant, SYNC pacing, and every fault injection cdhm-armsim offers.

#include "core/can/emulation/node_set.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/can/drive_pdo.h"
#include "core/can/emcy.h"
#include "core/can/emulation/emulated_sensor_board.h"
#include "core/can/epos2_config.h"
#include "core/can/nmt.h"
#include "core/can/sdo.h"
#include "core/can/sensor_pdo.h"
#include "tests/core/can/can_test_support.h"

namespace cdhm::can::emulation {
namespace {

using test::frameFromText;
using test::frameText;

TEST(SensorBoard, BootsUpBeatsAndReportsCountsOnSyncWhenOperational) {
  EmulatedSensorBoard b(0x41);
  FrameOut out;
  b.powerOn(0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(frameText(out[0]), "741#00");
  b.setCounts({2048, 1, 4095, 77});
  out.clear();
  b.receive(encodeSync(), 0, out);
  EXPECT_TRUE(out.empty());  // pre-operational
  b.receive(frameFromText("000#0141"), 0, out);
  b.receive(encodeSync(), 0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(frameText(out[0]), "1C1#00080100FF0F4D00");
  out.clear();
  b.tick(99'999, out);
  EXPECT_TRUE(out.empty());
  b.tick(100'000, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(frameText(out[0]), "741#05");
  // SDO: the device type answers, anything else is refused.
  out.clear();
  b.receive(frameFromText("641#4000100000000000"), 0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(frameText(out[0]), "5C1#4300100091010000");
  out.clear();
  b.receive(frameFromText("641#4064600000000000"), 0, out);
  EXPECT_EQ(frameText(out.at(0)), "5C1#8064600000000206");
}

// Two drives and one board on two buses; the plant's motors jump to their demand.
struct TinyPlant : Plant {
  std::vector<std::int32_t> pos{1000, -2000};
  std::vector<std::uint16_t> adc{2000, 2100, 2200, 2300};
  std::vector<double> sampled_at;
  void advanceAndSample(double t_s, std::vector<std::int32_t>& d,
                        std::vector<std::uint16_t>& s) override {
    sampled_at.push_back(t_s);
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = pos[i];
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = adc[i];
  }
  void actuate(int drive, bool enabled, std::int32_t demand) override {
    if (enabled) pos[static_cast<std::size_t>(drive)] = demand;
  }
};

BusMap tinyMap() {
  BusMap m;
  m.buses = {{"can0", 1000000}, {"can1", 1000000}};
  m.drives = {{0, 1, 0}, {DriveSpec::kFeed, 2, 1}};
  BoardSpec b;
  b.node = 0x41;
  b.bus = 1;
  b.angle = {0, 1, 2, 3};
  m.boards = {b};
  return m;
}

class NodeSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    nodes.powerOnAll(0, out);
    // The drives configured as the console does (TPDO1 = statusword + position on every SYNC).
    for (auto [bus, node] : {std::pair{0, 1}, std::pair{1, 2}}) {
      const auto writes =
          epos2Configuration(static_cast<std::uint8_t>(node), {1000, 1000, 2000, -100000, 100000, 512, 3000, 400000, false, {}});
      ASSERT_TRUE(writes.ok());
      for (const SdoWrite& w : *writes)
        nodes.receive(bus, *encodeSdoRequest(sdoDownload(static_cast<std::uint8_t>(node), w)), 0,
                      out);
    }
    out.clear();
    for (const char* start : {"000#0101", "000#0102"})
      nodes.receive(0, frameFromText(start), 0, out);
    nodes.receive(1, frameFromText("000#0102"), 0, out);
    nodes.receive(1, frameFromText("000#0141"), 0, out);
    out.clear();
  }
  // SYNC on both interfaces; the frames answered, as text, per interface.
  std::vector<std::string> sync(int bus) {
    out.clear();
    nodes.receive(bus, encodeSync(), 0, out);
    std::vector<std::string> s;
    for (const BusFrame& f : out) s.push_back(frameText(f.frame));
    return s;
  }
  bool fault(const char* spec) {
    FaultSpec f;
    std::string error;
    EXPECT_TRUE(parseFaultSpec(spec, f, error)) << error;
    EXPECT_TRUE(nodes.addFault(f, error)) << error;
    return true;
  }

  BusMap map = tinyMap();
  TinyPlant plant;
  NodeSet nodes{map, {0, 1}, plant, 0.01};
  std::vector<BusFrame> out;
};

TEST_F(NodeSetTest, TheFirstSyncOfACycleMovesThePlantOnePeriod) {
  sync(0);
  sync(1);
  sync(1);
  sync(0);
  // powerOnAll samples at 0; then cycles 1 and 2 (the second interface's SYNC reuses the sample).
  EXPECT_EQ(plant.sampled_at, (std::vector<double>{0.0, 0.01, 0.02}));
  EXPECT_EQ(nodes.syncCount(0), 2);
  EXPECT_EQ(nodes.syncCount(1), 2);
}

TEST_F(NodeSetTest, AnswersEachSyncFromItsOwnInterface) {
  const auto a = sync(0);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].substr(0, 4), "181#");
  const auto b = sync(1);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].substr(0, 4), "182#");
  EXPECT_EQ(b[1], "1C1#D00734089808FC08");
}

TEST_F(NodeSetTest, DropsDuplicatesCorruptsAndDelaysTheAnswersItIsToldTo) {
  fault("drop,node=1,at=2");
  fault("duplicate,node=0x41,at=2,count=2");
  fault("corrupt,node=2,at=3");
  fault("corrupt,node=0x41,at=4,mode=range");
  fault("delay,node=1,at=4,ms=5");
  EXPECT_EQ(sync(0).size(), 1u);  // SYNC 1: normal
  sync(1);
  EXPECT_TRUE(sync(0).empty());   // SYNC 2: drive 1's TPDO dropped
  EXPECT_EQ(sync(1).size(), 3u);  // the board's twice
  EXPECT_EQ(sync(0).size(), 1u);  // SYNC 3
  const auto c = sync(1);         // drive 2's one byte short; the board still duplicated (count=2)
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].size(), std::string("182#").size() + 14);  // 7 of its 8 bytes
  EXPECT_TRUE(sync(0).empty());  // SYNC 4: delayed 5 ms
  auto tpdos = [&] {
    int n = 0;
    for (const BusFrame& f : out) n += f.frame.id == 0x181;
    return n;
  };
  out.clear();
  nodes.tick(4'999, out);  // heartbeats may be due, the TPDO is not
  EXPECT_EQ(tpdos(), 0);
  out.clear();
  nodes.tick(5'000, out);
  EXPECT_EQ(tpdos(), 1);
  const auto d = sync(1);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[1].substr(0, 8), "1C1#FFFF");  // channel 1 = 65535: above the ADC's range
  EXPECT_FALSE(decodeSensorCounts(frameFromText(d[1].c_str())).ok());
  EXPECT_EQ(sync(0).size(), 1u);  // SYNC 5: all normal again
}

TEST_F(NodeSetTest, SilencesPowersOffRebootsAndRaisesErrors) {
  fault("silence,node=1,at=1,count=2");
  fault("reboot,node=2,at=1");
  fault("emcy,node=1,at=3,code=0x8611");
  fault("power-off,node=0x41,at=2,count=2");
  EXPECT_TRUE(sync(0).empty());  // drive 1 silent
  EXPECT_EQ(sync(1),
            (std::vector<std::string>{"702#00", "1C1#D00734089808FC08"}));  // drive 2 rebooted
  EXPECT_TRUE(sync(0).empty());
  EXPECT_TRUE(sync(1).empty());  // the board off; drive 2 pre-operational after its reboot
  const auto e = sync(0);        // SYNC 3: drive 1 speaks again, with its EMCY first
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].substr(0, 8), "081#1186");
  EXPECT_EQ(sync(1), std::vector<std::string>{});  // the board still off at SYNC 3
  sync(0);
  EXPECT_EQ(sync(1), (std::vector<std::string>{"741#00"}));  // SYNC 4: back on, boots up
  EXPECT_FALSE(nodes.takeEvents().empty());
}

TEST(FaultSpec, ParsesAndRefusesWithTheReason) {
  FaultSpec f;
  std::string error;
  ASSERT_TRUE(parseFaultSpec("emcy,node=5,at=50,code=0x8611", f, error)) << error;
  EXPECT_EQ(f.kind, FaultSpec::Kind::kEmergency);
  EXPECT_EQ(f.node, 5);
  EXPECT_EQ(f.at_sync, 50);
  EXPECT_EQ(f.code, 0x8611);
  ASSERT_TRUE(parseFaultSpec("drop,node=0x41", f, error));
  EXPECT_EQ(f.count, 1);
  EXPECT_FALSE(parseFaultSpec("explode,node=1", f, error));
  EXPECT_NE(error.find("unknown fault \"explode\""), std::string::npos);
  EXPECT_FALSE(parseFaultSpec("drop,at=3", f, error));
  EXPECT_NE(error.find("node=N is missing"), std::string::npos);
  EXPECT_FALSE(parseFaultSpec("drop,node=200", f, error));
  EXPECT_FALSE(parseFaultSpec("emcy,node=3", f, error));
  EXPECT_NE(error.find("code="), std::string::npos);
  EXPECT_FALSE(parseFaultSpec("delay,node=3", f, error));
  EXPECT_FALSE(parseFaultSpec("drop,node=3,at=x", f, error));
  EXPECT_NE(error.find("not key=integer"), std::string::npos);
  BusMap m = tinyMap();
  TinyPlant p;
  NodeSet nodes(m, {0, 1}, p, 0.01);
  ASSERT_TRUE(parseFaultSpec("drop,node=9", f, error));
  EXPECT_FALSE(nodes.addFault(f, error));
  EXPECT_NE(error.find("no node 9"), std::string::npos);
  ASSERT_TRUE(parseFaultSpec("emcy,node=0x41,code=0x1000", f, error));
  EXPECT_FALSE(nodes.addFault(f, error));
  EXPECT_NE(error.find("not a drive"), std::string::npos);
}

}  // namespace
}  // namespace cdhm::can::emulation
