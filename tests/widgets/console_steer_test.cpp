// Steering live from the keyboard in the console (issue 15), offscreen: the real MainWindow on a
// real Session (simulated arm, the control thread in real time). Nothing moves without the
// dead-man; held, the keys feed and turn the simulated arm; let go, the feed brakes to rest; Esc is
// E-STOP and ends steering for good.

#include <gtest/gtest.h>

#include <QLabel>
#include <QTest>
#include <numbers>

#include "core/sim/simulated_arm_factory.h"
#include "main_window.h"
#include "tests/support/console_window.h"
#include "tests/support/qt_wait.h"
#include "tests/support/test_arm.h"
#include "widgets/steering_keys.h"
#include "widgets/steering_panel.h"

namespace cdhm::console {
namespace {

using test::waitFor;

struct Console : test::ConsoleWindow {
  Console() : ConsoleWindow(test::defaultArm(), sim::simulatedArmFactory()) { start(); }
  widgets::SteeringPanel* panel() const { return window.steeringPanel(); }
  const runtime::ArmSnapshot::SteerState& steer() const { return snap().steer; }
  void press(Qt::Key k) { QTest::keyPress(&window, k); }
  void release(Qt::Key k) { QTest::keyRelease(&window, k); }
};

TEST(ConsoleSteering, TheKeyboardSteersTheSimulatedArmOnlyWhileTheDeadManIsHeld) {
  Console c;
  c.enableAndStart();
  c.click("steerBegin");
  ASSERT_TRUE(waitFor([&] { return c.steer().active; }, 5)) << c.steer().refusal.data();
  EXPECT_TRUE(c.panel()->keys()->armed());
  QLabel* status = c.window.findChild<QLabel*>("steerStatus");
  ASSERT_NE(status, nullptr);
  EXPECT_TRUE(status->text().contains("released")) << status->text().toStdString();

  // W alone: nothing moves.
  c.press(Qt::Key_W);
  EXPECT_EQ(c.panel()->input().feed_m_s, 0.0);
  QTest::qWait(500);
  EXPECT_EQ(c.steer().feed_speed_m_s, 0.0);
  EXPECT_EQ(c.steer().feed_ref_m, c.steer().feed_begin_m);
  c.release(Qt::Key_W);

  // Space held, then W and A: the input changes in the key's own call (the control thread takes
  // it at its next cycle: MotionSources.SteeringFollowsTheInput… counts that in cycles).
  c.press(Qt::Key_Space);
  EXPECT_TRUE(status->text().contains("HELD")) << status->text().toStdString();
  c.press(Qt::Key_W);
  EXPECT_NEAR(c.panel()->input().feed_m_s, 0.02, 1e-12);
  c.press(Qt::Key_A);
  EXPECT_GT(c.panel()->input().yaw_rad_per_m, 0.0);
  ASSERT_TRUE(waitFor([&] { return c.steer().feed_ref_m > c.steer().feed_begin_m + 0.03; }, 10))
      << "feed " << c.steer().feed_ref_m;
  EXPECT_NEAR(c.steer().applied.yaw_rad_per_m, c.panel()->input().yaw_rad_per_m, 1e-12);
  EXPECT_GT(c.steer().grown_m, 0.02);
  EXPECT_GT(c.snap().desired_rad.cwiseAbs().maxCoeff(), 0.1 * std::numbers::pi / 180);  // the tip turned

  // Space let go with W still down: the feed brakes to rest and stays there.
  c.release(Qt::Key_Space);
  EXPECT_EQ(c.panel()->input().feed_m_s, 0.0);
  ASSERT_TRUE(waitFor([&] { return c.steer().feed_speed_m_s == 0.0; }, 2));
  const double rest = c.steer().feed_ref_m;
  QTest::qWait(600);
  EXPECT_EQ(c.steer().feed_ref_m, rest);
  EXPECT_FALSE(c.steer().input_timed_out);
  c.release(Qt::Key_W);
  c.release(Qt::Key_A);

  // Esc is E-STOP whatever is held; steering ends and the keys are given back.
  c.press(Qt::Key_Space);
  c.press(Qt::Key_W);
  QTest::qWait(300);
  QTest::keyClick(&c.window, Qt::Key_Escape);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kEStopped; }, 2));
  ASSERT_TRUE(waitFor([&] { return !c.steer().active; }, 2));
  EXPECT_STREQ(c.steer().end_cause.data(), "E-STOP");
  EXPECT_FALSE(c.panel()->keys()->armed());
  c.release(Qt::Key_W);
  c.release(Qt::Key_Space);
}

TEST(ConsoleSteering, BeginIsOfferedOnlyWhileRunningAndEndReleasesFirst) {
  Console c;
  auto* begin = c.button("steerBegin");
  auto* end = c.button("steerEnd");
  ASSERT_NE(begin, nullptr);
  ASSERT_NE(end, nullptr);
  QTest::qWait(300);
  EXPECT_FALSE(begin->isEnabled());
  EXPECT_TRUE(c.panel()->stateText().contains("not running")) << c.panel()->stateText().toStdString();
  c.enableAndStart();
  ASSERT_TRUE(waitFor([&] { return begin->isEnabled(); }, 5));
  c.click("steerBegin");
  ASSERT_TRUE(waitFor([&] { return end->isEnabled(); }, 5));
  c.press(Qt::Key_Space);
  c.press(Qt::Key_W);
  ASSERT_TRUE(waitFor([&] { return c.steer().feed_speed_m_s > 0.019; }, 5));
  // End while feeding: the keys are let go, the feed brakes, steering ends at rest.
  c.click("steerEnd");
  ASSERT_TRUE(waitFor([&] { return !c.steer().active; }, 3));
  EXPECT_EQ(c.steer().feed_speed_m_s, 0.0);
  EXPECT_STREQ(c.steer().end_cause.data(), "operator: end");
  EXPECT_FALSE(c.panel()->keys()->armed());
  c.release(Qt::Key_W);
  c.release(Qt::Key_Space);
  EXPECT_EQ(c.snap().state, runtime::State::kRunning);
}

}  // namespace
}  // namespace cdhm::console
