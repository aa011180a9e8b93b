#include "core/experiment/steer_run.h"

#include <QJsonArray>
#include <cmath>

#include "core/io/json_reader.h"
#include "core/io/path_file.h"
#include "core/model/kinematics.h"

namespace cdhm::experiment {
namespace {

// Waypoint spacing of the saved leader.
constexpr double kSavedStep_m = 0.01;

Eigen::VectorXd pathLengths(const model::ArmModel& arm, const Eigen::VectorXd& angles_rad) {
  Eigen::VectorXd l(arm.cables());
  model::cablePathLengths(arm, angles_rad, l);
  return l;
}

}  // namespace

SteerRun::SteerRun(const Experiment& e, const model::ArmModel& arm, const Eigen::VectorXd& theta0_rad)
    : m_e(e), m_arm(arm), m_steering(arm, pathLengths(arm, theta0_rad)) {}

void SteerRun::step(double t_s, double dt_s, runtime::ControlCycle& cycle, Eigen::VectorXd& desired) {
  const SteerSpec& spec = *m_e.steer;
  m_t_s = t_s;
  if (!m_begun) {
    if (t_s < spec.commands.front().t_s) return;
    planning::SteerStop why;
    if (!m_steering.begin(desired, cycle.reading().feed_m, why))
      throw io::InputError(m_e.source, "steer",
                           "cannot begin steering at t = " + std::to_string(t_s) + " s: " + why.reason.data());
    m_begun = true;
    m_feed_max_m = m_steering.feed();
  }
  m_steering.setCommand(spec.commandAt(t_s));
  double feed_sp = 0;
  m_steering.step(dt_s, desired, feed_sp);
  cycle.setFeedSetpoint(feed_sp);
  m_feed_max_m = std::max(m_feed_max_m, feed_sp);
  // A new stop: when, and why.
  if (m_steering.stopCount() != m_stops_seen) {
    m_stops_seen = m_steering.stopCount();
    const planning::SteerStop& s = m_steering.lastStop();
    m_stops.push_back({t_s, planning::steerStopKindName(s.kind), s.reason.data()});
  }
}

void SteerRun::centres(const Eigen::VectorXd& angles_rad, double feed_m, Eigen::Matrix3Xd& out) const {
  model::ArmPose& pose = m_pose;
  model::forwardKinematics(m_arm, angles_rad, feed_m, pose);
  out.resize(3, m_arm.joints());
  for (int i = 0; i < m_arm.joints(); ++i) out.col(i) = pose.joint_center[static_cast<std::size_t>(i)];
}

void SteerRun::add(const Eigen::VectorXd& angles_rad, const Eigen::VectorXd* truth_rad, double feed_m) {
  if (!m_begun) return;
  const planning::PathDeviation d = m_steering.deviation(angles_rad, feed_m);
  m_all.add(d);
  (m_steering.feedSpeed() < 0.0 ? m_back : m_in).add(d);
  if (truth_rad) {
    m_has_truth = true;
    m_truth.add(m_steering.deviation(*truth_rad, feed_m));
  }
  const Eigen::VectorXd& shape = truth_rad ? *truth_rad : angles_rad;
  if (!m_have_first) {
    centres(shape, feed_m, m_first);
    m_first_feed_m = feed_m;
    m_have_first = true;
  }
  m_last_angles = shape;  // its centres are computed once, for the summary
  m_last_feed_m = feed_m;
}

QJsonObject SteerRun::toJson() const {
  const planning::LiveSteering& st = m_steering;
  QJsonObject o = m_all.json();
  o["from"] = "sensors";
  o["begun"] = m_begun;
  o["length_m"] = st.leader().length();
  o["grown_m"] = st.leader().length() - st.leader().grownFrom();
  o["feed_begin_mm"] = 1000.0 * st.feedAtBegin();
  o["feed_max_mm"] = 1000.0 * m_feed_max_m;
  o["feed_end_mm"] = 1000.0 * st.feed();
  o["curvature_limit_deg_per_m"] = st.curvatureLimit() * 180.0 / 3.14159265358979323846;
  o["feeding_in"] = m_in.json();
  o["feeding_back"] = m_back.json();
  if (m_has_truth) {
    QJsonObject t = m_truth.json();
    t["from"] = "the simulator's true angles";
    o["truth"] = t;
  }
  o["clamped"] = st.clampCount();
  QJsonArray stops;
  for (const Stop& s : m_stops)
    stops.append(QJsonObject{{"t_s", s.t_s}, {"kind", QString::fromStdString(s.kind)},
                             {"reason", QString::fromStdString(s.reason)}});
  o["stops"] = stops;
  if (m_have_first) {
    // Where the body ended against where it was when steering began.
    Eigen::Matrix3Xd last;
    centres(m_last_angles, m_last_feed_m, last);
    o["return"] = QJsonObject{{"feed_mm", 1000.0 * (m_last_feed_m - m_first_feed_m)},
                              {"joint_center_max_mm", 1000.0 * (last - m_first).colwise().norm().maxCoeff()},
                              {"from", m_has_truth ? "the simulator's true angles" : "sensors"}};
  }
  return o;
}

void SteerRun::writePath(const std::string& out_dir) const {
  io::savePathFile(out_dir + "/steered-path.json", m_steering.leader().toPathSpec(kSavedStep_m));
}

}  // namespace cdhm::experiment
