// Gauge colours, roles and alarms follow the snapshot.

#include "widgets/cable_gauge_widget.h"

#include <gtest/gtest.h>

#include "tests/support/test_arm.h"

namespace cdhm::widgets {
namespace {

TEST(CableGaugeWidget, ColoursRolesAndAlarmsFollowTheSnapshot) {
  const auto& arm = test::defaultArm();
  CableGaugeWidget w(arm);
  w.resize(800, 200);
  w.setSafeBand(0.002);
  runtime::ArmSnapshot s(arm);
  s.eps_m[0] = -0.003;  // beyond the band: slack
  s.eps_m[1] = 0.0;     // at ε_d
  s.eps_m[2] = 0.0025;  // over-stretched
  s.eps_m[3] = 0.0015;  // inside the band, toward tight
  s.roles[0] = control::CableRole::kFollower;
  s.roles[1] = control::CableRole::kPuller;
  w.showSnapshot(s);
  EXPECT_EQ(w.alarm(0), CableGaugeWidget::Alarm::kSlack);
  EXPECT_EQ(w.alarm(1), CableGaugeWidget::Alarm::kNone);
  EXPECT_EQ(w.alarm(2), CableGaugeWidget::Alarm::kOverStretched);
  EXPECT_EQ(w.alarm(3), CableGaugeWidget::Alarm::kNone);
  EXPECT_EQ(w.roleLetter(0), QChar('F'));
  EXPECT_EQ(w.roleLetter(1), QChar('P'));
  // Slack is blue-ish, at ε_d green, over-stretched red-ish.
  EXPECT_GT(w.gaugeColor(0).blue(), w.gaugeColor(0).red());
  EXPECT_GT(w.gaugeColor(1).green(), w.gaugeColor(1).red());
  EXPECT_GT(w.gaugeColor(2).red(), w.gaugeColor(2).green());
  // The painted gauge of the over-stretched cable carries the colour.
  const QImage img = w.grab().toImage();
  const QRect r = w.gaugeRect(2);
  bool found = false;
  const QColor want = w.gaugeColor(2);
  for (int y = r.top(); y <= r.bottom() && !found; ++y) {
    const QColor got = img.pixelColor(r.center().x(), y);
    if (std::abs(got.red() - want.red()) <= 2 && std::abs(got.green() - want.green()) <= 2 && std::abs(got.blue() - want.blue()) <= 2)
      found = true;
  }
  EXPECT_TRUE(found);
  // A new snapshot changes what is shown.
  s.eps_m[0] = 0.0;
  s.roles[0] = control::CableRole::kPuller;
  w.showSnapshot(s);
  EXPECT_EQ(w.alarm(0), CableGaugeWidget::Alarm::kNone);
  EXPECT_EQ(w.roleLetter(0), QChar('P'));
}

TEST(CableGaugeWidget, GaugesAreGroupedByJoint) {
  const auto& arm = test::defaultArm();
  CableGaugeWidget w(arm);
  w.resize(800, 200);
  // Joint 1's cables 1, 13, 25 sit side by side, left of joint 2's.
  EXPECT_LT(w.gaugeRect(0).right(), w.gaugeRect(12).left());
  EXPECT_LT(w.gaugeRect(12).right(), w.gaugeRect(24).left());
  EXPECT_LT(w.gaugeRect(24).right(), w.gaugeRect(1).left());
}

}  // namespace
}  // namespace cdhm::widgets
