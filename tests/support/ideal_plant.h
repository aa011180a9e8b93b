#pragma once
// A plant for emulated CAN nodes without the physics' cost: motors that follow their demand at the
// speed limit, sensors on a bounded random walk. What the console's setpoint generation and
// watchdogs see, for unit and property tests.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/can/bus_map.h"
#include "core/can/emulation/node_set.h"
#include "core/model/arm_model.h"

namespace cdhm::test {

// Motors that follow their demand at the cable speed limit, sensors on a random walk: what the
// console's setpoint generation sees, without the physics' cost.
struct IdealPlant : can::emulation::Plant {
  explicit IdealPlant(const model::ArmModel& arm, const can::BusMap& map) : map(map) {
    feed_min = static_cast<std::int32_t>(std::llround(arm.feed.travel_min_m * arm.feed.counts_per_m));
    feed_max = static_cast<std::int32_t>(std::llround(arm.feed.travel_max_m * arm.feed.counts_per_m));
    feed_switch_band = static_cast<std::int32_t>(std::llround(0.001 * arm.feed.counts_per_m));
    for (const can::DriveSpec& d : map.drives) {
      const double cpm = d.isFeed() ? arm.feed.counts_per_m : arm.motors.countsPerMetre();
      pos.push_back(
          d.isFeed() ? 0
                     : static_cast<std::int32_t>(std::llround((0.002 + 0.0001 * d.cable) * cpm)));
      step.push_back(static_cast<std::int32_t>(
          (d.isFeed() ? arm.feed.max_speed_m_s : arm.motors.max_speed_m_s) * 0.01 * cpm));
    }
    demand = pos;
    enabled.assign(pos.size(), false);
    adc.assign(static_cast<std::size_t>(arm.angles()), 2048);
  }
  void advanceAndSample(double, std::vector<std::int32_t>& d,
                        std::vector<std::uint16_t>& s) override {
    for (std::size_t i = 0; i < pos.size(); ++i) {
      if (enabled[i]) pos[i] += std::clamp(demand[i] - pos[i], -step[i], step[i]);
      if (map.drives[i].isFeed()) pos[i] = std::clamp(pos[i], feed_min, feed_max);  // the ends of travel
      d[i] = pos[i];
    }
    for (std::size_t k = 0; k < s.size(); ++k) {
      adc[k] = static_cast<std::uint16_t>(std::clamp<int>(adc[k] + walk(rng), 1048, 3048));
      s[k] = adc[k];
    }
  }
  void actuate(int i, bool on, std::int32_t d) override {
    enabled[static_cast<std::size_t>(i)] = on;
    demand[static_cast<std::size_t>(i)] = d;
  }
  // The feed: held at the ends of its travel (a demand beyond is blocked), with a limit switch
  // closed within 1 mm of either end.
  bool blocked(int i) const override {
    const std::size_t k = static_cast<std::size_t>(i);
    return map.drives[k].isFeed() && enabled[k] &&
           ((demand[k] < feed_min && pos[k] == feed_min) || (demand[k] > feed_max && pos[k] == feed_max));
  }
  std::uint8_t limitSwitches(int i) const override {
    const std::size_t k = static_cast<std::size_t>(i);
    if (!map.drives[k].isFeed()) return 0;
    return static_cast<std::uint8_t>((pos[k] <= feed_min + feed_switch_band ? 1 : 0) |
                                     (pos[k] >= feed_max - feed_switch_band ? 2 : 0));
  }
  const can::BusMap& map;
  std::int32_t feed_min = 0, feed_max = 0, feed_switch_band = 0;
  std::vector<std::int32_t> pos, demand, step;
  std::vector<bool> enabled;
  std::vector<std::uint16_t> adc;
  std::mt19937 rng{7};
  std::uniform_int_distribution<int> walk{-3, 3};
};

}  // namespace cdhm::test
