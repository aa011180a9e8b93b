// The console and the state observer (issue 30), offscreen: the real MainWindow on a real Session
// whose simulated arm touches a sphere nothing else knows (the console's --sim-hidden). The
// operator pretensions, starts and steps joint 1 into it: the arm holds, the event log names the
// link and the force, the status bar's indicator says what held the arm, the 3D view marks the link
// with an arrow, and the gauges show each cable's estimated tension against the simulated truth.
// Start again clears the indicator's hold. The scene's arrow and the gauges' tension bars also on
// their own, from a snapshot.

#include <gtest/gtest.h>

#include <QRegularExpression>
#include <cmath>
#include <numbers>
#include <tuple>

#include "core/env/environment.h"
#include "core/sim/simulated_arm_factory.h"
#include "main_window.h"
#include "tests/support/console_window.h"
#include "tests/support/qt_wait.h"
#include "tests/support/test_arm.h"
#include "widgets/arm_scene.h"
#include "widgets/arm_view_widget.h"
#include "widgets/cable_gauge_widget.h"
#include "widgets/event_log_widget.h"
#include "widgets/observer_indicator.h"

namespace cdhm::console {
namespace {

using test::waitFor;

// The observer test's rock (tests/core/observer/observer_sim_test.cpp): joint 1's 10° step swings
// link 6 into it.
std::shared_ptr<const env::Environment> hiddenRock() {
  auto hidden = std::make_shared<env::Environment>();
  hidden->name = "hidden";
  env::Solid rock;
  rock.name = "rock";
  rock.shape = env::Solid::Shape::kSphere;
  rock.center_m = Eigen::Vector3d(1.035, 0.156, 0.0);
  rock.radius_m = 0.03;
  hidden->solids.push_back(rock);
  return hidden;
}

TEST(ConsoleObserver, AHiddenRockHoldsTheArmAndTheConsoleShowsTheLinkTheForceAndTheStop) {
  test::ConsoleWindow c(test::defaultArm(), sim::simulatedArmFactory(env::physicsEnvironment(nullptr, hiddenRock())));
  c.start();
  auto* indicator = c.window.findChild<widgets::ObserverIndicator*>("observerIndicator");
  ASSERT_NE(indicator, nullptr);
  EXPECT_EQ(indicator->level(), widgets::ObserverIndicator::Level::kWaiting);
  c.click("pretension");
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kReady; }, 20));
  c.click("start");
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kRunning && c.snap().observer.valid; }, 10));
  ASSERT_TRUE(waitFor([&] { return indicator->level() == widgets::ObserverIndicator::Level::kQuiet; }, 5))
      << indicator->text().toStdString();

  // The gauges' estimated tensions, against the simulated arm's truth at rest.
  widgets::CableGaugeWidget* gauges = c.window.gauges();
  gauges->setShow(widgets::CableGaugeWidget::Show::kTension);
  QTest::qWait(300);
  for (int j = 0; j < test::defaultArm().cables(); ++j) {
    EXPECT_NEAR(gauges->estimatedTension(j), c.snap().tension_N[j], 5.0) << "cable " << j + 1;
    EXPECT_EQ(gauges->barText(j), QString::number(std::lround(gauges->estimatedTension(j))));
  }
  EXPECT_TRUE(gauges->summaryText().startsWith("Estimated tension (observer)")) << gauges->summaryText().toStdString();
  EXPECT_TRUE(gauges->toolTipText(0).contains("Estimated tension (observer)"));

  Eigen::VectorXd targets = Eigen::VectorXd::Zero(test::defaultArm().angles());
  targets[0] = 10 * std::numbers::pi / 180;
  c.session.setTargets(targets);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kHolding; }, 15));
  const QStringList log = c.window.eventLog()->entries();
  // The observer's event (the transition's line comes before it, in the same refresh).
  const QStringList contact = log.filter("unexpected contact on link").filter("; the arm holds");
  ASSERT_FALSE(contact.isEmpty()) << log.join("\n").toStdString();
  EXPECT_TRUE(contact.first().contains(" N, direction (")) << contact.first().toStdString();
  // The link within ±1 of the rock's (6) and the transition's cause, both in the log.
  const QRegularExpression link_re("unexpected contact on link (\\d+)");
  const int link = link_re.match(contact.first()).captured(1).toInt();
  EXPECT_NEAR(link, 6, 1) << contact.first().toStdString();
  EXPECT_FALSE(log.filter("→ Holding (unexpected contact on link").isEmpty()) << log.join("\n").toStdString();
  ASSERT_TRUE(waitFor([&] { return indicator->level() == widgets::ObserverIndicator::Level::kAlarm; }, 2));
  EXPECT_TRUE(indicator->text().contains(QString("unexpected contact, link %1").arg(link))) << indicator->text().toStdString();
  // The rock still pushes on the held arm: the snapshot and the 3D view show the contact.
  ASSERT_TRUE(waitFor([&] { return c.snap().observer.contact_link > 0; }, 2));
  EXPECT_NEAR(c.snap().observer.contact_link, 6, 1);
  EXPECT_FALSE(c.snap().observer.contact_expected);
  if (widgets::ArmViewWidget* view = c.window.armView()) {
    ASSERT_TRUE(waitFor([&] { return view->scene().contact().link > 0; }, 2));
    const auto [tail, head] = view->scene().contactArrow();
    EXPECT_GE((head - tail).norm(), widgets::ArmScene::kArrowMin_m);
    // The rock is at +y of the link: the force on the link points to −y, the arrow comes from +y.
    EXPECT_GT(tail.y(), head.y());
  }

  // Start again (the operator has seen it): the hold is cleared from the indicator.
  c.click("start");
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kRunning; }, 5));
  ASSERT_TRUE(waitFor([&] { return !indicator->text().contains("held at"); }, 2)) << indicator->text().toStdString();
}

