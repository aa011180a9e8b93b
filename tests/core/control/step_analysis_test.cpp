#include "core/control/step_analysis.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cdhm::control {
namespace {

TEST(StepAnalysis, FirstOrderResponse) {
  // 0 → 10 at t = 1 s, then x = 10(1 − e^{−(t−1)/0.2}).
  std::vector<double> t, d, a;
  for (int k = 0; k <= 500; ++k) {
    const double tk = k * 0.01;
    t.push_back(tk);
    d.push_back(tk >= 1.0 ? 10.0 : 0.0);
    a.push_back(tk >= 1.0 ? 10.0 * (1 - std::exp(-(tk - 1.0) / 0.2)) : 0.0);
  }
  const auto steps = analyseSteps(t, d, a, 0.2, 0.5);
  ASSERT_EQ(steps.size(), 1u);
  // Within 0.2 of 10 once e^{−t/0.2} < 0.02: t = 0.2·ln 50 = 0.782 s (next sample 0.79).
  ASSERT_TRUE(steps[0].settling_time_s);
  EXPECT_NEAR(*steps[0].settling_time_s, 0.79, 0.011);
  ASSERT_TRUE(steps[0].rise_time_s);
  EXPECT_NEAR(*steps[0].rise_time_s, 0.2 * std::log(9.0), 0.011);
  EXPECT_EQ(steps[0].overshoot, 0.0);
  EXPECT_LT(steps[0].steady_error, 1e-3);
}

TEST(StepAnalysis, NeverSettlingIsReportedAsNone) {
  std::vector<double> t, d, a;
  for (int k = 0; k <= 300; ++k) {
    t.push_back(k * 0.01);
    d.push_back(k >= 100 ? 5.0 : 0.0);
    a.push_back(k >= 100 ? 5.0 + std::sin(k * 0.3) : 0.0);  // keeps oscillating by ±1
  }
  const auto steps = analyseSteps(t, d, a, 0.2, 0.5);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_FALSE(steps[0].settling_time_s);
  EXPECT_NEAR(steps[0].overshoot, 1.0, 0.01);
  EXPECT_NEAR(rmsError(t, d, a, 1.0), std::sqrt(0.5), 0.05);
}

}  // namespace
}  // namespace cdhm::control
