// Tests of core/can/bus_load against protocol.md's worked example.

#include "core/can/bus_load.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cdhm::can {
namespace {

// One cycle on one bus: a SYNC, each drive's setpoint (4 B) and feedback (6 B), each board's counts
// (8 B).
CycleTraffic cycle(std::uint32_t drives, std::uint32_t boards) {
  CycleTraffic traffic;
  traffic.add(0, 1);
  traffic.add(4, drives);
  traffic.add(6, drives);
  traffic.add(8, boards);
  return traffic;
}

TEST(CanBusLoad, WorstCaseFrameBits) {
  EXPECT_EQ(worstCaseFrameBits(0), 55u);
  EXPECT_EQ(worstCaseFrameBits(4), 95u);
  EXPECT_EQ(worstCaseFrameBits(6), 115u);
  EXPECT_EQ(worstCaseFrameBits(8), 135u);
  EXPECT_EQ(worstCaseFrameBits(9), 135u);  // out of range counts as 8
  // 7,407 eight-byte frames per second at 1 Mbit/s.
  EXPECT_EQ(static_cast<int>(1e6 / worstCaseFrameBits(8)), 7407);
}

TEST(CanBusLoad, ProtocolExampleOnOneBus) {
  // 1 SYNC + 37 setpoints + 37 feedback frames + 6 sensor frames ≈ 8,600 bits.
  const CycleTraffic traffic = cycle(37, 6);
  EXPECT_EQ(worstCaseCycleBits(traffic), 55u + 37u * 95u + 37u * 115u + 6u * 135u);
  EXPECT_NEAR(static_cast<double>(worstCaseCycleBits(traffic)), 8600, 50);
  // One bus tops out near 116 Hz at 100 % load; 100 Hz is far over the 70 % limit.
  EXPECT_NEAR(maxCycleRateHz(traffic, 1e6, 1.0), 116, 0.5);
  EXPECT_NEAR(busLoadFraction(traffic, 100, 1e6), 0.8635, 1e-12);
  EXPECT_GT(busLoadFraction(traffic, 100, 1e6), 0.7);
  EXPECT_LT(maxCycleRateHz(traffic, 1e6, 0.7), 100);
}

TEST(CanBusLoad, FourBusesAt100HzIsAboutAQuarter) {
  // 37 drives and 6 boards over four buses, as the default arm file.
  const std::vector<CycleTraffic> buses = {cycle(10, 2), cycle(9, 2), cycle(9, 1), cycle(9, 1)};
  double worst = 0;
  for (const CycleTraffic& bus : buses) worst = std::max(worst, busLoadFraction(bus, 100, 1e6));
  EXPECT_NEAR(worst, 0.24, 0.01);
  EXPECT_LT(worst, 0.7);
  EXPECT_NEAR(busLoadFraction(cycle(10, 2), 100, 1e6), 0.2425, 1e-12);
}

TEST(CanBusLoad, BackgroundTrafficAndEdges) {
  const CycleTraffic traffic = cycle(10, 2);
  // The console's heartbeat every 20 ms: 50 one-byte frames per second.
  const double heartbeat_bits_per_s = 50.0 * worstCaseFrameBits(1);
  EXPECT_NEAR(busLoadFraction(traffic, 100, 1e6, heartbeat_bits_per_s), 0.2425 + 0.00325, 1e-12);
  const double rate = maxCycleRateHz(traffic, 1e6, 0.7, heartbeat_bits_per_s);
  EXPECT_NEAR(busLoadFraction(traffic, rate, 1e6, heartbeat_bits_per_s), 0.7, 1e-12);
  EXPECT_EQ(maxCycleRateHz(traffic, 1e6, 0.7, 1e6), 0.0);
  EXPECT_TRUE(std::isinf(maxCycleRateHz(CycleTraffic{}, 1e6, 0.7)));
  CycleTraffic bad;
  EXPECT_FALSE(bad.add(9, 1));
  EXPECT_EQ(worstCaseCycleBits(bad), 0u);
}

}  // namespace
}  // namespace cdhm::can
