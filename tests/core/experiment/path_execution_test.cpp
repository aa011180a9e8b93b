// Tracing a path while feeding: the feed reference's limits, pause / resume / reverse, the checks
// before any motion, and the curved-trajectory experiment against control.md's bar (in and out).

#include "core/planning/path_execution.h"

#include <gtest/gtest.h>

#include <QFile>
#include <QJsonArray>
#include <QTemporaryDir>
#include <cmath>
#include <numbers>

#include "core/io/json_reader.h"
#include "core/planning/path_presets.h"
#include "core/experiment/experiment.h"
#include "core/experiment/experiment_runner.h"
#include "core/sim/simulated_arm_factory.h"
#include "core/record/telemetry.h"
#include "tests/support/test_arm.h"

namespace cdhm::experiment {
using namespace runtime;
using namespace record;
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.01;

planning::Path paperLike() { return planning::paperLikePath(planning::straightTipX(test::defaultArm())); }

planning::FeedSettings feed(double speed = 0.02) {
  planning::FeedSettings f;
  f.speed_m_s = speed;
  return f;
}

TEST(PathExecution, FeedsWithinItsSpeedAndAccelerationAndEndsAtTheEnd) {
  const model::ArmModel& arm = test::defaultArm();
  planning::PathExecution x(arm, paperLike(), feed());
  EXPECT_DOUBLE_EQ(x.feedBegin(), arm.feed.travel_min_m);
  EXPECT_NEAR(x.feedEnd(), arm.feed.travel_max_m, 1e-12);  // the feed travel ends before the path
  std::string why;
  ASSERT_TRUE(x.start(x.firstPose(), why)) << why;
  Eigen::VectorXd desired(arm.angles());
  double f = 0, last_f = x.feedBegin(), last_v = 0;
  int cycles = 0;
  while (x.phase() == planning::PathPhase::kFeedingIn && cycles < 100000) {
    x.step(kDt, desired, f);
    const double v = (f - last_f) / kDt;
    EXPECT_LE(v, 0.02 + 1e-9);
    EXPECT_GE(v, -1e-12);
    EXPECT_LE(std::abs(v - last_v), arm.feed.max_accel_m_s2 * kDt + 1e-9) << "cycle " << cycles;
    EXPECT_EQ(desired, x.plan().angles_rad);
    EXPECT_LE(desired.cwiseAbs().maxCoeff(), arm.controller.soft_limit_rad);
    last_f = f;
    last_v = v;
    ++cycles;
  }
  EXPECT_EQ(x.phase(), planning::PathPhase::kAtEnd);
  EXPECT_DOUBLE_EQ(f, x.feedEnd());
  EXPECT_DOUBLE_EQ(x.progress(), 1.0);
  // 1 m at 20 mm/s plus one ramp's lost time (v/a = 0.1 s).
  EXPECT_NEAR(cycles * kDt, 1.0 / 0.02 + 0.02 / arm.feed.max_accel_m_s2, 0.05);
}

TEST(PathExecution, PauseBrakesAndHoldsResumeGoesOnReverseReturnsToTheStart) {
  const model::ArmModel& arm = test::defaultArm();
  planning::PathExecution x(arm, paperLike(), feed(0.05));
  std::string why;
  ASSERT_TRUE(x.start(x.firstPose(), why));
  Eigen::VectorXd desired(arm.angles());
  double f = 0;
  for (int k = 0; k < 300; ++k) x.step(kDt, desired, f);  // 3 s: cruising at 50 mm/s
  ASSERT_NEAR(x.feedSpeed(), 0.05, 1e-12);
  EXPECT_FALSE(x.resume());  // not paused
  ASSERT_TRUE(x.pause());
  const double at_pause = f;
  for (int k = 0; k < 100; ++k) x.step(kDt, desired, f);
  // Braked at the acceleration limit: v²/2a further, then still.
  EXPECT_NEAR(f - at_pause, 0.05 * 0.05 / (2 * arm.feed.max_accel_m_s2), 0.001);
  EXPECT_EQ(x.feedSpeed(), 0.0);
  const double held = f;
  for (int k = 0; k < 100; ++k) x.step(kDt, desired, f);
  EXPECT_EQ(f, held);
  EXPECT_EQ(x.phase(), planning::PathPhase::kPaused);
  ASSERT_TRUE(x.resume());
  for (int k = 0; k < 100; ++k) x.step(kDt, desired, f);
  EXPECT_GT(f, held + 0.03);
  ASSERT_TRUE(x.reverse());
  const Eigen::VectorXd plan_out_at = x.plan().angles_rad;
  int cycles = 0;
  while (x.phase() == planning::PathPhase::kReversing && cycles++ < 100000) x.step(kDt, desired, f);
  EXPECT_EQ(x.phase(), planning::PathPhase::kDone);
  EXPECT_DOUBLE_EQ(f, x.feedBegin());
  // Back at the start the planner gives the first pose again: reverse-out is the same path.
  EXPECT_LT((desired - x.firstPose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NE(plan_out_at, desired);
}

TEST(PathExecution, EveryNamedPresetPassesTheChecksOnTheShippedArm) {
  const model::ArmModel& arm = test::defaultArm();
  for (const char* name : {"straight", "arc", "s-curve", "helix", "paper-like"}) {
    const std::optional<planning::Path> p = planning::namedPreset(name, planning::straightTipX(arm));
    ASSERT_TRUE(p) << name;
    EXPECT_NO_THROW(planning::PathExecution(arm, *p, feed())) << name;
  }
  EXPECT_FALSE(planning::namedPreset("spiral"));
}

TEST(PathExecution, StartIsRefusedFarFromTheFirstPoseNamingTheJoint) {
  const model::ArmModel& arm = test::defaultArm();
  planning::PathExecution x(arm, paperLike(), feed());
  Eigen::VectorXd present = x.firstPose();
  present[2 * 4 + 1] += 2.0 * kDeg;  // joint 5 β two degrees off
  std::string why;
  EXPECT_FALSE(x.start(present, why));
  EXPECT_NE(why.find("joint 5 β"), std::string::npos) << why;
  EXPECT_NE(why.find("move the arm there first"), std::string::npos) << why;
  EXPECT_EQ(x.phase(), planning::PathPhase::kIdle);
}

TEST(PathExecution, APathBeyondTheJointLimitsIsRefusedWithTheArcLength) {
  const model::ArmModel& arm = test::defaultArm();
  // An arc of 0.3 m radius needs ≈ 2·asin(p/2R) = 31° per joint, beyond the 28° soft limit.
  try {
    planning::PathExecution x(arm, planning::arcPath(0.3, 1.5, planning::straightTipX(arm)), feed());
    FAIL() << "accepted";
  } catch (const planning::PathError& e) {
    EXPECT_EQ(e.where().rfind("s = ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos) << e.what();
  }
}

TEST(PathExecution, AKinkIsRefusedWithTheArcLengthWhereItFails) {
  const model::ArmModel& arm = test::defaultArm();
  const double x0 = planning::straightTipX(arm);
  planning::PathSpec spec;
  spec.waypoints_m = {{x0, 0, 0}, {x0 + 0.4, 0, 0}, {x0 + 0.41, 0.2, 0}, {x0 + 0.8, 0.2, 0}};
  try {
    planning::PathExecution x(arm, planning::Path(spec), feed());
    FAIL() << "accepted";
  } catch (const planning::PathError& e) {
    ASSERT_EQ(e.where().rfind("s = ", 0), 0u) << e.what();
    const double s = std::stod(e.where().substr(4));
    EXPECT_GT(s, 0.25) << e.what();  // near the corner at 0.4 m, not at the start
    EXPECT_LT(s, 0.7) << e.what();
  }
}

TEST(PathExecution, APathNeedingMoreCableTravelThanTheMotorsHaveIsRefused) {
  model::ArmModel arm = test::defaultArm();
  arm.motors.travel_min_m = -0.005;
  arm.motors.travel_max_m = 0.005;
  try {
    planning::PathExecution x(arm, planning::paperLikePath(planning::straightTipX(arm)), feed());
    FAIL() << "accepted";
  } catch (const planning::PathError& e) {
    EXPECT_NE(std::string(e.what()).find("motor travel"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cable "), std::string::npos) << e.what();
  }
}

TEST(PathExecution, TheDeviationOfThePlannedShapeIsZeroAndOfAnotherIsNot) {
  const model::ArmModel& arm = test::defaultArm();
  planning::PathExecution x(arm, paperLike(), feed());
  std::string why;
  ASSERT_TRUE(x.start(x.firstPose(), why));
  Eigen::VectorXd desired(arm.angles());
  double f = 0;
  for (int k = 0; k < 2000; ++k) x.step(kDt, desired, f);
  const planning::PathDeviation on = x.deviation(desired, f);
  EXPECT_LT(on.max_center_m, 1e-6);
  EXPECT_LT(on.tip_m, 1e-6);
  Eigen::VectorXd off = desired;
  off[0] += 1.0 * kDeg;  // joint 1 α: every centre beyond it swings sideways
  const planning::PathDeviation d = x.deviation(off, f);
  EXPECT_GT(d.max_center_m, 0.01);
  EXPECT_EQ(d.worst_joint, 12);
}

// ---- The experiment -------------------------------------------------------------------------

QJsonObject pathOf(const ExperimentResult& r) { return r.summary["path"].toObject(); }

void expectBar(const QJsonObject& o, const char* what) {
  EXPECT_LE(o["joint_center_max_error_mm"].toDouble(), 5.0) << what;
  EXPECT_LE(o["tip_rms_error_mm"].toDouble(), 3.0) << what;
}

TEST(CurvedTrajectory, MeetsTheBarFeedingInAndBackingOut) {
  const Experiment e = loadExperiment(test::resourcePath("experiments/curved-trajectory.json"), test::defaultArm());
  ASSERT_TRUE(e.path);
  EXPECT_TRUE(e.path->reverse);
  QTemporaryDir dir;
  const ExperimentResult r = runExperiment(e, test::defaultArm(), sim::simulatedArmFactory, dir.path().toStdString());
  const QJsonObject p = pathOf(r);
  ASSERT_TRUE(p["completed"].toBool()) << "final phase " << p["final_phase"].toString().toStdString();
  // The arm's shape (the simulator's true angles) against the bar, in and out.
  const QJsonObject truth = p["truth"].toObject();
  expectBar(truth, "true shape, whole run");
  // From the sensors (what a hardware run reports): the tip RMS meets the bar too; the joint
  // centres carry the potentiometers' noise through 12 joints (docs/trajectories.md).
  EXPECT_LE(p["feeding_in"].toObject()["tip_rms_error_mm"].toDouble(), 3.0);
  EXPECT_LE(p["reverse_out"].toObject()["tip_rms_error_mm"].toDouble(), 3.0);
  EXPECT_GT(p["feeding_in"].toObject()["cycles"].toDouble(), 4000);
  EXPECT_GT(p["reverse_out"].toObject()["cycles"].toDouble(), 4000);
  // Back at the start.
  EXPECT_LT(p["return_tip_error_mm"].toDouble(), 3.0);
  EXPECT_NEAR(r.rows.back().feed_mm, 0.0, 0.5);
  // Every cable inside ±2 mm all the way.
  for (const auto& c : r.summary["cables"].toArray()) {
    EXPECT_GE(c.toObject()["eps_min_mm"].toDouble(), -2.0) << c.toObject()["cable"].toInt();
    EXPECT_LE(c.toObject()["eps_max_mm"].toDouble(), 2.0) << c.toObject()["cable"].toInt();
  }
  // The six markers visited in order, feeding in.
  const QJsonArray markers = p["markers"].toArray();
  ASSERT_EQ(markers.size(), 6);
  double last_t = 0;
  for (const auto& m : markers) {
    ASSERT_TRUE(m.toObject()["t_s"].isDouble()) << m.toObject()["name"].toString().toStdString();
    EXPECT_GT(m.toObject()["t_s"].toDouble(), last_t);
    last_t = m.toObject()["t_s"].toDouble();
  }
  // The sensor figures are recomputable from telemetry.csv: its tip columns against the path.
  const std::vector<TelemetryRow> rows = readTelemetryCsv(dir.path().toStdString() + "/telemetry.csv", test::defaultArm());
  const planning::Path path(e.path->spec);
  double sum = 0, worst = 0;
  long n = 0;
  const double start = p["started_s"].toDouble();
  for (const TelemetryRow& row : rows) {
    if (row.t_s < start - 1e-9) continue;
    const double s_guess = row.feed_mm / 1000.0;  // the tip's arc length ≈ the feed here
    const double d = path.distanceTo(row.tip_mm / 1000.0, s_guess - 0.15, s_guess + 0.1);
    sum += d * d;
    worst = std::max(worst, d);
    ++n;
  }
  EXPECT_EQ(n, static_cast<long>(p["cycles"].toDouble()));
  EXPECT_NEAR(1000.0 * std::sqrt(sum / n), p["tip_rms_error_mm"].toDouble(), 0.05);
  EXPECT_NEAR(1000.0 * worst, p["tip_max_error_mm"].toDouble(), 0.05);
}

class PathSection : public ::testing::Test {
 protected:
  std::string write(const std::string& path_json) {
    const QString file = m_dir.path() + "/e.json";
    QFile f(file);
    EXPECT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(("{\"name\": \"p\", \"duration_s\": 5, \"path\": " + path_json + "}").c_str());
    return file.toStdString();
  }
  void expectRefused(const std::string& path_json, const std::string& field, const std::string& reason) {
    const std::string file = write(path_json);
    try {
      loadExperiment(file, test::defaultArm());
      ADD_FAILURE() << "accepted: " << path_json;
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    }
  }
  QTemporaryDir m_dir;
};

TEST_F(PathSection, WaypointsStartAtTheTipUnlessTheBaseFrameIsAsked) {
  const double x0 = planning::straightTipX(test::defaultArm());
  const Experiment tip =
      loadExperiment(write(R"({"waypoints_m": [[0, 0, 0], [0.5, 0.1, 0]], "feed_speed_mm_s": 20})"), test::defaultArm());
  EXPECT_NEAR(tip.path->spec.waypoints_m[0].x(), x0, 1e-12);
  EXPECT_NEAR(tip.path->spec.waypoints_m[1].x(), x0 + 0.5, 1e-12);
  const Experiment base = loadExperiment(
      write(R"({"waypoints_m": [[2.5, 0, 0], [3, 0.1, 0]], "origin": "base", "feed_speed_mm_s": 20})"), test::defaultArm());
  EXPECT_EQ(base.path->spec.waypoints_m[0].x(), 2.5);
  const Experiment preset = loadExperiment(write(R"({"preset": "paper-like", "feed_speed_mm_s": 20})"), test::defaultArm());
  EXPECT_EQ(preset.path->spec.markers.size(), 6u);
  EXPECT_EQ(preset.path->preset, "paper-like");
}

TEST_F(PathSection, BadPathSectionsAreRefusedWithTheField) {
  expectRefused(R"({"feed_speed_mm_s": 20})", "path", "exactly one of");
  expectRefused(R"({"preset": "spiral", "feed_speed_mm_s": 20})", "path.preset", "unknown preset");
  expectRefused(R"({"preset": "arc", "origin": "world", "feed_speed_mm_s": 20})", "path.origin", "must be");
  expectRefused(R"({"preset": "arc", "feed_speed_mm_s": 500})", "path.feed_speed_mm_s", "at most");
  expectRefused(R"({"waypoints_m": [[0, 0, 0], [0, 0, 0]], "feed_speed_mm_s": 20})", "path.waypoints_m[1]", "");
  expectRefused(R"({"preset": "arc", "feed_speed_mm_s": 20, "markers": [{"name": "A", "waypoint": 99}]})",
                "path.markers[0]", "");
  expectRefused(R"({"preset": "arc", "feed_speed_mm_s": 20, "speed": 3})", "path.speed", "");
}

TEST_F(PathSection, AnInfeasiblePathFailsTheRunBeforeAnyMotionWithTheArcLength) {
  // Arc of 0.3 m radius: beyond the joints' soft limit.
  const std::string file = write(R"({"waypoints_m": [[0, 0, 0], [0.2, 0.0, 0], [0.35, 0.1, 0], [0.4, 0.3, 0]], "feed_speed_mm_s": 20})");
  const Experiment e = loadExperiment(file, test::defaultArm());
  try {
    runExperiment(e, test::defaultArm(), sim::simulatedArmFactory, "");
    FAIL() << "ran";
  } catch (const io::InputError& err) {
    EXPECT_EQ(err.field(), "path");
    EXPECT_NE(err.reason().find("s = "), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace cdhm::experiment
