#pragma once
// Collecting calibration pairs on the simulated arm: the arm is pretensioned and moved in lockstep
// (ControlCycle on SimulatedArm, as `cdhm run` does), one sensor axis at a time across its range
// like the paper's one-by-one calibration (Section IV.A), and at every settled pose each cycle's
// (true angle from the simulator, raw ADC count) of the swept sensor is a pair.

#include <functional>
#include <stdexcept>
#include <vector>

#include "core/calibration/arm_calibration.h"
#include "core/model/arm_model.h"

namespace cdhm::calibration {

struct SimCollectionOptions {
  double amplitude_deg = 20.0;  ///< each axis is swept over ±this (at most the soft limit)
  int levels = 9;               ///< poses per sweep, evenly spaced, both ends included (≥ 2)
  int samples_per_pose = 20;    ///< control cycles recorded at each pose
  double settle_s = 0.3;        ///< the swept joint near its target and slower than
                                ///< max_rate_deg_s for this long first
  double max_rate_deg_s = 0.5;  ///< and a sample only while it is this still (filter lag)
  double max_wait_s = 8.0;      ///< longest wait for a pose to settle; then it is a failure
  std::vector<int> sensors;     ///< the axes to sweep, [α1, β1, …] indices; empty: all of them
  /// Asked every control cycle (another thread's cancel): true ends the collection with
  /// CollectionCancelled within one cycle of simulated time.
  std::function<bool()> cancelled;
};

/// Thrown by collectOnSimulatedArm when its options' `cancelled` says so.
struct CollectionCancelled : std::runtime_error {
  CollectionCancelled() : std::runtime_error("the collection was cancelled") {}
};

/// What a collection gives: the pairs and, for checking, the simulator's true sensor mappings.
struct SimCollection {
  ArmPoints points;  ///< index [α1, β1, …] (empty for an axis not swept); pose = running number
  std::vector<model::SensorCalibration> truth;  ///< the simulated sensors' true mappings
  int poses = 0;
  double sim_time_s = 0;
};

/// Pretensions a SimulatedArm of `arm` (its sim section: seed, sensor_gain_spread,
/// sensor_offset_spread_counts give the true mappings) and sweeps every axis. The controller sees
/// angles through `arm.sensors.calibration`, so with sensor errors the true poses differ from the
/// targets; the pairs use the true angles. Throws std::invalid_argument for bad options and
/// std::runtime_error if the arm faults or a pose does not settle.
SimCollection collectOnSimulatedArm(const model::ArmModel& arm,
                                    const SimCollectionOptions& options = {});

/// collectOnSimulatedArm one joint at a time (both its axes; options.sensors is ignored), each on
/// a fresh simulator of `arm` (same sim section and seed: the same true sensors), merged into one
/// collection with the poses numbered on. `progress(j)` is called before joint j (0-based) and
/// `progress(joints)` at the end: what a progress bar needs, which one collection cannot give.
/// Throws as collectOnSimulatedArm does, CollectionCancelled included.
SimCollection collectJointByJoint(const model::ArmModel& arm, const SimCollectionOptions& options,
                                  const std::function<void(int joint)>& progress = {});

}  // namespace cdhm::calibration
