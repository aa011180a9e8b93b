#pragma once
// The seam's factory of the simulated arm (architecture.md): the console's default arm, without
// SimulatedArm's own header or the simulator's. The layering test lets core/runtime, widgets/ and
// app/console include this header of core/sim and no other.

#include <memory>

#include "core/hw/arm.h"

namespace cdhm::env {
struct Environment;
}

namespace cdhm::sim {

/// The session's factory of the in-process simulated arm (SimulatedArm on MuJoCo); with an
/// environment its links touch the solids.
hw::ArmFactory simulatedArmFactory(std::shared_ptr<const env::Environment> environment = nullptr);

}  // namespace cdhm::sim
