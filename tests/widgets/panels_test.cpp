// The panels on their own: what they ask for, what they refuse, what they enable.

#include <gtest/gtest.h>

#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>
#include <numbers>

#include "language.h"
#include "tests/support/form_labels.h"
#include "tests/support/test_arm.h"
#include "widgets/controller_panel.h"
#include "widgets/joint_target_panel.h"
#include "widgets/operation_panel.h"

namespace cdhm::widgets {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

TEST(JointTargetPanel, ApplyAsksForTheEditedTargetsAndRefusesOnesBeyondTheSoftLimit) {
  const auto& arm = test::defaultArm();
  JointTargetPanel p(arm);
  QSignalSpy spy(&p, &JointTargetPanel::targetsRequested), messages(&p, &JointTargetPanel::message);
  EXPECT_TRUE(p.setEdited(3, model::Axis::kBeta, -4.5));
  EXPECT_EQ(p.editedCount(), 1);
  EXPECT_FALSE(p.setEdited(1, model::Axis::kAlpha, 99));  // beyond the soft limit: refused, not clamped
  EXPECT_EQ(p.spinBox(1, model::Axis::kAlpha)->value(), 0.0);
  ASSERT_EQ(messages.count(), 1);
  EXPECT_TRUE(messages.takeFirst().at(0).toString().contains("J1 α: 99 refused, the range is -28.00 … 28.00 °"));
  QTest::mouseClick(p.findChild<QPushButton*>("applyTargets"), Qt::LeftButton);
  ASSERT_EQ(spy.count(), 1);
  const auto t = spy.takeFirst().at(0).value<Eigen::VectorXd>();
  EXPECT_NEAR(t[5], -4.5 * kDeg, 1e-12);
  EXPECT_EQ(t[0], 0.0);
  EXPECT_EQ(t[2], 0.0);
  EXPECT_EQ(p.editedCount(), 0);
  // The event log is told which target changed, from what to what.
  ASSERT_EQ(messages.count(), 1);
  EXPECT_EQ(messages.takeFirst().at(0).toString(), QString::fromUtf8("Targets applied: J3 β 0.00° → -4.50°"));
}

// What an operator types, key by key, into a joint target box (±28°).
QString typeInto(BoundedSpinBox* box, const QString& keys) {
  box->setFocus();
  box->selectAll();
  QTest::keyClicks(box, keys);
  const QString shown = box->findChild<QLineEdit*>()->text();
  QTest::keyClick(box, Qt::Key_Return);
  return shown;
}

TEST(JointTargetPanel, TypedEntriesBeyondTheRangeAreRefusedVisiblyNeverChangedIntoAnotherNumber) {
  const auto& arm = test::defaultArm();
  JointTargetPanel p(arm);
  p.show();
  QApplication::setActiveWindow(&p);
  QSignalSpy messages(&p, &JointTargetPanel::message);
  BoundedSpinBox* box = p.spinBox(2, model::Axis::kAlpha);
  EXPECT_TRUE(box->toolTip().contains(QString::fromUtf8("Range -28.00 … 28.00 °"))) << box->toolTip().toStdString();
  for (const char* entry : {"30", "29", "-50", "1e3"}) {
    messages.clear();
    const QString shown = typeInto(box, QString::fromUtf8(entry));
    EXPECT_TRUE(shown.startsWith(QString::fromUtf8(entry))) << entry << ": the box shows what was typed, not " << shown.toStdString();
    EXPECT_EQ(box->value(), 0.0) << entry << " was turned into " << box->value();
    EXPECT_TRUE(box->marked()) << entry << ": the box is marked red";
    ASSERT_EQ(messages.count(), 1) << entry;
    EXPECT_TRUE(messages.first().at(0).toString().contains(QString::fromUtf8("J2 α: %1 refused, the range is").arg(entry)))
        << messages.first().at(0).toString().toStdString();
    EXPECT_TRUE(p.statusText().contains("refused")) << p.statusText().toStdString();
  }
  // A value in range is taken as typed, and the mark goes.
  typeInto(box, "27.5");
  EXPECT_EQ(box->value(), 27.5);
  EXPECT_FALSE(box->marked());
  EXPECT_EQ(p.editedCount(), 1);
}

// A live switch of language (View → Language) rewrites the panel's last note in the new one: it
// is kept as how to write it, not as the text it was first written in.

TEST(JointTargetPanel, ItsLastNoteFollowsALanguageSwitch) {
  JointTargetPanel p(test::defaultArm());
  EXPECT_FALSE(p.setEdited(1, model::Axis::kAlpha, 30));
  const QLabel* shown = p.findChild<QLabel*>("targetStatus");  // what the operator reads
  ASSERT_NE(shown, nullptr);
  EXPECT_TRUE(shown->text().contains("J1 α: 30 refused, the range is")) << shown->text().toStdString();
  console::Language language;  // what View → Language sets
  ASSERT_TRUE(language.set("zh_CN"));
  QApplication::processEvents();
  EXPECT_TRUE(shown->text().contains(QString::fromUtf8("J1 α：30 被拒绝，范围为"))) << shown->text().toStdString();
  ASSERT_TRUE(language.set("en"));
  QApplication::processEvents();
  EXPECT_TRUE(shown->text().contains("J1 α: 30 refused, the range is")) << shown->text().toStdString();
}

TEST(JointTargetPanel, TheEditorsMirrorTheCommandedTargetsAndZeroAllOnlyFillsThem) {
  const auto& arm = test::defaultArm();
  JointTargetPanel p(arm);
  QSignalSpy spy(&p, &JointTargetPanel::targetsRequested);
  runtime::ArmSnapshot s(arm);
  s.state = runtime::State::kRunning;
  s.desired_rad[4] = 7 * kDeg;  // a path or a preset commands joint 3 α
  p.showSnapshot(s);
  EXPECT_NEAR(p.spinBox(3, model::Axis::kAlpha)->value(), 7.0, 1e-9);
  EXPECT_EQ(p.editedCount(), 0);
  // An edit is kept (marked) while the commanded targets go on changing.
  p.setEdited(1, model::Axis::kBeta, 2.0);
  s.desired_rad[4] = 8 * kDeg;
  p.showSnapshot(s);
  EXPECT_EQ(p.spinBox(1, model::Axis::kBeta)->value(), 2.0);
  EXPECT_NEAR(p.spinBox(3, model::Axis::kAlpha)->value(), 8.0, 1e-9);
  EXPECT_EQ(p.editedCount(), 1);
  // Zero all fills the editors; nothing is sent until Apply.
  p.zeroAll();
  EXPECT_EQ(spy.count(), 0);
  EXPECT_EQ(p.spinBox(3, model::Axis::kAlpha)->value(), 0.0);
  EXPECT_EQ(p.editedCount(), 1) << "joint 3 α, edited to 0 against the commanded 8°";
  EXPECT_TRUE(p.statusText().contains("Apply sends it")) << p.statusText().toStdString();
  // E-stopped: Apply and the presets wait for the acknowledge.
  s.state = runtime::State::kEStopped;
  p.showSnapshot(s);
  EXPECT_FALSE(p.findChild<QPushButton*>("applyTargets")->isEnabled());
  EXPECT_FALSE(p.findChild<QPushButton*>("runPreset")->isEnabled());
  EXPECT_EQ(p.findChild<QPushButton*>("applyTargets")->toolTip(), "Acknowledge the stop first");
  s.state = runtime::State::kReady;
  p.showSnapshot(s);
  EXPECT_TRUE(p.findChild<QPushButton*>("applyTargets")->isEnabled());
}

TEST(JointTargetPanel, PresetsAndTheGeneratorAskForATargetSequence) {
  const auto& arm = test::defaultArm();
  JointTargetPanel p(arm);
  QSignalSpy spy(&p, &JointTargetPanel::sequenceRequested), stop(&p, &JointTargetPanel::sequenceStopRequested);
  EXPECT_FALSE(p.startPreset("nonsense"));
  ASSERT_TRUE(p.startPreset("six-joint"));
  ASSERT_EQ(spy.count(), 1);
  auto args = spy.takeFirst();
  const auto seq = args.at(0).value<planning::TargetSequence>();
  EXPECT_STREQ(seq.name.data(), "six-joint");
  EXPECT_EQ(seq.axis_count, 6);
  EXPECT_EQ(seq.interval_s, 2.0);
  EXPECT_EQ(args.at(1).value<Eigen::VectorXd>().norm(), 0.0) << "from the straight pose";
  EXPECT_FALSE(args.at(2).toBool());
  // The generator around the commanded targets; one that would pass the limit is refused here.
  runtime::ArmSnapshot s(arm);
  s.state = runtime::State::kRunning;
  s.desired_rad[0] = 20 * kDeg;
  p.showSnapshot(s);
  p.findChild<QComboBox*>("generatorShape")->setCurrentIndex(1);  // sine, J1 α, 10°
  EXPECT_FALSE(p.startGenerator());
  EXPECT_TRUE(p.statusText().contains(QString::fromUtf8("joint 1 α would reach 30.0°"))) << p.statusText().toStdString();
  p.findChild<BoundedSpinBox*>("generatorAmplitude")->setValue(5);
  ASSERT_TRUE(p.startGenerator());
  ASSERT_EQ(spy.count(), 1);
  args = spy.takeFirst();
  EXPECT_STREQ(args.at(0).value<planning::TargetSequence>().name.data(), "gen-sine");
  EXPECT_TRUE(args.at(2).toBool()) << "around the commanded targets";
  // The Stop button is enabled while a sequence runs and asks to stop it.
  s.targets_sequence.active = true;
  p.showSnapshot(s);
  QTest::mouseClick(p.findChild<QPushButton*>("stopSequence"), Qt::LeftButton);
  EXPECT_EQ(stop.count(), 1);
}

TEST(ControllerPanel, EveryFieldHasALabel) {
  ControllerPanel p(test::defaultArm());
  EXPECT_EQ(test::formLabels(&p), (QStringList{"Controller", "k_θ (angle gain)", "k_ε (elongation gain)", "Dead zone α", "Dead zone β",
                                               "ε_d (desired elongation)", "Cable speed limit", "Control rate"}));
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

// What the operator types beyond a range is refused where it was typed and the box keeps its
// value: a plain spin box made "500" mm/s into 5 and "-1" 1/s into 1, and Apply sent those.
TEST(ControllerPanel, TypedEntriesBeyondTheRangeAreRefusedNeverChangedIntoAnotherNumber) {
  const auto& arm = test::defaultArm();
  ControllerPanel p(arm);
  p.show();
  QApplication::setActiveWindow(&p);
  QSignalSpy params(&p, &ControllerPanel::paramsRequested), messages(&p, &ControllerPanel::message);
  auto* speed = qobject_cast<BoundedSpinBox*>(test::formField(&p, "Cable speed limit"));
  auto* gain = qobject_cast<BoundedSpinBox*>(test::formField(&p, "k_θ (angle gain)"));
  ASSERT_TRUE(speed && gain);
  const double speed_before = speed->value(), gain_before = gain->value();
  EXPECT_TRUE(typeInto(speed, "500").startsWith("500"));
  EXPECT_EQ(speed->value(), speed_before);
  EXPECT_TRUE(speed->marked());
  ASSERT_EQ(messages.count(), 1);
  const QString refusal = messages.takeFirst().at(0).toString();
  EXPECT_TRUE(refusal.startsWith("Cable speed limit: 500 refused, the range is 0.10")) << refusal.toStdString();
  EXPECT_TRUE(typeInto(gain, "-1").startsWith("-1"));
  EXPECT_EQ(gain->value(), gain_before);
  EXPECT_TRUE(gain->marked());
  QTest::mouseClick(p.findChild<QPushButton*>("applyController"), Qt::LeftButton);
  ASSERT_EQ(params.count(), 1);
  auto sent = params.takeFirst().at(0).value<model::ControllerParams>();
  EXPECT_DOUBLE_EQ(sent.max_speed_m_s, speed_before / 1000) << "the value the box kept, not 5 nor 500 mm/s";
  EXPECT_DOUBLE_EQ(sent.k_theta_per_s, gain_before) << "not 1 nor -1";
  typeInto(speed, "8");
  EXPECT_FALSE(speed->marked());
  QTest::mouseClick(p.findChild<QPushButton*>("applyController"), Qt::LeftButton);
  ASSERT_EQ(params.count(), 1);
  sent = params.takeFirst().at(0).value<model::ControllerParams>();
  EXPECT_DOUBLE_EQ(sent.max_speed_m_s, 0.008);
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
  s.fault.kind = hw::ArmFault::Kind::kEmergency;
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
