// Numbers on screen never read "-0.0" (widgets/number_text.h), and the panels that write
// one-decimal (and finer) numbers use it: the cable gauges' bars, legend and tooltips.

#include "widgets/number_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/support/test_arm.h"
#include "widgets/cable_gauge_widget.h"

namespace cdhm::widgets {
namespace {

TEST(NumberText, ATinyNegativeRoundedToZeroIsWrittenAsZero) {
  EXPECT_EQ(oneDecimal(-0.04), "0.0");
  EXPECT_EQ(oneDecimal(-0.0), "0.0");
  EXPECT_EQ(oneDecimal(-1e-12), "0.0");
  EXPECT_EQ(fixedText(-0.004, 2), "0.00");
  EXPECT_EQ(fixedText(-0.4, 0), "0");
  EXPECT_EQ(fixedText(-0.0004, 3), "0.000");
  // Negative values that show a digit keep their sign; the rounding is QString::number's.
  EXPECT_EQ(oneDecimal(-0.05 - 1e-9), "-0.1");
  EXPECT_EQ(oneDecimal(-12.34), "-12.3");
  EXPECT_EQ(fixedText(-0.006, 2), "-0.01");
  EXPECT_EQ(oneDecimal(3.14159), "3.1");
  EXPECT_EQ(fixedText(-250, 0), "-250");
  EXPECT_EQ(oneDecimal(std::numeric_limits<double>::quiet_NaN()),
            QString::number(std::nan(""), 'f', 1));
}

TEST(CableGaugeWidget, BarsLegendAndTooltipsNeverPrintMinusZero) {
  const auto& arm = test::defaultArm();
  CableGaugeWidget w(arm);
  w.resize(1600, 200);
  runtime::ArmSnapshot s(arm);
  // Every cable a hair short of ε_d, a tension and a motor a hair below zero (sensor noise).
  for (int j = 0; j < arm.cables(); ++j) {
    s.eps_m[j] = arm.controller.eps_desired_m - 1e-7 * (1 + j % 3);
    s.tension_N[j] = -0.01;
    s.motor_m[j] = -1e-8;
  }
  w.showSnapshot(s);
  for (int j = 0; j < arm.cables(); ++j) {
    EXPECT_EQ(w.barText(j), "0.0") << "cable " << j + 1;
    const QString tip = w.toolTipText(j);
    EXPECT_TRUE(tip.contains("Tension 0.0 N")) << tip.toStdString();
    EXPECT_TRUE(tip.contains("Motor 0.000 mm")) << tip.toStdString();
    EXPECT_FALSE(tip.contains("-0.0")) << tip.toStdString();
  }
  EXPECT_TRUE(w.summaryText().contains(" 0.00 mm from ε_d")) << w.summaryText().toStdString();
  EXPECT_FALSE(w.summaryText().contains("-0.0")) << w.summaryText().toStdString();
  // A real negative still reads negative.
  s.eps_m[4] = arm.controller.eps_desired_m - 0.0012;
  w.showSnapshot(s);
  EXPECT_EQ(w.barText(4), "-1.2");
}

// The tooltip's "Tension" says where the arm's own figure comes from: the simulated arm's truth,
// a CAN arm's reading of its drives' currents, or nothing (a CAN arm without motors.current).
TEST(CableGaugeWidget, TheTooltipSaysWhereTheArmsTensionComesFrom) {
  const auto& arm = test::defaultArm();
  CableGaugeWidget w(arm);
  runtime::ArmSnapshot s(arm);
  s.tension_N.setConstant(50.04);
  w.showSnapshot(s);
  EXPECT_TRUE(w.toolTipText(0).contains("Tension 50.0 N (simulated truth)")) << w.toolTipText(0).toStdString();
  w.setTensionSource(hw::ArmCapabilities{.measures_tension = true, .tension_from_current = true});
  EXPECT_TRUE(w.toolTipText(0).contains("Tension 50.0 N (read from the drive's current)")) << w.toolTipText(0).toStdString();
  w.setTensionSource(hw::ArmCapabilities{});
  EXPECT_TRUE(w.toolTipText(0).contains("Tension n/a (not measured)")) << w.toolTipText(0).toStdString();
}

}  // namespace
}  // namespace cdhm::widgets
