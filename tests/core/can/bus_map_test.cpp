// Tests of core/can/bus_map and core/can/interface_spec: the bus map's checks, the placement of the
// arm file's buses on interfaces (--can), and the bus-load figures the console refuses rates by.

#include <gtest/gtest.h>

#include <string>

#include "core/can/bus_map.h"
#include "core/can/interface_spec.h"

namespace cdhm::can {
namespace {

// The paper's layout: four buses, 9 cable drives each, the feed on the last, six boards.
BusMap paperMap() {
  BusMap m;
  for (int b = 0; b < 4; ++b) m.buses.push_back({"can" + std::to_string(b), 1000000});
  for (int c = 0; c < 36; ++c) m.drives.push_back({c, static_cast<std::uint8_t>(c + 1), c / 9});
  m.drives.push_back({DriveSpec::kFeed, 37, 3});
  const int board_bus[6] = {0, 0, 1, 1, 2, 3};
  for (int k = 0; k < 6; ++k) {
    BoardSpec b;
    b.node = static_cast<std::uint8_t>(0x41 + k);
    b.bus = board_bus[k];
    for (int ch = 0; ch < 4; ++ch) b.angle[static_cast<std::size_t>(ch)] = 4 * k + ch;
    m.boards.push_back(b);
  }
  m.drive.type = "EPOS2 70/10";
  m.drive.rated_continuous_mA = 10000;
  m.drive.rated_output_mA = 25000;
  m.drive.max_following_error_m = 0.002;
  m.drive.continuous_current_mA = 2000;
  m.drive.peak_current_mA = 4000;
  m.drive.cable_software_limit_min_m = -0.03;
  m.drive.cable_software_limit_max_m = 0.03;
  return m;
}

bool hasError(const std::vector<BusMapError>& errors, const std::string& field,
              const std::string& reason) {
  for (const BusMapError& e : errors)
    if (e.field == field && e.reason.find(reason) != std::string::npos) return true;
  return false;
}

std::string all(const std::vector<BusMapError>& errors) {
  std::string s;
  for (const BusMapError& e : errors) s += e.field + ": " + e.reason + "\n";
  return s;
}

TEST(BusMap, ThePapersLayoutIsValid) {
  const auto errors = validateBusMap(paperMap(), 36, 24);
  EXPECT_TRUE(errors.empty()) << all(errors);
}

TEST(BusMap, RefusesANodeIdUsedTwiceOnABus) {
  BusMap m = paperMap();
  m.drives[3].node = 2;  // cable 4 on can0 takes cable 3's node id
  const auto errors = validateBusMap(m, 36, 24);
  EXPECT_TRUE(
      hasError(errors, "buses[0].drives[3].node", "node id 2 is used twice on bus \"can0\""))
      << all(errors);
  // A board with a drive's id on the same bus, too.
  m = paperMap();
  m.boards[0].node = 5;
  EXPECT_TRUE(hasError(validateBusMap(m, 36, 24), "buses[0].boards[0].node", "used twice"));
  // The same id on two different buses is fine.
  m = paperMap();
  m.drives[9].node = 1;  // cable 10 on can1
  EXPECT_TRUE(validateBusMap(m, 36, 24).empty());
}

TEST(BusMap, RefusesACableWithoutADriveOrWithTwo) {
  BusMap m = paperMap();
  m.drives[4].cable = 3;  // cable 4 twice, cable 5 none
  const auto errors = validateBusMap(m, 36, 24);
  EXPECT_TRUE(hasError(errors, "buses[0].drives[4].cable", "cable 4 has a second drive"))
      << all(errors);
  EXPECT_TRUE(hasError(errors, "buses", "cable 5 has no drive")) << all(errors);
  m = paperMap();
  m.drives.pop_back();  // no feed drive
  EXPECT_TRUE(
      hasError(validateBusMap(m, 36, 24), "buses", "the feed (linear actuator) has no drive"));
  m = paperMap();
  m.drives[0].cable = 40;
  EXPECT_TRUE(hasError(validateBusMap(m, 36, 24), "buses[0].drives[0].cable",
                       "must be a cable of this arm (1..36)"));
}

TEST(BusMap, RefusesASensorMappedTwiceOrNotAtAll) {
  BusMap m = paperMap();
  m.boards[1].angle[2] = 0;  // board 0x42 channel 3 reads joint 1 alpha too; joint 4 alpha is lost
  const auto errors = validateBusMap(m, 36, 24);
  EXPECT_TRUE(hasError(errors, "buses[0].boards[1].channels[2]",
                       "the sensor of joint 1 alpha is mapped twice"))
      << all(errors);
  EXPECT_TRUE(hasError(errors, "buses", "the sensor of joint 4 alpha is on no board channel"))
      << all(errors);
}

TEST(BusMap, RefusesBadBusesNodeIdsAndSettings) {
  BusMap m = paperMap();
  m.buses[1].name = "can0";
  m.buses[2].bitrate_bit_s = 900000;
  m.drives[0].node = 0x7F;
  m.drive.peak_current_mA = 1000;
  m.drive.cable_software_limit_max_m = -0.05;
  const auto errors = validateBusMap(m, 36, 24);
  EXPECT_TRUE(hasError(errors, "buses[1].name", "listed twice")) << all(errors);
  EXPECT_TRUE(hasError(errors, "buses[2].bitrate", "got 900000")) << all(errors);
  EXPECT_TRUE(hasError(errors, "buses[0].drives[0].node", "the console's own node id"))
      << all(errors);
  EXPECT_TRUE(hasError(errors, "drive.peak_current_mA", ">= drive.continuous_current_mA"))
      << all(errors);
  EXPECT_TRUE(hasError(errors, "drive.cable_software_limits_m", "min < max")) << all(errors);
}

TEST(BusMap, RefusesCurrentsAboveTheDriveTypesRatingAndATypeWithoutRatings) {
  BusMap m = paperMap();
  ASSERT_TRUE(validateBusMap(m, 36, 24).empty()) << all(validateBusMap(m, 36, 24));
  m.drive.continuous_current_mA = 12000;
  m.drive.peak_current_mA = 26000;
  auto errors = validateBusMap(m, 36, 24);
  EXPECT_TRUE(hasError(errors, "drive.continuous_current_mA", "12000 mA exceeds the EPOS2 70/10's continuous rating of 10000 mA"))
      << all(errors);
  EXPECT_TRUE(hasError(errors, "drive.peak_current_mA", "26000 mA exceeds the EPOS2 70/10's output current rating of 25000 mA"))
      << all(errors);
  m = paperMap();
  m.drive.type = "EPOS 36/2";
  m.drive.rated_continuous_mA = m.drive.rated_output_mA = 0;
  errors = validateBusMap(m, 36, 24);
  EXPECT_TRUE(hasError(errors, "drive.type", "\"EPOS 36/2\" has no ratings")) << all(errors);
  // The ratings known here are the EDS's.
  ASSERT_NE(findDriveType("EPOS2 70/10"), nullptr);
  EXPECT_EQ(findDriveType("EPOS2 70/10")->max_continuous_mA, 10000);
  EXPECT_EQ(findDriveType("EPOS2 70/10")->max_output_mA, 25000);
  EXPECT_EQ(findDriveType("EPOS 36/2"), nullptr);
}

TEST(BusLayout, OneInterfacePerBusByDefaultByNameOrByList) {
  const BusMap m = paperMap();
  BusLayout l;
  std::string error;
  ASSERT_TRUE(parseBusLayout("socketcan", m, l, error)) << error;
  EXPECT_EQ(l.plugin, "socketcan");
  ASSERT_EQ(l.interfaces.size(), 4u);
  EXPECT_EQ(l.interfaces[2].name, "can2");
  EXPECT_EQ(l.interface_of_bus, (std::vector<int>{0, 1, 2, 3}));
  ASSERT_TRUE(parseBusLayout("socketcan:slcan0,slcan1,slcan2,slcan3", m, l, error)) << error;
  EXPECT_EQ(l.interfaces[3].name, "slcan3");
}

TEST(BusLayout, SqueezesFourBusesOntoVirtualcansTwoChannels) {
  const BusMap m = paperMap();
  BusLayout l;
  std::string error;
  ASSERT_TRUE(parseBusLayout("virtualcan:can0,can1", m, l, error)) << error;
  EXPECT_EQ(l.interface_of_bus, (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(l.interfaces[0].buses, (std::vector<int>{0, 1}));
  // Explicitly, and as URLs on another port (the log name is the channel).
  ASSERT_TRUE(parseBusLayout("virtualcan:can0=can1,can1=can0,can2=can0,can3=can1", m, l, error))
      << error;
  EXPECT_EQ(l.interface_of_bus, (std::vector<int>{0, 1, 1, 0}));
  ASSERT_TRUE(parseBusLayout("virtualcan:tcp://127.0.0.1:35500/can0,tcp://127.0.0.1:35500/can1", m,
                             l, error));
  EXPECT_EQ(l.interfaces[1].name, "tcp://127.0.0.1:35500/can1");
  EXPECT_EQ(l.interfaces[1].log_name, "can1");
}

TEST(BusLayout, ListsSplitAtEveryCommaKeepingEmptyItems) {
  EXPECT_EQ(splitCommaList("can0,can1"), (std::vector<std::string>{"can0", "can1"}));
  EXPECT_EQ(splitCommaList("a,,b,"), (std::vector<std::string>{"a", "", "b", ""}));
  EXPECT_EQ(splitCommaList(""), (std::vector<std::string>{""}));
}

TEST(BusLayout, RefusesBadSpecsWithTheReason) {
  const BusMap m = paperMap();
  BusLayout l;
  std::string error;
  EXPECT_FALSE(parseBusLayout(":can0", m, l, error));
  EXPECT_NE(error.find("expected <plugin>"), std::string::npos) << error;
  EXPECT_FALSE(parseBusLayout("virtualcan:can0,,can1", m, l, error));
  EXPECT_NE(error.find("empty interface"), std::string::npos) << error;
  EXPECT_FALSE(parseBusLayout("socketcan:a,b,c,d,e", m, l, error));
  EXPECT_NE(error.find("5 interfaces for the arm file's 4 buses"), std::string::npos) << error;
  EXPECT_FALSE(parseBusLayout("virtualcan:can0=can0,can9=can1", m, l, error));
  EXPECT_NE(error.find("no bus \"can9\""), std::string::npos) << error;
  EXPECT_FALSE(parseBusLayout("virtualcan:can0=can0,can1=can0", m, l, error));
  EXPECT_NE(error.find("bus \"can2\" is not mapped"), std::string::npos) << error;
  EXPECT_FALSE(parseBusLayout("virtualcan:can0,can1=can0", m, l, error));
  EXPECT_NE(error.find("not both"), std::string::npos) << error;
  // Buses whose node ids collide cannot share an interface.
  BusMap clash = paperMap();
  clash.drives[9].node = 1;  // cable 10 on can1 has node 1, like cable 1 on can0
  EXPECT_FALSE(parseBusLayout("virtualcan:can0,can1", clash, l, error));
  EXPECT_NE(error.find("node id 1 is on bus \"can0\" and on bus \"can1\""), std::string::npos)
      << error;
  // … and neither can buses of different bitrates.
  BusMap rates = paperMap();
  rates.buses[1].bitrate_bit_s = 500000;
  EXPECT_FALSE(parseBusLayout("virtualcan:can0,can1", rates, l, error));
  EXPECT_NE(error.find("different bitrates"), std::string::npos) << error;
}

TEST(BusLoad, ThePapersFourBusesAndTheVirtualTwo) {
  const BusMap m = paperMap();
  BusLayout four, two;
  std::string error;
  ASSERT_TRUE(parseBusLayout("socketcan", m, four, error));
  ASSERT_TRUE(parseBusLayout("virtualcan:can0,can1", m, two, error));
  // can0: SYNC + 9 × (95 + 135) + 2 × 135 = 2395 bits per cycle (a drive's setpoint of 4 bytes,
  // its feedback of 8 with the current); heartbeats 65 × (50 + 11·10) bit/s.
  const auto l4 = interfaceLoads(m, four, 100.0, 0.7);
  EXPECT_NEAR(l4[0].load_fraction, (2395.0 * 100 + 65.0 * (50 + 110)) / 1e6, 1e-9);
  // can3: 10 drives and one board.
  EXPECT_NEAR(l4[3].load_fraction, ((55 + 10 * 230 + 135) * 100.0 + 65.0 * (50 + 110)) / 1e6, 1e-9);
  EXPECT_NEAR(l4[3].max_rate_hz, (0.7e6 - 65.0 * 160) / 2490.0, 1e-6);
  // Squeezed onto two interfaces: one SYNC each, twice the nodes.
  const auto l2 = interfaceLoads(m, two, 100.0, 0.7);
  EXPECT_NEAR(l2[0].load_fraction, ((55 + 18 * 230 + 4 * 135) * 100.0 + 65.0 * (50 + 220)) / 1e6,
              1e-9);
  EXPECT_GT(l2[0].load_fraction, 0.4);
  EXPECT_LT(l2[0].load_fraction, 0.7);
  EXPECT_LT(l2[0].max_rate_hz, 160.0);
}

}  // namespace
}  // namespace cdhm::can
