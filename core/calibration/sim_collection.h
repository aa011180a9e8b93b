#pragma once
// Collecting calibration pairs on the simulated arm: the arm is pretensioned and moved in lockstep
// (ControlCycle on the simulated arm, as `cdhm run` does), one sensor axis at a time across its range
// like the paper's one-by-one calibration (Section IV.A), and at every settled pose each cycle's
// (true angle from the simulator, raw ADC count) of the swept sensor is a pair.

#include <functional>

#include "core/calibration/collection.h"
#include "core/hw/arm.h"
#include "core/model/arm_model.h"

namespace cdhm::calibration {

/// Pretensions the simulated arm `make_arm` makes of `arm` (its sim section: seed,
/// sensor_gain_spread, sensor_offset_spread_counts give the true mappings; the program hands in
/// sim::simulatedArmFactory(): nothing in core/ but core/sim names the simulated arm) and sweeps
/// every axis. The arm must report its ground truth (hw::ArmTruth: the true angles, their rates
/// and the sensors' true mappings), else std::invalid_argument. The controller sees
/// angles through `arm.sensors.calibration`, so with sensor errors the true poses differ from the
/// targets; the pairs use the true angles. Throws std::invalid_argument for bad options and
/// std::runtime_error if the arm faults or a pose does not settle.
SimCollection collectOnSimulatedArm(const model::ArmModel& arm, const hw::ArmFactory& make_arm,
                                    const SimCollectionOptions& options = {});

/// collectOnSimulatedArm one joint at a time (both its axes; options.sensors is ignored), each on
/// a fresh simulator of `arm` (same sim section and seed: the same true sensors), merged into one
/// collection with the poses numbered on. `progress(j)` is called before joint j (0-based) and
/// `progress(joints)` at the end: what a progress bar needs, which one collection cannot give.
/// Throws as collectOnSimulatedArm does, CollectionCancelled included.
SimCollection collectJointByJoint(const model::ArmModel& arm, const hw::ArmFactory& make_arm,
                                  const SimCollectionOptions& options,
                                  const std::function<void(int joint)>& progress = {});

}  // namespace cdhm::calibration
