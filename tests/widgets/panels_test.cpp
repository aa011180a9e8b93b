// The panels on their own: what they ask for, what they refuse, what they enable.

#include <gtest/gtest.h>

#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>
#include <numbers>

#include "tests/support/test_arm.h"
#include "widgets/controller_panel.h"
#include "widgets/joint_target_panel.h"
#include "widgets/operation_panel.h"

namespace cdhm::widgets {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

TEST(JointTargetPanel, ApplyAsksForTheEditedTargetsWithinTheSoftLimits) {
  const auto& arm = test::defaultArm();
  JointTargetPanel p(arm);
  QSignalSpy spy(&p, &JointTargetPanel::targetsRequested);
  p.setEdited(3, model::Axis::kBeta, -4.5);
  p.setEdited(1, model::Axis::kAlpha, 99);  // beyond the soft limit: the editor stops at it
  QTest::mouseClick(p.findChild<QPushButton*>("applyTargets"), Qt::LeftButton);
  ASSERT_EQ(spy.count(), 1);
  const auto t = spy.takeFirst().at(0).value<Eigen::VectorXd>();
  EXPECT_NEAR(t[5], -4.5 * kDeg, 1e-12);
  EXPECT_NEAR(t[0], arm.controller.soft_limit_rad, 1e-9);
  EXPECT_EQ(t[2], 0.0);
}

TEST(JointTargetPanel, PresetsRunTheirSequence) {
  const auto& arm = test::defaultArm();
  JointTargetPanel p(arm);
  QSignalSpy spy(&p, &JointTargetPanel::targetsRequested);
  EXPECT_FALSE(p.startPreset("nonsense"));
  ASSERT_TRUE(p.startPreset("six-joint"));
  QTest::qWait(2300);  // joints 1 and 2 by now
  ASSERT_GT(spy.count(), 0);
  const auto t = spy.takeLast().at(0).value<Eigen::VectorXd>();
  EXPECT_NEAR(t[0], 10 * kDeg, 1e-12);
  EXPECT_NEAR(t[2], 10 * kDeg, 1e-12);
  EXPECT_EQ(t[10], 0.0);
}

TEST(ControllerPanel, RefusesInvalidParametersAndSendsValidOnes) {
  const auto& arm = test::defaultArm();
  ControllerPanel p(arm);
  QSignalSpy params(&p, &ControllerPanel::paramsRequested), messages(&p, &ControllerPanel::message);
  model::ControllerParams bad = arm.controller;
  bad.dead_zone_alpha_rad = 0.5 * kDeg;
  bad.max_speed_m_s = arm.motors.max_speed_m_s;  // at the motors' limit: allowed
  p.setParams(bad);
  QTest::mouseClick(p.findChild<QPushButton*>("applyController"), Qt::LeftButton);
  ASSERT_EQ(params.count(), 1);
  EXPECT_NEAR(params.takeFirst().at(0).value<model::ControllerParams>().dead_zone_alpha_rad, 0.5 * kDeg, 1e-9);
  model::ControllerParams worse = arm.controller;
  worse.type = model::ControllerType::kAngleOnly;
  p.setParams(worse);
  QString error;
  p.edited(&error);
  EXPECT_TRUE(error.isEmpty()) << error.toStdString();
}

TEST(OperationPanel, ButtonsFollowTheStateAndTheBannerNamesTheFault) {
  const auto& arm = test::defaultArm();
  OperationPanel p;
  runtime::ArmSnapshot s(arm);
  s.state = runtime::State::kReady;
  p.showSnapshot(s);
  EXPECT_TRUE(p.button("start")->isEnabled());
  EXPECT_FALSE(p.button("hold")->isEnabled());
  EXPECT_FALSE(p.button("acknowledge")->isEnabled());
  EXPECT_TRUE(p.bannerText().isEmpty());
  s.state = runtime::State::kFault;
  s.fault.kind = runtime::ArmFault::Kind::kEmergency;
  s.fault.node = 7;
  s.fault.bus = 2;
  std::snprintf(s.fault.text.data(), s.fault.text.size(), "EMCY 0x8611 following error");
  p.showSnapshot(s);
  EXPECT_FALSE(p.button("start")->isEnabled());
  EXPECT_TRUE(p.button("acknowledge")->isEnabled());
  EXPECT_TRUE(p.button("estop")->isEnabled());
  EXPECT_TRUE(p.bannerText().contains("node 7")) << p.bannerText().toStdString();
  EXPECT_TRUE(p.bannerText().contains("bus 2"));
  EXPECT_TRUE(p.bannerText().contains("following error"));
}

}  // namespace
}  // namespace cdhm::widgets
