// Runs with an environment (issue 16): the shipped pipe-elbow run threads the elbow with clearance
// above the margin all the way, and its clearance agrees with an independent computation over the
// whole run; the virtual fixture stops a joint step at the margin of the cluttered cell's post,
// and without it the simulated arm hits the post (contacts, a deflected joint); a planted path
// through a solid is refused before motion naming the part and the solid, and forced with the
// fixture off it shows contacts and deflection.

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QTemporaryDir>

#include "core/env/clearance.h"
#include "core/env/environment_file.h"
#include "core/io/json_reader.h"
#include "core/model/kinematics.h"
#include "core/experiment/experiment.h"
#include "core/experiment/experiment_runner.h"
#include "core/sim/simulated_arm_factory.h"
#include "tests/core/env/independent_distance.h"
#include "tests/support/test_arm.h"

namespace cdhm::experiment {
using namespace runtime;
using namespace record;
namespace {

const model::ArmModel& arm() { return test::defaultArm(); }

Experiment shipped(const char* name) { return loadExperiment(test::resourcePath(std::string("experiments/") + name + ".json"), arm()); }

TEST(EnvironmentRun, ThePipeElbowIsThreadedWithClearanceAboveTheMarginAllTheWay) {
  const Experiment e = shipped("pipe-elbow");
  ASSERT_TRUE(e.environment);
  QTemporaryDir dir;
  const ExperimentResult r = runExperiment(e, arm(), sim::simulatedArmFactory, dir.path().toStdString());
  const QJsonObject c = r.summary["clearance"].toObject();
  const QJsonObject path = r.summary["path"].toObject();
  EXPECT_TRUE(path["completed"].toBool());
  EXPECT_GE(c["min_m"].toDouble(), e.environment->margin_m) << "closest: " << c["link"].toString().toStdString()
                                                            << " to " << c["solid"].toString().toStdString();
  EXPECT_EQ(c["contacts"].toDouble(), 0.0);
  EXPECT_EQ(c["fixture_stops"].toDouble(), 0.0);
  EXPECT_LT(path["truth"].toObject()["joint_center_max_error_mm"].toDouble(), 5.0);
  // telemetry.csv's clearance column: its least value is the summary's.
  QFile csv(dir.filePath("telemetry.csv"));
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  const QList<QByteArray> header = csv.readLine().trimmed().split(',');
  const qsizetype col = header.indexOf("clearance_mm");
  ASSERT_GE(col, 0);
  EXPECT_EQ(header[col + 1], "clearance_link");
  EXPECT_EQ(header[col + 2], "clearance_solid");
  double least = 1e9;
  while (!csv.atEnd()) least = std::min(least, csv.readLine().split(',')[col].toDouble());
  EXPECT_NEAR(least, c["min_m"].toDouble() * 1e3, 1e-3);

  // The whole run again, every 5th cycle: FCL and hollow_distance.h against points sampled every
  // 0.2 mm on the capsules against the solids' own formulas.
  env::Clearance clearance(*e.environment, arm());
  model::ArmPose pose;
  env::ArmBody body;
  env::ClearanceResult out;
  Eigen::VectorXd q(arm().angles());
  double worst = 0;
  int compared = 0;
  for (std::size_t k = 0; k < r.rows.size(); k += 5) {
    q = r.rows[k].angle_deg * (M_PI / 180);
    clearance.compute(q, r.rows[k].feed_mm * 1e-3, pose, body, out);
    double ref = 1e9;
    for (int p = 0; p < body.parts; ++p)
      for (const env::Solid& s : e.environment->solids) ref = std::min(ref, env::test::capsuleToSolid(body.capsule[p], s));
    worst = std::max(worst, std::abs(out.distance_m - ref));
    ++compared;
  }
  EXPECT_LT(worst, 5e-4);
  std::printf("[ pipe-elbow ] least clearance %.1f mm (%s, %s); %d cycles compared, largest difference %.3f mm\n",
              c["min_m"].toDouble() * 1e3, qPrintable(c["link"].toString()), qPrintable(c["solid"].toString()), compared,
              worst * 1e3);
}

TEST(EnvironmentRun, TheFixtureStopsAJointStepAtThePostsMarginAndWithoutItTheArmHitsThePost) {
  Experiment e = shipped("cell-fixture");
  const ExperimentResult on = runExperiment(e, arm(), sim::simulatedArmFactory, "");
  const QJsonObject c = on.summary["clearance"].toObject();
  EXPECT_EQ(c["fixture_stops"].toDouble(), 1.0);
  const QString reason = c["stops"].toArray()[0].toObject()["reason"].toString();
  EXPECT_TRUE(reason.startsWith("link 9 would come within")) << reason.toStdString();
  EXPECT_TRUE(reason.contains("of left post")) << reason.toStdString();
  EXPECT_GE(c["min_m"].toDouble(), e.environment->margin_m);  // measured, with the tracking allowance
  EXPECT_LT(c["min_m"].toDouble(), e.environment->margin_m + 0.006);  // and it did go as near as that
  EXPECT_EQ(c["contacts"].toDouble(), 0.0);
  EXPECT_GT(c["fixture_slowed_cycles"].toDouble(), 0.0);
  EXPECT_LT(on.rows.back().angle_deg[0], 6.0);  // joint 1 stopped near 4.9°, short of its 10°
  // The joints told to stay straight stayed so (within the controller's dead zone and noise).
  auto mostBent = [](const std::vector<TelemetryRow>& rows) {
    double most = 0;
    for (const TelemetryRow& row : rows) most = std::max(most, row.angle_deg.tail(row.angle_deg.size() - 2).cwiseAbs().maxCoeff());
    return most;
  };
  EXPECT_LT(mostBent(on.rows), 0.5);

  e.fixture = false;
  const ExperimentResult off = runExperiment(e, arm(), sim::simulatedArmFactory, "");
  const QJsonObject d = off.summary["clearance"].toObject();
  EXPECT_GT(d["contacts"].toDouble(), 10.0);
  EXPECT_GT(d["max_contact_force_N"].toDouble(), 1.0);
  EXPECT_LT(d["min_m"].toDouble(), 0.0);  // into the post: its contact's depth
  EXPECT_EQ(d["solid"].toString(), "left post");
  // Deflected: the post bends the joints told to stay straight (the sensors see it).
  EXPECT_GT(mostBent(off.rows), 5.0);
}

// A straight path from the tip into a post 0.4 m ahead of it.
std::string plantedExperiment(const QTemporaryDir& dir, bool fixture) {
  QFile env(dir.filePath("post.json"));
  EXPECT_TRUE(env.open(QIODevice::WriteOnly));
  env.write(R"({"format": "cdhm-environment", "version": 1, "name": "post-ahead", "solids": [
    {"name": "post", "cylinder": {"from_m": [2.4, 0, -0.3], "to_m": [2.4, 0, 0.3], "radius_m": 0.05}}]})");
  env.close();
  QFile ex(dir.filePath("e.json"));
  EXPECT_TRUE(ex.open(QIODevice::WriteOnly));
  ex.write(QByteArray(R"({"name": "into-the-post", "duration_s": 22, "environment": "post.json", "fixture": )") +
           (fixture ? "true" : "false") +
           R"(, "path": {"waypoints_m": [[0, 0, 0], [0.25, 0, 0], [0.5, 0, 0]], "origin": "tip", "feed_speed_mm_s": 40}})");
  ex.close();
  return dir.filePath("e.json").toStdString();
}

