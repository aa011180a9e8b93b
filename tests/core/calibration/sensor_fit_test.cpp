// The fit of one sensor on synthetic pairs: it recovers a known mapping within its standard
// errors, rejects injected outliers with the reason, refuses data that cannot calibrate, and flags
// a noisy sensor.

#include "core/calibration/sensor_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace cdhm::calibration {
namespace {

// `n` points evenly over [lo, hi] degrees through counts = offset + gain · angle, with Gaussian
// noise of `noise` counts, rounded like the ADC.
std::vector<CalibrationPoint> synthetic(int n, double lo, double hi, double gain, double offset,
                                        double noise, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<CalibrationPoint> p;
  for (int k = 0; k < n; ++k) {
    const double a = lo + (hi - lo) * k / (n - 1);
    p.push_back({a, std::round(offset + gain * a + noise * g(rng)), k});
  }
  return p;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(SensorFit, RecoversAKnownMappingWithinItsStandardErrors) {
  const auto points = synthetic(400, -25, 25, 51.3, 2071.4, 1.0);
  const SensorFit f = fitSensor(5, points);
  ASSERT_EQ(f.status, FitStatus::kUsable) << f.refusal;
  EXPECT_EQ(f.sensor, 5);
  EXPECT_NEAR(f.mapping.gain_counts_per_deg, 51.3, 4 * f.gain_std_error);
  EXPECT_NEAR(f.mapping.offset_counts, 2071.4, 4 * f.offset_std_error);
  // The standard errors are what the noise allows: σ/√n for the offset, σ/(√n·std θ) for the gain.
  EXPECT_NEAR(f.offset_std_error, 1.04 / std::sqrt(400.0), 0.02);
  EXPECT_NEAR(f.gain_std_error, 1.04 / (std::sqrt(400.0) * 25 / std::sqrt(3.0)), 0.001);
  // Residual: noise + rounding ≈ 1.04 counts ≈ 0.02°; resolution 1/gain.
  EXPECT_NEAR(f.residual_rms_counts, std::sqrt(1.0 + 1.0 / 12), 0.1);
  EXPECT_NEAR(f.residual_rms_deg, f.residual_rms_counts / 51.3, 1e-3);
  EXPECT_DOUBLE_EQ(f.resolution_deg_per_count, 1.0 / f.mapping.gain_counts_per_deg);
  EXPECT_GT(f.max_error_deg, f.residual_rms_deg);
  EXPECT_LT(f.max_error_deg, 5 * 1.5 / 51.3);
  EXPECT_EQ(f.points_used, 400);
  EXPECT_TRUE(f.rejected.empty());
  EXPECT_DOUBLE_EQ(f.span_min_deg, -25);
  EXPECT_DOUBLE_EQ(f.span_max_deg, 25);
  EXPECT_NEAR(f.angleDeg(2071.4 + 51.3 * 10), 10, 0.01);
}

TEST(SensorFit, AReversedSensorHasANegativeGain) {
  const SensorFit f = fitSensor(0, synthetic(100, -20, 20, -48.0, 2000, 1.0));
  ASSERT_TRUE(f.usable());
  EXPECT_NEAR(f.mapping.gain_counts_per_deg, -48.0, 0.05);
  EXPECT_GT(f.resolution_deg_per_count, 0);
}

TEST(SensorFit, RejectsAnInjectedOutlierAndSaysWhy) {
  auto points = synthetic(200, -20, 20, 50, 2048, 1.0);
  points[57].counts += 150;  // a glitch of 3°
  points[140].counts -= 40;  // and a smaller one, 0.8°
  const SensorFit f = fitSensor(3, points);
  ASSERT_TRUE(f.usable()) << f.refusal;
  ASSERT_EQ(f.rejected.size(), 2u);
  EXPECT_EQ(f.rejected[0].index, 57);
  EXPECT_EQ(f.rejected[1].index, 140);
  EXPECT_NEAR(f.rejected[0].residual_counts, 150, 3);
  EXPECT_TRUE(contains(f.rejected[0].reason, "outlier: residual +15")) << f.rejected[0].reason;
  EXPECT_TRUE(contains(f.rejected[0].reason, "beyond 5 x robust sigma")) << f.rejected[0].reason;
  EXPECT_TRUE(contains(f.rejected[1].reason, "residual -4")) << f.rejected[1].reason;
  EXPECT_EQ(f.points_used, 198);
  // The fit is the clean one.
  EXPECT_NEAR(f.mapping.gain_counts_per_deg, 50, 4 * f.gain_std_error);
  EXPECT_NEAR(f.mapping.offset_counts, 2048, 4 * f.offset_std_error);
  EXPECT_LT(f.max_error_deg, 0.1);
  // Without rejection the glitch would have stayed in: the same points at k = 1000.
  FitOptions loose;
  loose.outlier_k = 1000;
  const SensorFit all = fitSensor(3, points, loose);
  EXPECT_TRUE(all.rejected.empty());
  EXPECT_GT(all.max_error_deg, 2.9);
}

TEST(SensorFit, PointsAtTheAdcRailsAreRejectedAsSuch) {
  // The sensor saturates beyond +18.5°: the last points read 4095.
  auto points = synthetic(100, -20, 25, 50, 3170, 1.0);
  for (auto& p : points) p.counts = std::min(p.counts, 4095.0);
  const SensorFit f = fitSensor(0, points);
  ASSERT_TRUE(f.usable()) << f.refusal;
  ASSERT_FALSE(f.rejected.empty());
  for (const RejectedPoint& r : f.rejected) {
    EXPECT_EQ(r.point.counts, 4095);
    EXPECT_TRUE(contains(r.reason, "at the ADC rail (4095 counts)")) << r.reason;
  }
  EXPECT_NEAR(f.mapping.gain_counts_per_deg, 50, 0.1);
  EXPECT_LT(f.span_max_deg, 18.6);
}

TEST(SensorFit, RefusesTooFewPoints) {
  const SensorFit f = fitSensor(2, synthetic(9, -20, 20, 50, 2048, 1.0));
  EXPECT_EQ(f.status, FitStatus::kRefused);
  EXPECT_EQ(f.refusal, "too few points: 9 (at least 10 needed)");
  EXPECT_FALSE(f.usable());
  EXPECT_EQ(fitSensor(2, {}).refusal, "too few points: 0 (at least 10 needed)");
}

TEST(SensorFit, RefusesTooSmallASpan) {
  const SensorFit f = fitSensor(2, synthetic(100, 1, 3, 50, 2048, 1.0));
  EXPECT_EQ(f.status, FitStatus::kRefused);
  EXPECT_TRUE(contains(f.refusal, "the reference angles span only 2°")) << f.refusal;
  EXPECT_TRUE(contains(f.refusal, "at least 5° needed")) << f.refusal;
}

TEST(SensorFit, RefusesConstantCountsAsUnpluggedOrStuck) {
  auto points = synthetic(100, -20, 20, 50, 2048, 1.0);
  for (auto& p : points) p.counts = 0;  // unplugged: the input reads 0
  SensorFit f = fitSensor(7, points);
  EXPECT_EQ(f.status, FitStatus::kRefused);
  EXPECT_EQ(f.refusal,
            "the counts do not change (all 100 points read 0) while the reference spans 40°: the "
            "sensor is "
            "unplugged or stuck");
  // A stuck wiper that reads noise around one value: counts that do not follow the angle.
  points = synthetic(100, -20, 20, 0.0, 1500, 1.0);
  f = fitSensor(7, points);
  EXPECT_EQ(f.status, FitStatus::kRefused);
  EXPECT_TRUE(contains(f.refusal, "the counts do not follow the angle")) << f.refusal;
  EXPECT_TRUE(contains(f.refusal, "unplugged or stuck")) << f.refusal;
}

TEST(SensorFit, RefusesNotANumber) {
  auto points = synthetic(50, -20, 20, 50, 2048, 1.0);
  points[11].reference_deg = std::numeric_limits<double>::quiet_NaN();
  SensorFit f = fitSensor(1, points);
  EXPECT_EQ(f.status, FitStatus::kRefused);
  EXPECT_EQ(f.refusal, "point 12: the reference angle is not a number (nan)");
  points[11].reference_deg = 0;
  points[30].counts = std::numeric_limits<double>::infinity();
  f = fitSensor(1, points);
  EXPECT_EQ(f.refusal, "point 31: the count is not a number (inf)");
}

TEST(SensorFit, RefusesASaturatedSensor) {
  auto points = synthetic(50, -20, 20, 50, 2048, 1.0);
  for (size_t k = 0; k < points.size(); ++k)
    points[k].counts = k < 45 ? 4095 : 4000 + static_cast<double>(k);
  const SensorFit f = fitSensor(1, points);
  EXPECT_EQ(f.status, FitStatus::kRefused);
  EXPECT_TRUE(contains(f.refusal, "only 5 of 50 points are off the ADC rails")) << f.refusal;
}

TEST(SensorFit, FlagsANoisySensorPoorButStillReportsItsFit) {
  // 4 counts of noise: 0.08° RMS, above the 0.05° threshold.
  const SensorFit f = fitSensor(4, synthetic(300, -20, 20, 50, 2048, 4.0));
  EXPECT_EQ(f.status, FitStatus::kPoor);
  EXPECT_FALSE(f.usable());
  ASSERT_EQ(f.flags.size(), 1u);
  EXPECT_NEAR(f.residual_rms_deg, std::sqrt(16 + 1.0 / 12) / 50, 0.01);
  EXPECT_TRUE(contains(f.flags[0], "residual RMS 0.0")) << f.flags[0];
  EXPECT_TRUE(contains(f.flags[0], "above the 0.05° threshold")) << f.flags[0];
  EXPECT_NEAR(f.mapping.gain_counts_per_deg, 50, 0.2);
  // With a looser threshold the same data are usable.
  FitOptions loose;
  loose.max_residual_rms_deg = 0.1;
  EXPECT_TRUE(fitSensor(4, synthetic(300, -20, 20, 50, 2048, 4.0), loose).usable());
}

TEST(SensorFit, FlagsASensorThatNeededTooManyRejections) {
  auto points = synthetic(100, -20, 20, 50, 2048, 1.0);
  for (int k = 0; k < 100; k += 4)
    points[static_cast<size_t>(k)].counts += 300;  // every fourth glitches
  const SensorFit f = fitSensor(0, points);
  EXPECT_EQ(f.status, FitStatus::kPoor);
  EXPECT_EQ(f.rejected.size(), 25u);
  ASSERT_EQ(f.flags.size(), 1u);
  EXPECT_EQ(f.flags[0], "25 % of the points rejected (more than 20 %)");
}

}  // namespace
}  // namespace cdhm::calibration
