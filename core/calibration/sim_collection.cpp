#include "core/calibration/sim_collection.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/model/units.h"
#include "core/runtime/control_cycle.h"

namespace cdhm::calibration {
namespace {
constexpr double kReachedDeg = 0.5;  // the swept joint's measured angle this near its target
}  // namespace

SimCollection collectOnSimulatedArm(const model::ArmModel& arm, const hw::ArmFactory& make_arm,
                                    const SimCollectionOptions& o) {
  const double soft_deg = arm.controller.soft_limit_rad * kRadToDeg;
  if (!(o.amplitude_deg > 0.0 && o.amplitude_deg <= soft_deg + 1e-9))
    throw std::invalid_argument("the sweep amplitude must be in (0, " + std::to_string(soft_deg) +
                                "]° (the soft limit)");
  if (o.levels < 2) throw std::invalid_argument("a sweep needs at least 2 levels");
  if (o.samples_per_pose < 1) throw std::invalid_argument("at least one sample per pose");
  std::vector<int> sweep = o.sensors;
  if (sweep.empty())
    for (int s = 0; s < arm.angles(); ++s) sweep.push_back(s);
  for (int s : sweep)
    if (s < 0 || s >= arm.angles())
      throw std::invalid_argument("no sensor " + std::to_string(s) + " on an arm of " +
                                  std::to_string(arm.angles()));

  const std::unique_ptr<hw::Arm> made = make_arm(arm);
  hw::Arm& hw = *made;
  if (!hw.capabilities().ground_truth || !hw.truth())
    throw std::invalid_argument("collecting calibration pairs needs an arm with ground truth (the simulated arm)");
  runtime::ControlCycle cycle(arm, hw);
  std::string error;
  if (!cycle.connect(error))
    throw std::runtime_error("the simulated arm did not connect: " + error);
  const hw::ArmTruth& truth = *hw.truth();
  const double dt = 1.0 / arm.controller.rate_hz;
  long k = 0;
  auto step = [&] {
    if (o.cancelled && o.cancelled()) throw CollectionCancelled();
    cycle.step(k * dt, dt);
    ++k;
  };
  auto fault = [&](const std::string& what) {
    return std::runtime_error(what + " (state " + runtime::stateName(cycle.state()) +
                              "): " + cycle.lastFault().text.data());
  };
  // Pretension as `cdhm run` does, then run the controller.
  step();
  cycle.beginPretension();
  while (cycle.state() == runtime::State::kPretensioning) step();
  if (cycle.state() != runtime::State::kReady) throw fault("pretension failed");
  if (!cycle.start()) throw fault("the controller did not start");

  SimCollection out;
  out.points.resize(static_cast<size_t>(arm.angles()));
  out.truth = truth.sensors;
  Eigen::VectorXd desired = Eigen::VectorXd::Zero(arm.angles());
  const long settle_cycles = std::max(1L, std::lround(o.settle_s / dt));
  const long max_wait = std::lround(o.max_wait_s / dt);

  // Moves to `desired` and waits until the swept axis is near its target and the arm is still.
  auto settle = [&](int sensor, double target_deg) {
    cycle.setDesired(desired);
    long still = 0;
    for (long waited = 0; still < settle_cycles; ++waited) {
      if (waited > max_wait) {
        char buf[200];
        std::snprintf(
            buf, sizeof buf,
            ": the pose at %g° did not settle within %g s (it reads %.3f° and moves at %.2f°/s)",
            target_deg, o.max_wait_s, cycle.reading().angles_rad[sensor] * kRadToDeg,
            truth.angle_rates_rad_s[sensor] * kRadToDeg);
        throw std::runtime_error(io::sensorName(sensor) + buf);
      }
      step();
      if (cycle.state() != runtime::State::kRunning)
        throw fault("the arm stopped during the calibration");
      const bool reached =
          std::abs(cycle.reading().angles_rad[sensor] * kRadToDeg - target_deg) < kReachedDeg;
      const bool quiet = std::abs(truth.angle_rates_rad_s[sensor]) * kRadToDeg < o.max_rate_deg_s;
      still = reached && quiet ? still + 1 : 0;
    }
  };

  for (int sensor : sweep) {
    for (int level = 0; level < o.levels; ++level) {
      const double target_deg = -o.amplitude_deg + 2.0 * o.amplitude_deg * level / (o.levels - 1);
      desired.setZero();
      desired[sensor] = target_deg / kRadToDeg;
      settle(sensor, target_deg);
      // The pairs: this cycle's raw count and the simulator's true angle at the same instant.
      for (int n = 0; n < o.samples_per_pose; ++n) {
        step();
        if (cycle.state() != runtime::State::kRunning)
          throw fault("the arm stopped during the calibration");
        if (std::abs(truth.angle_rates_rad_s[sensor]) * kRadToDeg >= o.max_rate_deg_s) continue;
        out.points[static_cast<size_t>(sensor)].push_back(
            {truth.angles_rad[sensor] * kRadToDeg,
             static_cast<double>(cycle.reading().sensor_counts[sensor]), out.poses});
      }
      ++out.poses;
    }
    // Back to straight before the next axis.
    desired.setZero();
    settle(sensor, 0.0);
  }
  out.sim_time_s = k * dt;
  return out;
}

SimCollection collectJointByJoint(const model::ArmModel& arm, const hw::ArmFactory& make_arm,
                                  const SimCollectionOptions& options,
                                  const std::function<void(int joint)>& progress) {
  SimCollection all;
  all.points.resize(static_cast<std::size_t>(arm.angles()));
  for (int j = 0; j < arm.joints(); ++j) {
    if (options.cancelled && options.cancelled()) throw CollectionCancelled();
    if (progress) progress(j);
    SimCollectionOptions o = options;
    o.sensors = {2 * j, 2 * j + 1};
    const SimCollection c = collectOnSimulatedArm(arm, make_arm, o);
    for (int s : o.sensors)
      for (CalibrationPoint p : c.points[static_cast<std::size_t>(s)]) {
        p.pose += all.poses;
        all.points[static_cast<std::size_t>(s)].push_back(p);
      }
    all.poses += c.poses;
    all.sim_time_s += c.sim_time_s;
    if (all.truth.empty()) all.truth = c.truth;
  }
  if (progress) progress(arm.joints());
  return all;
}

}  // namespace cdhm::calibration
