#pragma once
// An experiment's `steer.commands` run by the lockstep runner (`cdhm run`): live steering
// (core/planning/live_steering.h) cycle by cycle from a script, and what summary.json says of it
// (shared/design/environment.md "Steering live"):
//   "steer": {"length_m", "grown_m", "feed_begin_mm", "feed_max_mm", "feed_end_mm",
//             "joint_center_max_error_mm", "tip_max_error_mm", ... (from the sensors),
//             "feeding_in", "feeding_back", "truth": {...}, "clamped": N,
//             "stops": [{"t_s", "reason"}], "return": {...}}
// and DIR/steered-path.json, the leader as a path file that `cdhm run` can trace again.

#include <Eigen/Core>
#include <QJsonObject>
#include <string>
#include <vector>

#include "core/model/arm_model.h"
#include "core/model/kinematics.h"
#include "core/planning/live_steering.h"
#include "core/runtime/control_cycle.h"
#include "core/experiment/experiment.h"
#include "core/experiment/shape_stats.h"

namespace cdhm::experiment {

class SteerRun {
 public:
  /// For experiment `e` (it has a steer section) on `arm`; `theta0_rad`: the angles latched as the
  /// initial status (the motors' travel is measured from L(θ_0)).
  SteerRun(const Experiment& e, const model::ArmModel& arm, const Eigen::VectorXd& theta0_rad);

  /// One cycle at experiment time `t_s`: from the first command's time on, steers from `desired`
  /// (the joint targets so far) and the measured feed, then writes the joint targets into
  /// `desired` and the feed setpoint into `cycle`. Throws io::InputError when steering cannot
  /// begin (the arm's shape beyond a limit).
  void step(double t_s, double dt_s, runtime::ControlCycle& cycle, Eigen::VectorXd& desired);
  /// After the cycle: the measured shape (and the simulator's true one) against the leader.
  void add(const Eigen::VectorXd& angles_rad, const Eigen::VectorXd* truth_rad, double feed_m);

  bool begun() const { return m_begun; }
  const planning::LiveSteering& steering() const { return m_steering; }
  /// summary.json's "steer".
  QJsonObject toJson() const;
  /// Writes DIR/steered-path.json (the leader from s = 0 to its end, waypoints every 10 mm).
  void writePath(const std::string& out_dir) const;

 private:
  // Joint centres of `angles_rad` at `feed_m`.
  void centres(const Eigen::VectorXd& angles_rad, double feed_m, Eigen::Matrix3Xd& out) const;

  const Experiment& m_e;
  const model::ArmModel& m_arm;
  planning::LiveSteering m_steering;
  bool m_begun = false;
  double m_t_s = 0, m_feed_max_m = 0;
  int m_stops_seen = 0;
  struct Stop {
    double t_s;
    std::string kind, reason;
  };
  std::vector<Stop> m_stops;
  ShapeStats m_all, m_in, m_back, m_truth;
  bool m_has_truth = false;
  // The shape (true where known) when steering began and at the last cycle, and their feeds.
  Eigen::Matrix3Xd m_first;
  Eigen::VectorXd m_last_angles;
  mutable model::ArmPose m_pose;  // scratch of centres()
  double m_first_feed_m = 0, m_last_feed_m = 0;
  bool m_have_first = false;
};

}  // namespace cdhm::experiment