TEST(EnvironmentRun, APathThroughASolidIsRefusedBeforeMotionNamingWhereThePartAndTheSolid) {
  QTemporaryDir dir;
  const Experiment e = loadExperiment(plantedExperiment(dir, true), arm());
  const QString out = dir.filePath("out");
  try {
    runExperiment(e, arm(), sim::simulatedArmFactory, out.toStdString());
    FAIL() << "a path into the post was run";
  } catch (const io::InputError& err) {
    EXPECT_EQ(err.field(), "path");
    EXPECT_NE(err.reason().find("link 12 comes within"), std::string::npos) << err.what();
    EXPECT_NE(err.reason().find("of post"), std::string::npos) << err.what();
    EXPECT_NE(err.reason().find("s = 0.2"), std::string::npos) << err.what();  // the tip 0.2x m along
  }
  EXPECT_FALSE(QDir(out).exists());  // nothing written
}

TEST(EnvironmentRun, APathForcedThroughASolidWithTheFixtureOffShowsContactsAndDeflection) {
  QTemporaryDir dir;
  const Experiment e = loadExperiment(plantedExperiment(dir, false), arm());
  const ExperimentResult r = runExperiment(e, arm(), sim::simulatedArmFactory, "");
  const QJsonObject c = r.summary["clearance"].toObject();
  EXPECT_GT(c["contacts"].toDouble(), 10.0);
  EXPECT_GT(c["max_contact_force_N"].toDouble(), 1.0);
  EXPECT_EQ(c["solid"].toString(), "post");
  // The post stops the tip: the true body leaves the path by far more than tip following does.
  EXPECT_GT(r.summary["path"].toObject()["truth"].toObject()["tip_max_error_mm"].toDouble(), 20.0);
}

}  // namespace
}  // namespace cdhm::experiment
