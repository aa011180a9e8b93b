// The console's replay (File → Open recording…): a recording made in the test on the live
// simulated arm, opened, scrubbed to a time: the gauges, the charts and (on a display) the 3D view
// show that recorded cycle, not the live arm; play at 4×; back to the live arm.

#include <gtest/gtest.h>

#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QElapsedTimer>
#include <QPushButton>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>
#include <functional>
#include <numbers>

#include "main_window.h"
#include "replay_mode.h"
#include "tests/support/test_arm.h"
#include "widgets/arm_scene.h"
#include "widgets/arm_view_widget.h"
#include "widgets/cable_gauge_widget.h"
#include "widgets/controller_panel.h"
#include "widgets/joint_target_panel.h"
#include "widgets/live_chart_widget.h"
#include "widgets/operation_panel.h"
#include "widgets/replay_bar.h"
#include "widgets/trajectory_panel.h"
#include "tests/support/console_window.h"
#include "tests/support/qt_wait.h"
#include "core/sim/simulated_arm_factory.h"

namespace cdhm::console {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

using test::waitFor;

// The live console on the simulated arm, running, and a recording of joint 1 stepping over 260
// control cycles (2.6 s of control time, however long an instrumented build takes for them).
struct Replaying : test::ConsoleWindow {
  Replaying() : ConsoleWindow(test::defaultArm(), sim::simulatedArmFactory()) {
    start();
    enableAndStart();
    std::string error;
    dir = tmp.path() + "/rec";
    EXPECT_TRUE(session.startRecording(dir.toStdString(), error)) << error;
    Eigen::VectorXd t = Eigen::VectorXd::Zero(session.model().angles());
    t[0] = 6 * kDeg;
    session.setTargets(t);
    // 260 cycles of the loop from here.
    const std::uint64_t from = session.snapshot().loop.cycles;
    EXPECT_TRUE(waitFor([&] { return session.snapshot().loop.cycles >= from + 260; }, 60));
    session.stopRecording();
  }
  QTemporaryDir tmp;
  QString dir;
};

TEST(ConsoleReplay, ScrubbingToATimeShowsThatRecordedCycleInTheGaugesAndCharts) {
  Replaying c;
  ReplayMode* replay = c.window.replay();
  ASSERT_NE(replay, nullptr);
  EXPECT_FALSE(replay->bar()->isVisible());
  QString error;
  ASSERT_TRUE(replay->open(c.dir, error)) << error.toStdString();
  EXPECT_TRUE(replay->active());
  EXPECT_TRUE(replay->bar()->isVisible());
  const record::Recording& rec = replay->source().recording();
  // The scrubbing below needs 1.5 s of rows; the recording spans at least 260 loop cycles.
  ASSERT_GT(rec.rows.size(), 200u);

  // The operator drags the slider to 1.20 s.
  replay->bar()->slider()->setValue(120);
  const std::size_t k = replay->source().row();
  const record::RecordedCycle& row = rec.rows[k];
  EXPECT_LE(row.t_s - rec.rows.front().t_s, 1.20 + 1e-9);
  EXPECT_GT(rec.rows[k + 1].t_s - rec.rows.front().t_s, 1.20 - 1e-9);
  EXPECT_TRUE(replay->bar()->timeText().startsWith("1."))
      << replay->bar()->timeText().toStdString();
  EXPECT_TRUE(replay->bar()->timeText().endsWith("Running"))
      << replay->bar()->timeText().toStdString();
  // The joint is moving then: that row differs from the live arm's present (settled) one.
  widgets::CableGaugeWidget* gauges = c.window.gauges();
  const double band = 0.002;
  gauges->setSafeBand(band);
  auto showsRow = [&](const record::RecordedCycle& r) {
    for (int j = 0; j < c.session.model().cables(); ++j) {
      if (gauges->roleLetter(j) !=
          (r.roles[j] == control::CableRole::kPuller ? QChar('P') : QChar('F')))
        return false;
      if (gauges->gaugeColor(j) !=
          widgets::elongationColor(r.eps_m[j], c.session.model().controller.eps_desired_m, band))
        return false;
    }
    return true;
  };
  EXPECT_TRUE(showsRow(row));
  // The live arm keeps running, but its snapshots no longer reach the panels that show the replay.
  QTest::qWait(300);
  EXPECT_EQ(replay->source().row(), k);
  EXPECT_TRUE(showsRow(row)) << "the gauges still show the recorded cycle";
  // The charts hold the recorded history up to that cycle.
  widgets::LiveChartWidget* chart = c.window.chart();
  EXPECT_EQ(chart->sampleCount(), static_cast<int>(k + 1));
  // The 3D view (only with OpenGL: offscreen it is a placeholder) shows the recorded pose.
  if (widgets::ArmViewWidget* view = c.window.armView()) {
    EXPECT_LT((view->scene().tip() - row.tip_m).norm(), 1e-6);
  }

  // Play at 4× from 0.2 s: 0.4 s of wall time is about 1.6 s of the recording.
  replay->bar()->slider()->setValue(20);
  replay->bar()->speedBox()->setCurrentIndex(4);
  EXPECT_EQ(replay->source().speed(), 4.0);
  const double from = replay->source().position();
  QTest::mouseClick(replay->bar()->playButton(), Qt::LeftButton);
  EXPECT_TRUE(replay->source().playing());
  EXPECT_EQ(replay->bar()->playButton()->text(), "Pause");
  QTest::qWait(400);
  const double played = replay->source().position() - from;
  EXPECT_GT(played, 0.8) << "at 4× for 0.4 s";
  EXPECT_LT(played, 3.0);
  EXPECT_TRUE(waitFor([&] { return !replay->source().playing(); }, 5)) << "it stops at the end";
  EXPECT_EQ(replay->source().row(), rec.rows.size() - 1);
  EXPECT_TRUE(showsRow(rec.rows.back()));
  EXPECT_EQ(replay->bar()->playButton()->text(), "Play");

  // Back to the live arm: the panels follow the session again.
  QTest::mouseClick(replay->bar()->liveButton(), Qt::LeftButton);
  EXPECT_FALSE(replay->active());
  EXPECT_FALSE(replay->bar()->isVisible());
  ASSERT_TRUE(waitFor([&] { return chart->sampleCount() > 0; }, 3));
  const std::uint64_t seen = c.session.snapshot().sequence;
  ASSERT_TRUE(waitFor([&] { return c.session.snapshot().sequence > seen; }, 3));
  for (int j = 0; j < c.session.model().cables(); ++j)
    EXPECT_EQ(gauges->gaugeColor(j),
              widgets::elongationColor(c.session.snapshot().eps_m[j],
                                       c.session.model().controller.eps_desired_m, band));
}

TEST(ConsoleReplay, ShowsItsModeOnEveryPanelAndHoldsTheLiveArm) {
  Replaying c;
  ASSERT_EQ(c.session.snapshot().state, runtime::State::kRunning);
  QString error;
  ASSERT_TRUE(c.window.replay()->open(c.dir, error)) << error.toStdString();
  // The live arm is held, and the panels that command it wait (E-STOP stays).
  ASSERT_TRUE(waitFor([&] { return c.session.snapshot().state == runtime::State::kHolding; }, 5));
  QTest::qWait(100);
  for (const char* name : {"start", "hold", "pretension", "enable", "acknowledge"})
    EXPECT_FALSE(c.window.operation()->button(name)->isEnabled()) << name;
  EXPECT_TRUE(c.window.operation()->button("estop")->isEnabled());
  EXPECT_FALSE(c.window.targets()->isEnabled());
  EXPECT_FALSE(c.window.controllerPanel()->isEnabled());
  EXPECT_FALSE(c.window.trajectoryPanel()->isEnabled());
  // A banner over the view, and every dock's title says what it shows.
  auto* banner = c.window.findChild<QLabel*>("replayBanner");
  ASSERT_NE(banner, nullptr);
  EXPECT_FALSE(banner->isHidden());
  EXPECT_TRUE(banner->text().contains("REPLAY of rec")) << banner->text().toStdString();
  for (QDockWidget* d : c.window.findChildren<QDockWidget*>())
    EXPECT_TRUE(d->windowTitle().contains("REPLAY") || d->windowTitle().contains("live arm held")) << d->windowTitle().toStdString();
  // The chart's time axis is the recording's.
  EXPECT_TRUE(c.window.chart()->recordingTime());
  // Back to live: all of it goes; the arm stays held until the operator starts it.
  QTest::mouseClick(c.window.replay()->bar()->liveButton(), Qt::LeftButton);
  EXPECT_TRUE(banner->isHidden());
  EXPECT_FALSE(c.window.chart()->recordingTime());
  EXPECT_TRUE(c.window.targets()->isEnabled());
  for (QDockWidget* d : c.window.findChildren<QDockWidget*>()) EXPECT_FALSE(d->windowTitle().contains("REPLAY"));
  QTest::qWait(200);
  EXPECT_EQ(c.session.snapshot().state, runtime::State::kHolding);
  EXPECT_TRUE(c.window.operation()->button("start")->isEnabled());
}

// File → Open MCAP recording…: the console's own recording.mcap replays the same cycles as its CSV.
TEST(ConsoleReplay, TheRecordingsMcapFileReplaysTheSameCycles) {
  Replaying c;
  QString error;
  ASSERT_TRUE(c.window.replay()->open(c.dir, error)) << error.toStdString();
  const record::Recording csv = c.window.replay()->source().recording();
  c.window.replay()->backToLive();
  ASSERT_TRUE(c.window.replay()->open(c.dir + "/recording.mcap", error)) << error.toStdString();
  const record::Recording& mcap = c.window.replay()->source().recording();
  EXPECT_FALSE(mcap.exact);
  ASSERT_EQ(mcap.rows.size(), csv.rows.size());
  for (std::size_t k = 0; k < csv.rows.size(); k += 17) {
    EXPECT_EQ(mcap.rows[k].cycle, csv.rows[k].cycle);
    EXPECT_EQ(mcap.rows[k].state, csv.rows[k].state);
    for (int j = 0; j < c.session.model().cables(); ++j) EXPECT_NEAR(mcap.rows[k].eps_m[j], csv.rows[k].eps_m[j], 1e-9);
  }
  EXPECT_TRUE(c.window.replay()->bar()->isVisible());
  EXPECT_EQ(c.window.replay()->recordingName(), "recording.mcap");
}

TEST(ConsoleReplay, ARecordingThatDoesNotLoadLeavesTheConsoleLive) {
  session::Session session(test::defaultArm(), sim::simulatedArmFactory());
  MainWindow window(session);
  QTemporaryDir tmp;
  QString error;
  EXPECT_FALSE(window.replay()->open(tmp.path() + "/none", error));
  EXPECT_TRUE(error.contains("no such directory")) << error.toStdString();
  EXPECT_FALSE(window.replay()->active());
  EXPECT_FALSE(window.replay()->bar()->isVisible());
}

TEST(ConsoleReplay, ShowsTheRecordedPoseInThe3DViewOnDisplay) {
  const QString reason = widgets::ArmViewWidget::unavailableReason();
  if (!reason.isEmpty() && qEnvironmentVariableIsSet("CDHM_REQUIRE_GL"))
    FAIL() << reason.toStdString();
  if (!reason.isEmpty()) GTEST_SKIP() << reason.toStdString();
  Replaying c;
  ASSERT_NE(c.window.armView(), nullptr);
  QString error;
  ASSERT_TRUE(c.window.replay()->open(c.dir, error)) << error.toStdString();
  c.window.replay()->bar()->slider()->setValue(80);
  const record::RecordedCycle& row =
      c.window.replay()->source().recording().rows[c.window.replay()->source().row()];
  QTest::qWait(300);  // the live arm keeps sending snapshots meanwhile
  EXPECT_LT((c.window.armView()->scene().tip() - row.tip_m).norm(), 1e-6);
  const std::vector<Eigen::Vector3d>& centres = c.window.armView()->scene().jointCenters();
  model::ArmPose pose;
  pose.resize(c.session.model().joints());
  model::forwardKinematics(c.session.model(), row.angles_rad, row.feed_m, pose);
  for (std::size_t i = 0; i < centres.size(); ++i)
    EXPECT_LT((centres[i] - pose.joint_center[i]).norm(), 1e-9) << "joint " << i + 1;
}

}  // namespace
}  // namespace cdhm::console
