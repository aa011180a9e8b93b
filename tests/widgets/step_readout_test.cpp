// The step response readout on its own, from snapshots made here: a step of a joint's target is
// analysed once it has had its time; a target that moves at every snapshot (a sine, steering) is
// no step and adds no row (a sine filled the table with a "step" per snapshot, settling 0.00 s).

#include "widgets/step_readout_widget.h"

#include <gtest/gtest.h>

#include <QApplication>

#include <cmath>
#include <numbers>

#include "language.h"
#include "tests/support/test_arm.h"

namespace cdhm::widgets {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kSnapshotS = 1.0 / 30;  // the console's snapshot rate

// Feeds `seconds` of snapshots: α1's target from `target_deg(t)`, the measured angle a first-order
// lag of it (time constant `tau_s`), every other axis at 0.
template <typename Target>
void feed(StepReadoutWidget& w, double seconds, Target target_deg, bool steering = false, double tau_s = 0.15) {
  const int n = test::defaultArm().angles();
  runtime::ArmSnapshot s;
  s.state = runtime::State::kRunning;
  s.desired_rad = Eigen::VectorXd::Zero(n);
  s.angles_rad = Eigen::VectorXd::Zero(n);
  s.steer.active = steering;
  double actual = 0;
  for (double t = 0; t < seconds; t += kSnapshotS) {
    const double d = target_deg(t);
    actual += (d - actual) * (1 - std::exp(-kSnapshotS / tau_s));
    s.t_s = t;
    s.desired_rad[0] = d * kDeg;
    s.angles_rad[0] = actual * kDeg;
    w.addSnapshot(s);
  }
}

TEST(StepReadout, AStepIsAnalysedOnceWithItsTargetAndSettling) {
  StepReadoutWidget w(test::defaultArm());
  feed(w, 7.0, [](double t) { return t < 1.0 ? 0.0 : 10.0; });
  ASSERT_EQ(w.rowCount(), 1);
  EXPECT_EQ(w.cell(0, 0), "1");
  EXPECT_EQ(w.cell(0, 1), QString::fromUtf8("α"));
  EXPECT_EQ(w.cell(0, 2), "10.00");
  bool ok = false;
  const double settling = w.cell(0, 3).toDouble(&ok);
  ASSERT_TRUE(ok) << w.cell(0, 3).toStdString();
  // 0.2° of 10° is ln(50) ≈ 3.9 time constants of 0.15 s: about 0.59 s, to a snapshot.
  EXPECT_NEAR(settling, 0.15 * std::log(50.0), 2 * kSnapshotS);
  EXPECT_EQ(w.cell(0, 4), "0.00");  // a first-order lag does not overshoot
}

TEST(StepReadout, TwoStepsAreTwoRowsTheNewestFirst) {
  StepReadoutWidget w(test::defaultArm());
  feed(w, 13.0, [](double t) { return t < 1.0 ? 0.0 : t < 7.0 ? 10.0 : -5.0; });
  ASSERT_EQ(w.rowCount(), 2);
  EXPECT_EQ(w.cell(0, 2), "-5.00");
  EXPECT_EQ(w.cell(1, 2), "10.00");
}

TEST(StepReadout, ASineIsNoStep) {
  StepReadoutWidget w(test::defaultArm());
  feed(w, 20.0, [](double t) { return 10.0 * std::sin(2 * std::numbers::pi * t / 8.0); });
  EXPECT_EQ(w.rowCount(), 0) << "first row: target " << w.cell(0, 2).toStdString();
}

TEST(StepReadout, TargetsThatJumpWhileSteeringAreNoSteps) {
  StepReadoutWidget w(test::defaultArm());
  feed(w, 10.0, [](double t) { return std::floor(t) * 1.0; }, /*steering=*/true);
  EXPECT_EQ(w.rowCount(), 0);
}

// The rows already shown are written again in the new language on a live switch.
TEST(StepReadout, ItsRowsFollowALanguageSwitch) {
  StepReadoutWidget w(test::defaultArm());
  feed(w, 6.0, [](double t) { return t < 1.0 ? 0.0 : 10.0; }, false, /*tau_s=*/5.0);  // too slow to settle in 4 s
  ASSERT_EQ(w.rowCount(), 1);
  EXPECT_EQ(w.cell(0, 3), "not settled");
  console::Language language;  // what View → Language sets
  ASSERT_TRUE(language.set("zh_CN"));
  QApplication::processEvents();
  EXPECT_EQ(w.cell(0, 3), QString::fromUtf8("未稳定"));
  ASSERT_TRUE(language.set("en"));
  QApplication::processEvents();
  EXPECT_EQ(w.cell(0, 3), "not settled");
}

}  // namespace
}  // namespace cdhm::widgets
