// Loading experiment files: the contract of experiments.md and every refusal with its field.

#include "core/experiment/experiment.h"

#include <gtest/gtest.h>

#include <QFile>
#include <QTemporaryDir>
#include <numbers>

#include "core/io/json_reader.h"
#include "tests/support/test_arm.h"

namespace cdhm::experiment {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class ExperimentFile : public ::testing::Test {
 protected:
  std::string write(const char* text) {
    const QString p = m_dir.path() + "/e.json";
    QFile f(p);
    EXPECT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write(text);
    return p.toStdString();
  }
  void expectRefused(const char* text, const std::string& field, const std::string& reason) {
    const std::string path = write(text);
    try {
      loadExperiment(path, test::defaultArm());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    }
  }
  QTemporaryDir m_dir;
};

TEST_F(ExperimentFile, ShippedExperimentsLoad) {
  for (const char* name : {"single-joint-alpha-step", "single-joint-beta-step", "single-joint-trajectory",
                           "angle-only-slackness", "six-joint-sequence", "curved-trajectory"}) {
    EXPECT_NO_THROW(loadExperiment(test::resourcePath(std::string("experiments/") + name + ".json"), test::defaultArm()))
        << name;
  }
  const Experiment e = loadExperiment(test::resourcePath("experiments/angle-only-slackness.json"), test::defaultArm());
  EXPECT_EQ(e.controller.type, model::ControllerType::kAngleOnly);
  EXPECT_EQ(e.movedJoints(), (std::vector<int>{1, 2, 3, 4, 5, 6}));
}

TEST_F(ExperimentFile, DesiredAnglesFollowTargetsAndWaveforms) {
  const Experiment e = loadExperiment(write(R"({"name": "x", "duration_s": 10,
      "targets": [{"t_s": 1, "joint": 2, "alpha_deg": 5}, {"t_s": 2, "joint": 2, "beta_deg": -3}],
      "waveforms": [{"joint": 1, "axis": "beta", "shape": "sine", "amplitude_deg": 4, "period_s": 2, "start_s": 3, "cycles": 1}]})"),
                                      test::defaultArm());
  Eigen::VectorXd d(24);
  e.desiredAt(0.5, d);
  EXPECT_EQ(d.cwiseAbs().maxCoeff(), 0.0);
  e.desiredAt(1.5, d);
  EXPECT_NEAR(d[2], 5 * kDeg, 1e-15);
  EXPECT_EQ(d[3], 0.0);
  e.desiredAt(2.5, d);
  EXPECT_NEAR(d[2], 5 * kDeg, 1e-15);  // a joint not named keeps its target
  EXPECT_NEAR(d[3], -3 * kDeg, 1e-15);
  e.desiredAt(3.5, d);
  EXPECT_NEAR(d[1], 4 * kDeg, 1e-12);  // a quarter period into the sine
  e.desiredAt(6.0, d);
  EXPECT_EQ(d[1], 0.0);  // after its last cycle
}

// The in-memory entry (what the fuzz target calls) is the file loader without the file.
TEST_F(ExperimentFile, LoadsFromBytesAsFromTheFile) {
  const char* text = R"({"name": "x", "duration_s": 10,
      "targets": [{"t_s": 1, "joint": 2, "alpha_deg": 5}],
      "waveforms": [{"joint": 1, "axis": "beta", "shape": "sine", "amplitude_deg": 4, "period_s": 2}]})";
  const Experiment from_file = loadExperiment(write(text), test::defaultArm());
  const Experiment from_bytes = loadExperimentFromBytes("mem.json", text, test::defaultArm());
  EXPECT_EQ(from_bytes.source, "mem.json");
  EXPECT_EQ(from_bytes.name, from_file.name);
  EXPECT_EQ(from_bytes.movedJoints(), from_file.movedJoints());
  Eigen::VectorXd a(24), b(24);
  from_file.desiredAt(1.5, a);
  from_bytes.desiredAt(1.5, b);
  EXPECT_EQ(a, b);
  try {
    loadExperimentFromBytes("mem.json", R"({"name": "x", "duration_s": -1})", test::defaultArm());
    FAIL() << "accepted a negative duration";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "mem.json");
    EXPECT_EQ(e.field(), "duration_s");
  }
}

