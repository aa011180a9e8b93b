#pragma once
// The console's CanArm and the emulated nodes wired in one process (LoopbackTransport, simulated
// time), for the CanArm tests: the shipped arm, its bus map on virtualcan's two interfaces, and
// either the simulated arm or the ideal plant underneath.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "app/armsim/simulator_plant.h"
#include "core/can/can_arm.h"
#include "core/can/emulation/loopback_transport.h"
#include "core/can/emulation/node_set.h"
#include "core/io/arm_file.h"
#include "tests/support/ideal_plant.h"
#include "tests/support/test_arm.h"

namespace cdhm::can {

inline const io::ArmFile& armFile() {
  static const io::ArmFile f =
      io::loadArmFileWithBusMap(test::resourcePath("arms/sjtu-cdhm12.json"));
  return f;
}

// The console side and the far side, wired in process.
struct Rig {
  /// `home_feed`: CanArmOptions::home_feed (the emulated feed's encoder counts from 0 at power-on,
  /// so a connect without it is refused).
  explicit Rig(bool ideal = false, double rate_hz = 100,
               const char* spec = "virtualcan:can0,can1", bool home_feed = true,
               can::DriveMode mode = can::DriveMode::kPosition) {
    const auto& f = armFile();
    arm = f.model;
    map = *f.bus_map;
    map.drive_mode = mode;
    std::string error;
    EXPECT_TRUE(can::parseBusLayout(spec, map, layout, error)) << error;
    if (ideal)
      plant = std::make_unique<test::IdealPlant>(arm, map);
    else
      plant = std::make_unique<armsim::SimulatorPlant>(arm, map);
    nodes = std::make_unique<can::emulation::NodeSet>(map, layout.interface_of_bus, *plant,
                                                      1.0 / rate_hz);
    std::vector<std::string> names;
    for (const auto& i : layout.interfaces) names.push_back(i.log_name);
    auto t = std::make_unique<can::emulation::LoopbackTransport>(names, *nodes, 1.0 / rate_hz);
    loop = t.get();
    CanArmOptions o;
    o.rate_hz = rate_hz;
    o.home_feed = home_feed;
    can_arm = std::make_unique<CanArm>(arm, map, layout, std::move(t), o);
  }
  bool fault(const char* spec) {
    can::emulation::FaultSpec f;
    std::string error;
    const bool ok = can::emulation::parseFaultSpec(spec, f, error) && nodes->addFault(f, error);
    EXPECT_TRUE(ok) << error;
    return ok;
  }
  int driveOfCable(int cable) const { return map.driveIndex(cable); }

  model::ArmModel arm;
  can::BusMap map;
  can::BusLayout layout;
  std::unique_ptr<can::emulation::Plant> plant;
  std::unique_ptr<can::emulation::NodeSet> nodes;
  can::emulation::LoopbackTransport* loop = nullptr;
  std::unique_ptr<CanArm> can_arm;
};

// Holds every motor where the reading says, for `cycles` cycles; returns the last reading.
inline hw::ArmReading holdFor(Rig& r, int cycles) {
  hw::ArmReading reading(r.arm);
  hw::ArmCommand cmd(r.arm);
  for (int k = 0; k < cycles; ++k) {
    r.can_arm->read(0, reading);
    cmd.motor_setpoint_m = reading.motor_m;
    cmd.feed_setpoint_m = reading.feed_m;
    r.can_arm->write(0, cmd);
  }
  return reading;
}

}  // namespace cdhm::can
