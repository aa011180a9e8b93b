// The sweep file's plan (core/experiment/sweep.h): the Latin hypercube, the normal quantile, dotted
// fields, the grid times the samples, and results.csv (sweep_results.h). The runs themselves, the
// engine and resuming: tests/cli/sweep_test.cpp; bad sweep files: tests/cli/bad_input_test.cpp.

#include <gtest/gtest.h>

#include <QDir>
#include <QFileInfo>
#include <QFile>
#include <QJsonDocument>
#include <QTemporaryDir>
#include <algorithm>
#include <cmath>
#include <set>

#include "core/experiment/sweep.h"
#include "core/experiment/sweep_results.h"
#include "core/io/json_reader.h"
#include "tests/support/test_arm.h"

namespace cdhm::experiment {
namespace {

TEST(LatinHypercube, EveryDimensionHasOneDrawInEachStratumAndTheSeedFixesThem) {
  const int n = 50, dims = 4;
  const auto draws = latinHypercube(n, dims, 7);
  ASSERT_EQ(draws.size(), static_cast<std::size_t>(n));
  for (int d = 0; d < dims; ++d) {
    std::set<int> strata;
    for (const auto& run : draws) {
      ASSERT_GT(run[d], 0.0);
      ASSERT_LT(run[d], 1.0);
      strata.insert(static_cast<int>(std::floor(run[d] * n)));
    }
    EXPECT_EQ(strata.size(), static_cast<std::size_t>(n)) << "dimension " << d;
  }
  EXPECT_EQ(latinHypercube(n, dims, 7), draws);
  EXPECT_NE(latinHypercube(n, dims, 8), draws);
  // The dimensions are shuffled independently: not the same order twice.
  int same = 0;
  for (const auto& run : draws) same += std::floor(run[0] * n) == std::floor(run[1] * n);
  EXPECT_LT(same, n / 5);
}

TEST(NormalQuantile, MatchesTheTabulatedValues) {
  EXPECT_NEAR(normalQuantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(normalQuantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(normalQuantile(0.001), -3.090232306167813, 1e-13);
  EXPECT_NEAR(normalQuantile(0.8413447460685429), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(normalQuantile(0.0)));
  EXPECT_TRUE(std::isnan(normalQuantile(1.0)));
}

TEST(SetDottedField, MakesObjectsOnTheWayIndexesListsAndSaysWhyItCannot) {
  QJsonObject o = QJsonDocument::fromJson(R"({"a": {"b": 1}, "list": [{"x": 1}, {"x": 2}], "v": 3})").object();
  std::string error;
  ASSERT_TRUE(setDottedField(o, "a.b", 2, error)) << error;
  ASSERT_TRUE(setDottedField(o, "c.d.e", "t", error)) << error;
  ASSERT_TRUE(setDottedField(o, "list.1.x", 5, error)) << error;
  EXPECT_EQ(o["a"].toObject()["b"].toInt(), 2);
  EXPECT_EQ(o["c"].toObject()["d"].toObject()["e"].toString(), "t");
  EXPECT_EQ(o["list"].toArray()[1].toObject()["x"].toInt(), 5);
  EXPECT_EQ(o["list"].toArray()[0].toObject()["x"].toInt(), 1);
  EXPECT_FALSE(setDottedField(o, "list.2.x", 1, error));
  EXPECT_EQ(error, "list is a list of 2: \"2\" is not an index into it");
  EXPECT_FALSE(setDottedField(o, "v.w", 1, error));
  EXPECT_EQ(error, "v is a value, not an object or a list");
  EXPECT_FALSE(setDottedField(o, "a..b", 1, error));
  EXPECT_FALSE(setDottedField(o, "targets.0.x", 1, error));
  EXPECT_EQ(error, "targets does not exist: \"0\" indexes a list");
}

// A sweep file in a temporary directory beside a two-target experiment.
struct SweepDir {
  QTemporaryDir dir;
  std::string write(const QByteArray& sweep) {
    QFile e(dir.path() + "/e.json");
    EXPECT_TRUE(e.open(QIODevice::WriteOnly));
    e.write(R"({"name": "e", "duration_s": 1, "targets": [{"t_s": 0.2, "joint": 1, "alpha_deg": 5}, {"t_s": 0.5, "joint": 2, "beta_deg": 3}]})");
    e.close();
    QFile s(dir.path() + "/s.json");
    EXPECT_TRUE(s.open(QIODevice::WriteOnly));
    s.write(sweep);
    return (dir.path() + "/s.json").toStdString();
  }
};

TEST(SweepPlan, TheGridTimesTheSamplesTheFirstFieldSlowestTheSameDrawsAtEveryPoint) {
  SweepDir d;
  const Sweep s = loadSweep(d.write(R"({"format": "cdhm-sweep", "version": 1, "name": "t", "experiment": "e.json",
      "grid": {"controller.k_theta_per_s": [2, 3], "targets.1.beta_deg": [1, 2, 3]},
      "sample": {"runs": 4, "seed": 3, "vary": {"arm.links.joint_friction_N_m": {"log_uniform": [0.001, 0.004]},
                                               "sim.seed": {"integers": [1, 4]},
                                               "arm.cables.ea_N": {"normal": [45000, 2000]}}}})"));
  EXPECT_EQ(s.runs(), 2 * 3 * 4);
  EXPECT_EQ(s.fields(), (QStringList{"controller.k_theta_per_s", "targets.1.beta_deg", "arm.cables.ea_N",
                                     "arm.links.joint_friction_N_m", "sim.seed"}));
  EXPECT_NE(s.arm_path.find("arms/sjtu-cdhm12.json"), std::string::npos) << s.arm_path;  // the default arm
  std::set<int> seeds;
  for (int r = 0; r < s.runs(); ++r) {
    const auto& v = s.values[static_cast<std::size_t>(r)];
    EXPECT_EQ(v[0].toDouble(), r < 12 ? 2 : 3) << r;
    EXPECT_EQ(v[1].toDouble(), 1 + (r / 4) % 3) << r;
    for (int f = 2; f < 5; ++f) EXPECT_EQ(v[f], s.values[static_cast<std::size_t>(r % 4)][f]) << r;
    EXPECT_GE(v[3].toDouble(), 0.001);
    EXPECT_LE(v[3].toDouble(), 0.004);
    seeds.insert(v[4].toInt());
  }
  EXPECT_EQ(seeds, (std::set<int>{1, 2, 3, 4}));  // 4 draws of 4 integers: one each
  // The log-uniform draws: one in each quarter of the log range.
  std::set<int> quarters;
  for (int r = 0; r < 4; ++r)
    quarters.insert(static_cast<int>(std::log(s.values[static_cast<std::size_t>(r)][3].toDouble() / 0.001) / std::log(4.0) * 4));
  EXPECT_EQ(quarters.size(), 4u);

  // A run's files: the base with its fields set; the others untouched.
  const QJsonObject e = QJsonDocument::fromJson(s.experimentBytes(17)).object();
  EXPECT_EQ(e["controller"].toObject()["k_theta_per_s"].toDouble(), 3);
  EXPECT_EQ(e["targets"].toArray()[1].toObject()["beta_deg"].toDouble(), 2);
  EXPECT_EQ(e["targets"].toArray()[0].toObject()["alpha_deg"].toDouble(), 5);
  EXPECT_EQ(e["sim"].toObject()["seed"].toInt(), s.values[1][4].toInt());
  const QJsonObject a = QJsonDocument::fromJson(s.armBytes(17)).object();
  EXPECT_EQ(a["cables"].toObject()["ea_N"].toDouble(), s.values[1][2].toDouble());
  EXPECT_EQ(a["cables"].toObject()["pretension_N"].toDouble(), test::defaultArm().cable.pretension_N);
  EXPECT_NO_THROW(checkRuns(s));
  EXPECT_NE(s.describe(17).find("controller.k_theta_per_s = 3, targets.1.beta_deg = 2, arm.cables.ea_N = "), std::string::npos)
      << s.describe(17);
}

// The grid may vary the experiment itself (a list of files): each run starts from its file, the
// other fields set in it; the files are refused beside a top-level experiment.
TEST(SweepPlan, TheGridMayVaryTheExperimentFile) {
  SweepDir d;
  const std::string path = d.write(R"({"format": "cdhm-sweep", "version": 1, "name": "t",
      "grid": {"experiment": ["e.json", "f.json"], "controller.type": ["puller-follower", "angle-only"]}})");
  QFile f(d.dir.path() + "/f.json");
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(R"({"name": "f", "duration_s": 2, "targets": [{"t_s": 0.5, "joint": 3, "alpha_deg": 4}]})");
  f.close();
  const Sweep s = loadSweep(path);
  ASSERT_EQ(s.runs(), 4);
  EXPECT_EQ(s.fields(), (QStringList{"controller.type", "experiment"}));
  for (int r = 0; r < 4; ++r) {
    const QJsonObject e = QJsonDocument::fromJson(s.experimentBytes(r)).object();
    const bool second = r % 2 == 1;  // the last field changes fastest
    EXPECT_EQ(e["name"].toString(), second ? "f" : "e") << r;
    EXPECT_EQ(QFileInfo(QString::fromStdString(s.experimentPath(r))).fileName(), second ? "f.json" : "e.json");
    EXPECT_EQ(e["controller"].toObject()["type"].toString(), r < 2 ? "puller-follower" : "angle-only");
    EXPECT_FALSE(e.contains("experiment"));
  }
  EXPECT_NO_THROW(checkRuns(s));
  try {
    loadSweep(d.write(R"({"format": "cdhm-sweep", "version": 1, "name": "t", "experiment": "e.json",
        "grid": {"experiment": ["e.json"]}})"));
    ADD_FAILURE() << "an experiment beside the grid's list was accepted";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.field(), "experiment");
  }
}

TEST(SweepResults, TheCsvHasTheValuesTheFiguresAndTheBarsQuotedWhereTextMustBe) {
  SweepDir d;
  const Sweep s = loadSweep(d.write(R"({"format": "cdhm-sweep", "version": 1, "name": "t", "experiment": "e.json",
      "grid": {"controller.type": ["puller-follower", "angle-only"]}, "bars": {"tension_min_N": 8}})"));
  QJsonObject good{{"ok", true}, {"fault", ""}, {"eps_worst_mm", 1.25}, {"tension_min_N", 9.5}, {"settling_max_s", 0.75},
                   {"unsettled_steps", 0}, {"path_tip_rms_mm", QJsonValue()}, {"path_joint_center_max_mm", QJsonValue()},
                   {"observer_held_s", QJsonValue()}};
  const std::string csv = resultsCsv(s, {runRecord(s, 1, faultFigures("the arm faulted: cable 3 \"slack\", then 2")), runRecord(s, 0, good)});
  EXPECT_EQ(csv,
            "run,controller.type,ok,fault,eps_worst_mm,tension_min_N,settling_max_s,unsettled_steps,path_tip_rms_mm,"
            "path_joint_center_max_mm,observer_held_s,eps_bar,tension_bar,settling_bar,path_bar,bars\n"
            "0,puller-follower,1,,1.25,9.5,0.75,0,,,,1,1,1,,1\n"
            "1,angle-only,0,\"the arm faulted: cable 3 \"\"slack\"\", then 2\",,,,,,,,,,,,0\n");
  good["tension_min_N"] = 7.5;
  EXPECT_NE(resultsCsv(s, {runRecord(s, 0, good)}).find(",1,0,1,,0\n"), std::string::npos);
  // A path: its bar is the joint centres' and the tip's together.
  good["tension_min_N"] = 9.5;
  good["path_tip_rms_mm"] = 2.5;
  good["path_joint_center_max_mm"] = 4.0;
  EXPECT_NE(resultsCsv(s, {runRecord(s, 0, good)}).find(",1,1,1,1,1\n"), std::string::npos);
  good["path_joint_center_max_mm"] = 6.5;
  EXPECT_NE(resultsCsv(s, {runRecord(s, 0, good)}).find(",1,1,1,0,0\n"), std::string::npos);
}

}  // namespace
}  // namespace cdhm::experiment