// Regression (fuzz_experiment's soft-limit property): a negative amplitude, or two waveforms on one
// axis at the same time, passed the check of one signed amplitude at a time and asked for 40 deg
// of the 28 deg soft limit. Waveforms one after the other on the same axis are still fine.
TEST_F(ExperimentFile, OverlappingOrNegativeWaveformsBeyondTheSoftLimitAreRefused) {
  expectRefused(R"({"name": "x", "duration_s": 10, "waveforms": [
      {"joint": 1, "axis": "alpha", "shape": "sine", "amplitude_deg": 20, "period_s": 2},
      {"joint": 1, "axis": "alpha", "shape": "sine", "amplitude_deg": 20, "period_s": 2}]})",
                "waveforms", "joint 1 alpha: target plus amplitude exceeds the soft limit (40");
  expectRefused(R"({"name": "x", "duration_s": 10, "targets": [{"t_s": 0, "joint": 1, "alpha_deg": 20}],
      "waveforms": [{"joint": 1, "axis": "alpha", "shape": "sine", "amplitude_deg": -20, "period_s": 2}]})",
                "waveforms", "joint 1 alpha: target plus amplitude exceeds the soft limit (40");
  const Experiment one_after_the_other = loadExperiment(write(R"({"name": "x", "duration_s": 10, "waveforms": [
      {"joint": 1, "axis": "alpha", "shape": "sine", "amplitude_deg": 20, "period_s": 2},
      {"joint": 1, "axis": "alpha", "shape": "triangle", "amplitude_deg": 20, "period_s": 2, "start_s": 3},
      {"joint": 1, "axis": "beta", "shape": "sine", "amplitude_deg": 20, "period_s": 2}]})"),
                                                        test::defaultArm());
  Eigen::VectorXd d(24);
  for (double t = 0; t <= 10; t += 0.01) {
    one_after_the_other.desiredAt(t, d);
    ASSERT_LE(d.cwiseAbs().maxCoeff(), 28 * kDeg + 1e-12) << t;
  }
}

TEST_F(ExperimentFile, RefusesBadFiles) {
  expectRefused(R"({"name": "x", "duration_s": 5, "targets": [{"t_s": 1, "joint": 13, "alpha_deg": 5}]})",
                "targets[0].joint", "unknown joint 13");
  expectRefused(R"({"name": "x", "duration_s": 5, "targets": [{"t_s": 1, "joint": 1, "alpha_deg": 35}]})",
                "targets[0].alpha_deg", "beyond the soft limit");
  expectRefused(R"({"name": "x", "duration_s": -5})", "duration_s", "must be > 0");
  expectRefused(R"({"name": "x", "duration_s": 5, "controller": {"type": "pid"}})", "controller.type",
                "unknown controller \"pid\"");
  expectRefused(R"({"name": "x", "duration_s": 5, "controller": {"rate_hz": 0}})", "controller.rate_hz", "must be in");
  expectRefused(R"({"name": "x", "duration_s": 5,)", "", "malformed JSON");
  expectRefused(R"({"name": "x", "duration_s": 5, "tragets": []})", "tragets", "not a known field");
  expectRefused(R"({"name": "x", "duration_s": 5, "targets": [{"t_s": 1, "joint": 1}]})", "targets[0]",
                "needs alpha_deg or beta_deg");
  expectRefused(R"({"name": "x", "duration_s": 5, "targets": [{"t_s": 2, "joint": 1, "alpha_deg": 1}, {"t_s": 1, "joint": 1, "alpha_deg": 2}]})",
                "targets[1].t_s", "time order");
  expectRefused(R"({"name": "x", "duration_s": 5, "waveforms": [{"joint": 1, "axis": "alpha", "shape": "square", "amplitude_deg": 4, "period_s": 2}]})",
                "waveforms[0].shape", "unknown shape");
  expectRefused(R"({"name": "x", "duration_s": 5, "targets": [{"t_s": 0, "joint": 1, "alpha_deg": 20}],
                    "waveforms": [{"joint": 1, "axis": "alpha", "shape": "sine", "amplitude_deg": 10, "period_s": 2}]})",
                "waveforms", "exceeds the soft limit");
  expectRefused(R"({"name": "x", "duration_s": 5, "path": {"waypoints_m": [[0, 0, 0]], "feed_speed_mm_s": 20}})",
                "path.waypoints_m", "at least 2");
}

}  // namespace
}  // namespace cdhm::experiment
