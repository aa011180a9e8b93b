// Steering live from a script (`steer.commands`) in the lockstep runner: the shipped dog-leg and
// climbing turn against issue 15's bars (every joint centre within 5 mm of the leader on the
// simulator's true angles feeding in and out, back at the start within 5 mm, cables within ±2 mm
// and never slack), summary.json's "steer" and DIR/steered-path.json, tracing that file again as a
// planned path, and the steer section's bad inputs.

#include <gtest/gtest.h>

#include <QFile>
#include <QJsonArray>
#include <QTemporaryDir>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/io/json_reader.h"
#include "core/io/path_file.h"
#include "core/model/kinematics.h"
#include "core/planning/path.h"
#include "core/planning/tip_following_planner.h"
#include "core/experiment/experiment.h"
#include "core/experiment/experiment_runner.h"
#include "core/sim/simulated_arm_factory.h"
#include "tests/support/sanitizers.h"
#include "tests/support/test_arm.h"

namespace cdhm::experiment {
using namespace runtime;
using namespace record;
namespace {

const model::ArmModel& arm() { return test::defaultArm(); }

struct SteerResult {
  ExperimentResult run;
  QJsonObject steer;
};

SteerResult runShipped(const std::string& name, const QTemporaryDir& dir) {
  const Experiment e = loadExperiment(test::resourcePath("experiments/" + name + ".json"), arm());
  EXPECT_TRUE(e.steer);
  SteerResult r{runExperiment(e, arm(), sim::simulatedArmFactory, dir.path().toStdString()), {}};
  r.steer = r.run.summary["steer"].toObject();
  return r;
}

void expectBars(const SteerResult& r, double feed_in_mm) {
  const QJsonObject& s = r.steer;
  ASSERT_TRUE(s["begun"].toBool());
  // Fed all the way in and back out, no stop but the end of the stroke at the very end.
  EXPECT_NEAR(s["feed_max_mm"].toDouble(), feed_in_mm, 0.01);
  EXPECT_NEAR(s["feed_end_mm"].toDouble(), 0.0, 0.01);
  for (const auto& stop : s["stops"].toArray())
    EXPECT_EQ(stop.toObject()["kind"].toString(), "feed stroke") << stop.toObject()["reason"].toString().toStdString();
  EXPECT_EQ(s["clamped"].toInt(), 0);
  EXPECT_NEAR(s["grown_m"].toDouble(), feed_in_mm / 1000.0, 0.01);
  // The true shape against the leader, every cycle feeding in and backing out.
  const QJsonObject truth = s["truth"].toObject();
  EXPECT_LE(truth["joint_center_max_error_mm"].toDouble(), 5.0);
  EXPECT_LE(truth["tip_max_error_mm"].toDouble(), 5.0);
  EXPECT_GT(s["feeding_in"].toObject()["cycles"].toDouble(), 3000);
  EXPECT_GT(s["feeding_back"].toObject()["cycles"].toDouble(), 3000);
  EXPECT_EQ(truth["cycles"].toDouble(), s["cycles"].toDouble());
  // Back where it began.
  const QJsonObject back = s["return"].toObject();
  EXPECT_NEAR(back["feed_mm"].toDouble(), 0.0, 0.05);
  EXPECT_LE(back["joint_center_max_mm"].toDouble(), 5.0);
  EXPECT_EQ(back["from"].toString(), "the simulator's true angles");
  // Every cable within ±2 mm and never slack.
  for (const auto& c : r.run.summary["cables"].toArray()) {
    EXPECT_GE(c.toObject()["eps_min_mm"].toDouble(), -2.0) << c.toObject()["cable"].toInt();
    EXPECT_LE(c.toObject()["eps_max_mm"].toDouble(), 2.0) << c.toObject()["cable"].toInt();
  }
  double least = std::numeric_limits<double>::infinity();
  for (const TelemetryRow& row : r.run.rows)
    if (row.t_s >= 1.0) least = std::min(least, row.tension_N.minCoeff());
  EXPECT_GT(least, 5.0) << "a cable went (nearly) slack";
}

TEST(SteerRun, TheDogLegIsFollowedInAndOutAndTracedAgainFromItsPathFile) {
  // Two runs of 44 simulated seconds (42 s of CI under the sanitizers): the steering runs sanitized
  // in the climbing turn below, a path file's reading in path_file_test, a path traced on the
  // simulated arm in ControlLoop.TracesAPath….
  CDHM_DEFAULT_PRESET_ONLY();
  QTemporaryDir dir;
  const SteerResult r = runShipped("steer-dog-leg", dir);
  expectBars(r, 800.0);
  // The leader turned 31.5° one way and back: the tip ends parallel to the axis, offset sideways.
  const std::string file = dir.path().toStdString() + "/steered-path.json";
  const planning::PathSpec spec = io::loadPathFile(file);
  const planning::Path path(spec);
  EXPECT_NEAR(path.length(), r.steer["length_m"].toDouble(), 1e-3);
  const Eigen::Vector3d end_t = path.tangent(path.length());
  EXPECT_NEAR(end_t.x(), 1.0, 1e-4);
  EXPECT_GT(path.waypoints().back().y(), 0.15);
  EXPECT_NEAR(path.waypoints().back().z(), 0.0, 1e-9);

  // Planned from the file at 800 mm of feed (where the steering rested, 41–43 s) against the
  // steering's own joint targets then: the same shape.
  const planning::TipFollowingPlanner planner(arm(), path);
  planning::TipFollowingPlan plan;
  planner.plan(0.8, plan);
  const TelemetryRow* rest = nullptr;
  for (const TelemetryRow& row : r.run.rows)
    if (row.t_s >= 42.5 && !rest) rest = &row;
  ASSERT_TRUE(rest);
  model::ArmPose steered, traced;
  steered.resize(arm().joints());
  traced.resize(arm().joints());
  model::forwardKinematics(arm(), rest->desired_deg * (std::numbers::pi / 180.0), 0.8, steered);
  model::forwardKinematics(arm(), plan.angles_rad, 0.8, traced);
  double worst = 0;
  for (int i = 0; i < arm().joints(); ++i)
    worst = std::max(worst, (steered.joint_center[i] - traced.joint_center[i]).norm());
  EXPECT_LT(worst, 0.002);
  RecordProperty("retrace_planned_center_mm", std::to_string(worst * 1000));

  // Traced again on the simulator as a planned path: completed, the true body on it within 2 mm.
  const QString e_file = dir.path() + "/retrace.json";
  QFile f(e_file);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(R"({"name": "retrace", "duration_s": 44, "sim": {"seed": 1},
              "path": {"file": "steered-path.json", "origin": "base", "feed_speed_mm_s": 20, "feed_mm": 800}})");
  f.close();
  QTemporaryDir out;
  const ExperimentResult again = runExperiment(loadExperiment(e_file.toStdString(), arm()), arm(), sim::simulatedArmFactory, out.path().toStdString());
  const QJsonObject p = again.summary["path"].toObject();
  EXPECT_TRUE(p["completed"].toBool());
  EXPECT_LE(p["truth"].toObject()["joint_center_max_error_mm"].toDouble(), 2.0);
}

TEST(SteerRun, TheClimbingTurnIsFollowedInAndOut) {
  QTemporaryDir dir;
  const SteerResult r = runShipped("steer-climbing-turn", dir);
  expectBars(r, 750.0);
  // It climbed: the leader's end is above the feed axis and off to +y.
  const planning::PathSpec spec = io::loadPathFile(dir.path().toStdString() + "/steered-path.json");
  EXPECT_GT(spec.waypoints_m.back().z(), 0.05);
  EXPECT_GT(spec.waypoints_m.back().y(), 0.1);
}

class SteerSection : public ::testing::Test {
 protected:
  std::string write(const std::string& body) {
    const QString file = m_dir.path() + "/e.json";
    QFile f(file);
    EXPECT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(("{\"name\": \"s\", \"duration_s\": 10, " + body + "}").c_str());
    return file.toStdString();
  }
  void expectRefused(const std::string& body, const std::string& field, const std::string& reason) {
    const std::string file = write(body);
    try {
      loadExperiment(file, arm());
      ADD_FAILURE() << "accepted: " << body;
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    }
  }
  QTemporaryDir m_dir;
};

TEST_F(SteerSection, CommandsHoldUntilTheNextInUnitsOfTheFile) {
  const Experiment e = loadExperiment(write(R"("steer": {"commands": [
      {"t_s": 1, "feed_mm_s": 20, "yaw_deg_per_m": 90},
      {"t_s": 4, "feed_mm_s": -10, "pitch_deg_per_m": -45}]})"), arm());
  ASSERT_TRUE(e.steer);
  EXPECT_EQ(e.steer->commandAt(0.5).feed_m_s, 0.0);
  EXPECT_DOUBLE_EQ(e.steer->commandAt(1.0).feed_m_s, 0.02);
  EXPECT_NEAR(e.steer->commandAt(3.9).yaw_rad_per_m, std::numbers::pi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(e.steer->commandAt(9).feed_m_s, -0.01);
  EXPECT_NEAR(e.steer->commandAt(9).pitch_rad_per_m, -std::numbers::pi / 4, 1e-12);
  EXPECT_EQ(e.steer->commandAt(9).yaw_rad_per_m, 0.0);
}

TEST_F(SteerSection, BadSteerSectionsAreRefusedWithTheField) {
  expectRefused(R"("steer": {"commands": []})", "steer.commands", "at least one");
  expectRefused(R"("steer": {})", "steer.commands", "");
  expectRefused(R"("steer": {"commands": [{"t_s": 1, "feed_mm_s": 80}]})", "steer.commands[0].feed_mm_s", "beyond the feed");
  expectRefused(R"("steer": {"commands": [{"t_s": 3, "feed_mm_s": 1}, {"t_s": 2, "feed_mm_s": 1}]})",
                "steer.commands[1].t_s", "time order");
  expectRefused(R"("steer": {"commands": [{"t_s": 11, "feed_mm_s": 1}]})", "steer.commands[0].t_s", "duration_s");
  expectRefused(R"("steer": {"commands": [{"t_s": 1, "feed_mm_s": 1, "roll_deg_per_m": 3}]})",
                "steer.commands[0].roll_deg_per_m", "");
  expectRefused(R"("steer": {"commands": [{"t_s": 1, "feed_mm_s": 1, "yaw_deg_per_m": 1e9}]})",
                "steer.commands[0].yaw_deg_per_m", "not a curvature");
  expectRefused(R"("steer": {"commands": [{"t_s": 1, "feed_mm_s": 1}]}, "targets": [{"t_s": 1, "joint": 1, "alpha_deg": 5}])",
                "steer", "no path, targets or waveforms");
}

TEST_F(SteerSection, AShapeBeyondALimitWhenSteeringBeginsFailsTheRunNamingIt) {
  // Motors with less travel than the steering's 2 mm margin: no shape is within it, not even the
  // straight arm at rest.
  model::ArmModel tight = arm();
  tight.motors.travel_min_m = -0.0015;
  tight.motors.travel_max_m = 0.0015;
  const Experiment e = loadExperiment(write(R"("steer": {"commands": [{"t_s": 1, "feed_mm_s": 10}]})"), tight);
  try {
    runExperiment(e, tight, sim::simulatedArmFactory, "");
    FAIL() << "ran";
  } catch (const io::InputError& err) {
    EXPECT_EQ(err.field(), "steer");
    EXPECT_NE(err.reason().find("cannot begin steering"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace cdhm::experiment
