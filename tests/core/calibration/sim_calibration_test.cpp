// Calibration on the simulated arm with known per-sensor gain and offset errors: the simulator's
// true mappings are the arm file's perturbed by 2 % of gain and 30 counts of offset (σ, seed 3),
// the controller sees the arm through the arm file's, and the fit of the collected pairs must find
// the true ones.

#include "core/calibration/sim_collection.h"
#include "core/sim/simulated_arm_factory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "tests/support/test_arm.h"

namespace cdhm::calibration {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

model::ArmModel armWithSensorErrors() {
  model::ArmModel arm = test::defaultArm();
  arm.sim.seed = 3;
  arm.sim.sensor_gain_spread = 0.02;
  arm.sim.sensor_offset_spread_counts = 30;
  return arm;
}

// Angle error of a mapping against the true one at `angle_deg`: what the sensor reads there.
double mappingErrorDeg(const model::SensorCalibration& used, const model::SensorCalibration& truth,
                       double angle_deg) {
  const double counts = truth.offset_counts + truth.gain_counts_per_deg * angle_deg;
  return model::countsToAngleRad(used, counts) * kRadToDeg - angle_deg;
}

// ctest runs every test in a process of its own, so the checks that need the full collection
// (≈ 390 s simulated) are one test, each check a function of its own.
void expectTheSensorErrorsAreReal(const SimCollection& c);
void expectTheFitRecoversTheTrueMappingsWithinTheNoise(const SimCollection& c);
void expectCalibratedAnglesAgreeWithTheTruthOverTheRange(const SimCollection& c);

TEST(SimCalibration, RecoversKnownSensorErrorsAndCalibratedAnglesAgreeWithTheTruthWithin005Deg) {
  const auto t0 = std::chrono::steady_clock::now();
  const SimCollection c = collectOnSimulatedArm(armWithSensorErrors(), sim::simulatedArmFactory());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("collection: %d poses, %.1f s simulated in %.1f s\n", c.poses, c.sim_time_s, wall);
  {
    SCOPED_TRACE("the sensor errors are real");
    expectTheSensorErrorsAreReal(c);
  }
  {
    SCOPED_TRACE("the fit recovers the true mappings");
    expectTheFitRecoversTheTrueMappingsWithinTheNoise(c);
  }
  {
    SCOPED_TRACE("calibrated angles agree with the truth");
    expectCalibratedAnglesAgreeWithTheTruthOverTheRange(c);
  }
}

void expectTheSensorErrorsAreReal(const SimCollection& c) {
  // Without calibration the arm file's mappings misread the true angles by up to ≈ 1.5°.
  const model::ArmModel& arm = test::defaultArm();
  double worst = 0;
  for (int s = 0; s < arm.angles(); ++s)
    for (double a : {-20.0, 0.0, 20.0})
      worst =
          std::max(worst, std::abs(mappingErrorDeg(arm.sensors.calibration[static_cast<size_t>(s)],
                                                   c.truth[static_cast<size_t>(s)], a)));
  std::printf("largest angle error through the arm file's mappings over ±20°: %.3f°\n", worst);
  EXPECT_GT(worst, 0.5);
}

void expectTheFitRecoversTheTrueMappingsWithinTheNoise(const SimCollection& c) {
  ASSERT_EQ(c.points.size(), 24u);
  EXPECT_EQ(c.poses, 24 * 9);
  const ArmCalibration cal = fitArm(c.points);
  double worst_z = 0, worst_rms = 0;
  for (const SensorFit& f : cal.fits) {
    const model::SensorCalibration& t = c.truth[static_cast<size_t>(f.sensor)];
    ASSERT_TRUE(f.usable()) << io::sensorName(f.sensor) << ": " << f.refusal;
    // Every pose of the sweep contributed, over the whole ±20°.
    EXPECT_GE(f.points_used, 9 * 15) << io::sensorName(f.sensor);
    EXPECT_LT(f.span_min_deg, -17.0);
    EXPECT_GT(f.span_max_deg, 17.0);
    // Within 4 standard errors of the truth: what the 1-count noise allows.
    EXPECT_NEAR(f.mapping.gain_counts_per_deg, t.gain_counts_per_deg, 4 * f.gain_std_error)
        << io::sensorName(f.sensor);
    EXPECT_NEAR(f.mapping.offset_counts, t.offset_counts, 4 * f.offset_std_error)
        << io::sensorName(f.sensor);
    worst_z = std::max(
        {worst_z,
         std::abs(f.mapping.gain_counts_per_deg - t.gain_counts_per_deg) / f.gain_std_error,
         std::abs(f.mapping.offset_counts - t.offset_counts) / f.offset_std_error});
    // The standard errors themselves are small: ≈ 0.006 counts/° and 0.08 counts.
    EXPECT_LT(f.gain_std_error, 0.01);
    EXPECT_LT(f.offset_std_error, 0.12);
    // Residuals are the sensor's noise and rounding: √(1 + 1/12) counts ≈ 0.021°.
    EXPECT_GT(f.residual_rms_deg, 0.015);
    EXPECT_LT(f.residual_rms_deg, 0.03);
    EXPECT_NEAR(f.resolution_deg_per_count, 1.0 / t.gain_counts_per_deg, 1e-5);
    EXPECT_TRUE(f.rejected.empty())
        << io::sensorName(f.sensor) << ": " << f.rejected.front().reason;
    worst_rms = std::max(worst_rms, f.residual_rms_deg);
  }
  std::printf("largest |fit - truth| / standard error: %.2f; largest residual RMS %.4f°\n", worst_z,
              worst_rms);
}

void expectCalibratedAnglesAgreeWithTheTruthOverTheRange(const SimCollection& c) {
  // Fit on the even poses of each sweep (-20, -10, 0, 10, 20°) and check on the odd ones, which
  // the fit has not seen.
  ArmPoints fit_points(c.points.size()), check_points(c.points.size());
  for (size_t s = 0; s < c.points.size(); ++s)
    for (const CalibrationPoint& p : c.points[s])
      ((p.pose % 9) % 2 == 0 ? fit_points : check_points)[s].push_back(p);
  const ArmCalibration cal = fitArm(fit_points);
  model::SensorParams sensors = test::defaultArm().sensors;
  applyCalibration(cal, sensors);
  const double range_deg = test::defaultArm().controller.soft_limit_rad * kRadToDeg;
  double worst_mapping = 0, worst_pose = 0, worst_sample_rms = 0;
  for (size_t s = 0; s < c.points.size(); ++s) {
    // The calibrated mapping against the true one, over the whole soft range (±28°).
    for (double a = -range_deg; a <= range_deg + 1e-9; a += 0.5) {
      const double e = mappingErrorDeg(sensors.calibration[s], c.truth[s], a);
      EXPECT_LT(std::abs(e), 0.05) << io::sensorName(static_cast<int>(s)) << " at " << a << "°";
      worst_mapping = std::max(worst_mapping, std::abs(e));
    }
    // The readings at the unseen poses: each pose's mean within 0.05° of the true angle, and the
    // single readings as close as the 1-count noise allows.
    std::map<int, std::pair<double, int>> per_pose;
    double ss = 0;
    for (const CalibrationPoint& p : check_points[s]) {
      const double e =
          model::countsToAngleRad(sensors.calibration[s], p.counts) * kRadToDeg - p.reference_deg;
      per_pose[p.pose].first += e;
      per_pose[p.pose].second += 1;
      ss += e * e;
    }
    ASSERT_EQ(per_pose.size(), 4u) << io::sensorName(static_cast<int>(s));
    for (const auto& [pose, sum] : per_pose) {
      const double mean = sum.first / sum.second;
      EXPECT_LT(std::abs(mean), 0.05) << io::sensorName(static_cast<int>(s)) << " pose " << pose;
      worst_pose = std::max(worst_pose, std::abs(mean));
    }
    const double rms = std::sqrt(ss / static_cast<double>(check_points[s].size()));
    EXPECT_LT(rms, 0.03) << io::sensorName(static_cast<int>(s));
    worst_sample_rms = std::max(worst_sample_rms, rms);
  }
  std::printf(
      "after calibration: mapping error over ±%.0f° at most %.4f°; unseen poses' mean error at "
      "most "
      "%.4f°; single readings %.4f° RMS at most\n",
      range_deg, worst_mapping, worst_pose, worst_sample_rms);
}

TEST(SimCalibration, BadDataIsRefusedWithTheSensorNamedAndAnOutlierIsRejectedWithItsReason) {
  // Five axes swept (≈ 30 s simulated); the others have no pairs and are refused as such.
  SimCollectionOptions o;
  o.sensors = {0, 5, 8, 13, 20};
  const SimCollection c = collectOnSimulatedArm(armWithSensorErrors(), sim::simulatedArmFactory(), o);
  EXPECT_EQ(c.poses, 5 * 9);
  ArmPoints p = c.points;
  for (CalibrationPoint& q : p[13]) q.counts = 0;  // joint 7 beta unplugged: its input reads 0
  p[5].resize(6);                                  // joint 3 beta: a sweep cut short
  p[0][17].reference_deg = std::numeric_limits<double>::quiet_NaN();  // joint 1 alpha
  // joint 11 alpha: a lifted wiper that reads noise around mid-range.
  for (size_t k = 0; k < p[20].size(); ++k) p[20][k].counts = 2000 + static_cast<double>(k % 3);
  const ArmCalibration cal = fitArm(p);
  const std::vector<int> refused = cal.refused();
  for (int s : {0, 5, 13, 20})
    EXPECT_NE(std::find(refused.begin(), refused.end(), s), refused.end()) << io::sensorName(s);
  EXPECT_TRUE(cal.fits[8].usable()) << "joint 5 alpha's data are good";
  EXPECT_EQ(refused.size(), 23u);
  const std::string report = refusalReport(cal);
  for (const std::string& line :
       {std::string("joint 1 alpha: point 18: the reference angle is not a number (nan)\n"),
        std::string("joint 3 beta: too few points: 6 (at least 10 needed)\n"),
        "joint 7 beta: the counts do not change (all " + std::to_string(p[13].size()) +
            " points read 0) while the reference spans",
        std::string("joint 11 alpha: the counts do not follow the angle"),
        std::string("joint 2 alpha: too few points: 0 (at least 10 needed)\n")})
    EXPECT_NE(report.find(line), std::string::npos) << line << " not in\n" << report;
  EXPECT_THROW(toCalibrationFile(cal, test::defaultArm(), {}, "sim"), CalibrationError);

  // A 2.4° glitch injected into joint 5 alpha's pairs is rejected, with the reason, and the fit
  // is the one without it.
  std::vector<CalibrationPoint> q = c.points[8];
  std::vector<CalibrationPoint> without = q;
  without.erase(without.begin() + 40);
  const SensorFit clean = fitSensor(8, without);
  q[40].counts += 120;
  const SensorFit f = fitSensor(8, q);
  ASSERT_TRUE(f.usable());
  ASSERT_EQ(f.rejected.size(), 1u);
  EXPECT_EQ(f.rejected[0].index, 40);
  EXPECT_NE(f.rejected[0].reason.find("outlier: residual +120"), std::string::npos)
      << f.rejected[0].reason;
  EXPECT_NE(f.rejected[0].reason.find("beyond 5 x robust sigma"), std::string::npos)
      << f.rejected[0].reason;
  EXPECT_NEAR(f.mapping.gain_counts_per_deg, clean.mapping.gain_counts_per_deg, 1e-9);
  EXPECT_NEAR(f.mapping.offset_counts, clean.mapping.offset_counts, 1e-9);
  EXPECT_NEAR(f.mapping.gain_counts_per_deg, c.truth[8].gain_counts_per_deg, 4 * f.gain_std_error);
}

TEST(SimCollectionOptions, BadOptionsAreRefusedBeforeAnythingRuns) {
  SimCollectionOptions o;
  o.amplitude_deg = 29;  // beyond the 28° soft limit
  EXPECT_THROW(collectOnSimulatedArm(test::defaultArm(), sim::simulatedArmFactory(), o), std::invalid_argument);
  o = {};
  o.levels = 1;
  EXPECT_THROW(collectOnSimulatedArm(test::defaultArm(), sim::simulatedArmFactory(), o), std::invalid_argument);
  o = {};
  o.sensors = {24};
  EXPECT_THROW(collectOnSimulatedArm(test::defaultArm(), sim::simulatedArmFactory(), o), std::invalid_argument);
}

}  // namespace
}  // namespace cdhm::calibration

