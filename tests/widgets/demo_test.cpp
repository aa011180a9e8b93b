// The demo mode (--demo) on the real MainWindow and Session (simulated arm, real time), offscreen:
// it pretensions, runs, and the arm moves within the first experiment's stage. Budgets are counted
// in control cycles (the loop's time), not in wall-clock seconds; a generous wall-clock timeout
// only keeps a broken run from hanging.

#include <gtest/gtest.h>

#include <QElapsedTimer>
#include <QLabel>
#include <QTest>
#include <cmath>
#include <functional>
#include <numbers>

#include "demo.h"
#include "main_window.h"
#include "tests/support/test_arm.h"
#include "tests/support/qt_wait.h"
#include "core/sim/simulated_arm_factory.h"

namespace cdhm::console {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

using test::waitFor;

TEST(Demo, PretensionsThenTheFirstExperimentMovesTheArm) {
  const model::ArmModel& arm = test::defaultArm();
  session::Session session(arm, sim::simulatedArmFactory());
  MainWindow window(session);
  window.show();
  std::string error;
  ASSERT_TRUE(session.start(error)) << error;
  Demo demo(session, window);
  demo.start();
  auto* caption = window.findChild<QLabel*>("caption");
  ASSERT_NE(caption, nullptr);
  EXPECT_EQ(demo.stage(), 0);
  EXPECT_TRUE(caption->text().startsWith("Demo 1/5")) << caption->text().toStdString();
  EXPECT_FALSE(caption->isHidden());
  const auto& snap = [&]() -> const runtime::ArmSnapshot& { return session.snapshot(); };
  ASSERT_TRUE(waitFor([&] { return snap().sequence > 0; }, 30));
  const double alpha1_at_start = snap().angles_rad[0];

  // Stage 1 (3 s of pretension) then stage 2: α1 0→10° (Fig. 10b) for 6 s. By the end of that
  // stage, 9 s of the loop's time, the arm must be running with α1 well on its way.
  const auto cycles_of = [&](double s) { return static_cast<std::uint64_t>(std::ceil(s * arm.controller.rate_hz)); };
  const std::uint64_t budget = cycles_of(9.0);
  const bool moved_or_out_of_budget =
      waitFor([&] { return snap().angles_rad[0] > 5 * kDeg || snap().loop.cycles > budget; }, 120);
  ASSERT_TRUE(moved_or_out_of_budget) << "the loop did not run " << budget << " cycles in 120 s";
  EXPECT_GT(snap().angles_rad[0], 5 * kDeg) << "α1 = " << snap().angles_rad[0] / kDeg << "° after " << snap().loop.cycles
                                             << " cycles (started at " << alpha1_at_start / kDeg << "°)";
  EXPECT_LE(snap().loop.cycles, budget);
  EXPECT_EQ(snap().state, runtime::State::kRunning) << runtime::stateName(snap().state);
  EXPECT_NEAR(snap().desired_rad[0], 10 * kDeg, 1e-9);
  EXPECT_EQ(demo.stage(), 1);
  EXPECT_TRUE(caption->text().startsWith("Demo 2/5")) << caption->text().toStdString();
  // The stage is not left early: it began at ≥ 3 s of loop time and lasts 6 s.
  EXPECT_GE(snap().t_s, 3.0);

  // Stopped: the caption goes and no further stage starts, however long the loop runs.
  demo.stop();
  EXPECT_FALSE(demo.running());
  EXPECT_TRUE(caption->isHidden());
  const std::uint64_t stopped_at = snap().loop.cycles;
  ASSERT_TRUE(waitFor([&] { return snap().loop.cycles > stopped_at + cycles_of(7.0); }, 60));
  EXPECT_EQ(demo.stage(), 1);
  EXPECT_TRUE(caption->isHidden());
}

}  // namespace
}  // namespace cdhm::console
