#pragma once
// The seam's factory of the simulated arm (architecture.md): the console's default arm, without
// SimulatedArm's own header or the simulator's. The layering test lets core/runtime, widgets/ and
// app/console include this header of core/sim and no other.

#include <memory>
#include <string>

#include "core/hw/arm.h"

namespace cdhm::env {
struct Environment;
}

namespace cdhm::sim {

/// The session's factory of the in-process simulated arm (SimulatedArm on MuJoCo); with an
/// environment its links touch the solids.
hw::ArmFactory simulatedArmFactory(std::shared_ptr<const env::Environment> environment = nullptr);

/// Why `arm` cannot be simulated ("sim.timestep_s: even … s …": no physics step down to 1/64 of
/// its timestep is stable, core/sim/arm_physics.h), or "" where it can: for a program to refuse
/// the arm file before it makes the simulated arm, whose construction would throw.
std::string simulationRefusal(const model::ArmModel& arm);

}  // namespace cdhm::sim
