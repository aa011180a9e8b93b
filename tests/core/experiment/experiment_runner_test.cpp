// The lockstep runner: telemetry.csv and summary.json agree, Eq. (9) holds row by row, and a
// seed reproduces a run bit for bit.

#include "core/experiment/experiment_runner.h"
#include "core/sim/simulated_arm_factory.h"
#include "core/experiment/summary.h"

#include <gtest/gtest.h>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QTemporaryDir>
#include <numbers>

#include "core/io/json_reader.h"
#include "core/model/kinematics.h"
#include "tests/support/test_arm.h"

namespace cdhm::experiment {
using namespace runtime;
using namespace record;
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Experiment shortStep() {
  Experiment e;
  e.name = "short";
  e.duration_s = 2.0;
  e.controller = test::defaultArm().controller;
  e.sim = test::defaultArm().sim;
  e.targets.push_back({0.5, 1, 2 * kDeg, std::nullopt});
  return e;
}

QJsonObject readJson(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly));
  return QJsonDocument::fromJson(f.readAll()).object();
}

TEST(ExperimentRunner, SummaryIsRecomputableFromTheCsvAndEpsIsEquation9) {
  const auto& arm = test::defaultArm();
  QTemporaryDir dir;
  const Experiment e = shortStep();
  runExperiment(e, arm, sim::simulatedArmFactory, dir.path().toStdString());
  const QJsonObject summary = readJson(dir.path() + "/summary.json");
  const auto rows = readTelemetryCsv((dir.path() + "/telemetry.csv").toStdString(), arm);
  ASSERT_EQ(static_cast<double>(rows.size()), summary["loop"].toObject()["cycles"].toDouble());
  // Recompute the figures from the CSV alone.
  const QJsonObject again = summarizeTelemetry(e, arm, rows);
  const QJsonArray cables = summary["cables"].toArray(), cables2 = again["cables"].toArray();
  ASSERT_EQ(cables.size(), 36);
  for (int j = 0; j < 36; ++j) {
    const QJsonObject a = cables[j].toObject(), b = cables2[j].toObject();
    for (const char* key : {"eps_min_mm", "eps_max_mm", "eps_final_mm"}) EXPECT_NEAR(a[key].toDouble(), b[key].toDouble(), 1e-6);
    EXPECT_EQ(a["role_switches"].toInt(), b["role_switches"].toInt());
  }
  const QJsonObject j1 = summary["joints"].toArray()[0].toObject(), j1b = again["joints"].toArray()[0].toObject();
  for (const char* key : {"final_alpha_deg", "overshoot_deg", "steady_error_deg", "rms_error_deg"})
    EXPECT_NEAR(j1[key].toDouble(), j1b[key].toDouble(), 1e-6) << key;
  EXPECT_EQ(j1["settling_time_s"].isNull(), j1b["settling_time_s"].isNull());
  if (!j1["settling_time_s"].isNull()) {
    EXPECT_NEAR(j1["settling_time_s"].toDouble(), j1b["settling_time_s"].toDouble(), 1e-9);
  }
  // ε_j = l_jm − (L_j(θ_0) − L_j(θ)) from each row's motor_mm and angles.
  Eigen::VectorXd theta0(arm.angles()), theta(arm.angles()), L0(arm.cables()), L(arm.cables());
  const QJsonArray t0 = summary["initial_status"].toObject()["angles_deg"].toArray();
  for (int k = 0; k < arm.angles(); ++k) theta0[k] = t0[k].toDouble() * kDeg;
  model::cablePathLengths(arm, theta0, L0);
  for (size_t r = 0; r < rows.size(); r += 17) {
    theta = rows[r].angle_deg * kDeg;
    model::cablePathLengths(arm, theta, L);
    for (int j = 0; j < arm.cables(); ++j)
      EXPECT_NEAR(rows[r].eps_mm[j], rows[r].motor_mm[j] - 1000.0 * (L0[j] - L[j]), 1e-6) << "row " << r << " cable " << j + 1;
  }
}

TEST(ExperimentRunner, SameSeedSameTelemetry) {
  const auto& arm = test::defaultArm();
  Experiment e = shortStep();
  e.duration_s = 1.0;
  const auto a = runExperiment(e, arm, sim::simulatedArmFactory, ""), b = runExperiment(e, arm, sim::simulatedArmFactory, "");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (size_t r = 0; r < a.rows.size(); ++r) {
    ASSERT_EQ(telemetryLine(a.rows[r], true), telemetryLine(b.rows[r], true)) << "row " << r;
  }
}

TEST(ExperimentRunner, UnwritableOutputIsAnError) {
  EXPECT_THROW(runExperiment(shortStep(), test::defaultArm(), sim::simulatedArmFactory, "/proc/no-such-dir/out"), std::runtime_error);
}

TEST(ExperimentRunner, RealTimeFiguresArePercentilesOfTheSamplesOrNullsWithoutAny) {
  std::vector<double> v;
  for (int k = 100; k >= 1; --k) v.push_back(k * 1e-3);  // 1 … 100 ms, in reverse
  const QJsonObject p = percentiles(v, 1000.0);
  EXPECT_DOUBLE_EQ(p["p50"].toDouble(), 50.0);
  EXPECT_DOUBLE_EQ(p["p99"].toDouble(), 99.0);
  EXPECT_DOUBLE_EQ(p["max"].toDouble(), 100.0);
  const QJsonObject none = percentiles({});
  EXPECT_TRUE(none["p50"].isNull() && none["p99"].isNull() && none["max"].isNull());
}

}  // namespace
}  // namespace cdhm::experiment
