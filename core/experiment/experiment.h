#pragma once
// EXPERIMENT.json (docs/cli.md, shared/design/experiments.md): what to run and what to ask of it.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/env/environment.h"
#include "core/model/arm_model.h"
#include "core/planning/live_steering.h"
#include "core/planning/path_spec.h"

namespace cdhm::experiment {

/// A step change of one joint's desired angles at a time; an axis not given keeps its target.
struct TargetStep {
  double t_s = 0;
  int joint = 1;  ///< 1-based
  std::optional<double> alpha_rad, beta_rad;
};

/// A smooth desired-angle trajectory of one axis, added to that axis's step target.
struct Waveform {
  enum class Shape { kSine, kTriangle };
  int joint = 1;
  model::Axis axis = model::Axis::kAlpha;
  Shape shape = Shape::kSine;
  double amplitude_rad = 0, period_s = 1, start_s = 0, cycles = 1;
  double end_s() const { return start_s + cycles * period_s; }
};

/// A curved path to trace by tip following while feeding (core/planning, PathExecution).
struct PathSpec {
  planning::PathSpec spec;       ///< waypoints in the base frame B (after the origin shift), markers
  std::string preset;            ///< the preset it came from ("paper-like", …), or empty
  double feed_speed_m_s = 0;     ///< cruise speed of the feed
  double feed_accel_m_s2 = 0;    ///< 0: the feed's own limit
  std::optional<double> feed_m;  ///< how far to feed; nullopt: until the tip reaches the path's end
  double start_s = 1.0;          ///< when feeding starts on the experiment's clock
  bool reverse = false;          ///< back out along the path after the end
  double dwell_s = 1.0;          ///< at the end before backing out
  bool move_to_start = false;    ///< move to the first pose first instead of refusing a far one
};

/// Steering live from a script (`steer.commands`, shared/design/environment.md): each command holds
/// from its time until the next; the first one begins steering from the arm's shape then.
struct SteerSpec {
  struct Timed {
    double t_s = 0;
    planning::SteerCommand command;  ///< as given: curvature beyond the limit is clamped when applied
  };
  std::vector<Timed> commands;  ///< in time order, at least one
  /// The command at experiment time t (a zero command before the first).
  planning::SteerCommand commandAt(double t_s) const;
};

struct Experiment {
  std::string name, source;
  double duration_s = 0;
  model::ControllerParams controller;  ///< the arm file's defaults with the file's overrides
  model::SimParams sim;
  bool pretension = true;               ///< run the pretension step first (default)
  std::vector<TargetStep> targets;      ///< in time order
  std::vector<Waveform> waveforms;
  std::optional<PathSpec> path;
  std::optional<SteerSpec> steer;  ///< excludes path, targets and waveforms
  /// The place the arm works in (`"environment": "FILE"`, relative to the experiment file, or
  /// `cdhm run --environment`): the simulated arm touches its solids, clearance is measured every
  /// cycle, and with `fixture` (default true; `"fixture": false` turns it off) the virtual fixture
  /// keeps the body out of its margin and a path that enters it is refused before motion.
  std::shared_ptr<const env::Environment> environment;
  bool fixture = true;
  /// The observer's settings: the arm file's `observer` with the experiment's overrides.
  model::ObserverParams observer;
  /// `sim.hidden_obstacles` (design/observer.md): solids only the simulated arm's physics knows
  /// (not the view, the clearance, the fixture or the observer). Null when there are none.
  std::shared_ptr<const env::Environment> hidden_obstacles;
  /// What the simulated arm's physics touches: the environment's solids, then the hidden ones
  /// (null when there are neither).
  std::shared_ptr<const env::Environment> physicsEnvironment() const;

  /// Desired angles at time t (rad, [α1, β1, …]), before soft-limit clamping.
  void desiredAt(double t_s, Eigen::Ref<Eigen::VectorXd> out) const;
  /// The joints the experiment moves (1-based, sorted).
  std::vector<int> movedJoints() const;
};

/// Loads and checks an experiment file against `arm` (its joints and soft limits). Throws
/// io::InputError naming the file, field and reason: unknown joint, target beyond the soft limit,
/// negative duration, unknown controller, malformed JSON, unknown keys.
Experiment loadExperiment(const std::string& path, const model::ArmModel& arm);

/// The same from the bytes of an experiment file in memory (the loader's fuzz entry). `name` is the
/// file that errors name and the one a path section's `file` is relative to (that CSV is still read
/// from disk). loadExperiment reads the file and runs the same loader.
Experiment loadExperimentFromBytes(const std::string& name, std::string_view bytes,
                                   const model::ArmModel& arm);

}  // namespace cdhm::experiment