namespace cdhm::calibration {
namespace {

// A cancel (the wizard's, from the GUI thread) ends the collection in the control cycle it is seen
// in: the cycles stepped are the calls that said "go on", not the rest of a sweep.
TEST(SimCalibration, ACancelEndsTheCollectionInTheCycleItIsSeen) {
  SimCollectionOptions o;
  o.sensors = {0};
  long asked = 0;
  o.cancelled = [&] { return ++asked > 250; };  // 2.5 s of simulated time in
  EXPECT_THROW(collectOnSimulatedArm(test::defaultArm(), sim::simulatedArmFactory(), o), CollectionCancelled);
  EXPECT_EQ(asked, 251) << "asked once a cycle, and nothing after the cancel";
}

// The wizard's collection: one joint at a time on fresh simulators, merged. Progress is reported
// before each joint and at the end, the poses are numbered on, and each joint's pairs are those
// of a collection of that joint alone.
TEST(SimCalibration, JointByJointSweepsEveryJointAndMergesThePairsFaithfully) {
  const model::ArmModel& arm = test::defaultArm();
  SimCollectionOptions o;
  o.levels = 2;
  o.samples_per_pose = 2;
  o.amplitude_deg = 3;
  std::vector<int> progress;
  const SimCollection all = collectJointByJoint(arm, sim::simulatedArmFactory(), o, [&](int joint) { progress.push_back(joint); });
  std::vector<int> expected(static_cast<std::size_t>(arm.joints()) + 1);
  for (std::size_t j = 0; j < expected.size(); ++j) expected[j] = static_cast<int>(j);
  EXPECT_EQ(progress, expected);
  ASSERT_EQ(all.points.size(), static_cast<std::size_t>(arm.angles()));
  EXPECT_EQ(all.truth.size(), static_cast<std::size_t>(arm.angles()));
  int last_pose = -1;
  for (int s = 0; s < arm.angles(); s += 2) {  // joint by joint, the poses only increase
    ASSERT_FALSE(all.points[static_cast<std::size_t>(s)].empty()) << "sensor " << s;
    EXPECT_GT(all.points[static_cast<std::size_t>(s)].front().pose, last_pose) << "joint " << s / 2 + 1;
    last_pose = all.points[static_cast<std::size_t>(s + 1)].back().pose;
    EXPECT_LT(last_pose, all.poses);
  }
  // Joint 4 alone gives the same pairs, its poses counted from 0.
  SimCollectionOptions one = o;
  one.sensors = {6, 7};
  const SimCollection alone = collectOnSimulatedArm(arm, sim::simulatedArmFactory(), one);
  const int offset = all.points[6].front().pose - alone.points[6].front().pose;
  for (int s : one.sensors) {
    const auto& merged = all.points[static_cast<std::size_t>(s)];
    const auto& single = alone.points[static_cast<std::size_t>(s)];
    ASSERT_EQ(merged.size(), single.size()) << "sensor " << s;
    for (std::size_t k = 0; k < single.size(); ++k) {
      EXPECT_EQ(merged[k].counts, single[k].counts);
      EXPECT_EQ(merged[k].reference_deg, single[k].reference_deg);
      EXPECT_EQ(merged[k].pose, single[k].pose + offset);
    }
  }
}

}  // namespace
}  // namespace cdhm::calibration