TEST(ConsoleObserver, TheScenesArrowEndsOnTheLinksSideAlongTheForceAndGrowsWithIt) {
  const model::ArmModel& arm = test::defaultArm();
  widgets::ArmScene scene(arm);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(arm.angles());
  scene.update(zero, zero, 0.0, Eigen::VectorXd::Zero(arm.cables()), 0.002, 0);
  const std::size_t plain = scene.triangles().size();
  EXPECT_EQ(scene.contactArrow().first, scene.contactArrow().second);  // no contact: no arrow
  const Eigen::Vector3d point(0.7, 0, 0);
  scene.setContact({6, point, Eigen::Vector3d(0, -1, 0), 8.0, false});
  scene.update(zero, zero, 0.0, Eigen::VectorXd::Zero(arm.cables()), 0.002, 0);
  EXPECT_GT(scene.triangles().size(), plain);
  auto [tail, head] = scene.contactArrow();
  EXPECT_NEAR((head - point).norm(), arm.links.tube_outer_radius_m, 1e-12);
  EXPECT_NEAR((head - tail).norm(), 0.12, 1e-12);  // 15 mm per N
  EXPECT_NEAR((head - tail).normalized().dot(Eigen::Vector3d(0, -1, 0)), 1.0, 1e-12);
  scene.setContact({6, point, Eigen::Vector3d(0, -1, 0), 100.0, true});
  std::tie(tail, head) = scene.contactArrow();
  EXPECT_NEAR((head - tail).norm(), widgets::ArmScene::kArrowMax_m, 1e-12);
  scene.setContact({6, point, Eigen::Vector3d(0, -1, 0), 1.0, true});
  std::tie(tail, head) = scene.contactArrow();
  EXPECT_NEAR((head - tail).norm(), widgets::ArmScene::kArrowMin_m, 1e-12);
}

TEST(ConsoleObserver, TheGaugesTensionBarsShowTheEstimateAndNothingBeforeTheLatch) {
  const model::ArmModel& arm = test::defaultArm();
  widgets::CableGaugeWidget gauges(arm);
  gauges.setShow(widgets::CableGaugeWidget::Show::kTension);
  runtime::ArmSnapshot s(arm);
  gauges.showSnapshot(s);
  EXPECT_TRUE(std::isnan(gauges.estimatedTension(0)));
  EXPECT_EQ(gauges.barText(0), QString("–"));
  EXPECT_TRUE(gauges.summaryText().startsWith("Estimated tension: none yet")) << gauges.summaryText().toStdString();
  s.observer.valid = true;
  for (int j = 0; j < arm.cables(); ++j) s.observer.tension_N[j] = 40.0 + j;
  s.observer.tension_N[13] = 0.0;  // a broken cable: 0 N
  gauges.showSnapshot(s);
  EXPECT_EQ(gauges.barText(0), QString("40"));
  EXPECT_EQ(gauges.barText(13), QString("0"));
  const QString summary = gauges.summaryText();
  EXPECT_TRUE(summary.contains("least cable 14 0.0 N")) << summary.toStdString();
  EXPECT_TRUE(summary.contains(QString("most cable %1 %2.0 N").arg(arm.cables()).arg(40 + arm.cables() - 1))) << summary.toStdString();
  gauges.setShow(widgets::CableGaugeWidget::Show::kElongation);
  EXPECT_EQ(gauges.barText(0), QString("0.0"));  // ε − ε_d of the zero snapshot: back to mm
}

}  // namespace
}  // namespace cdhm::console
