// The console as the operator uses it: the real MainWindow on a real Session (simulated arm, the
// control thread running in real time), offscreen.

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QPushButton>
#include <QTest>
#include <cstdio>
#include <functional>
#include <numbers>

#include "core/sim/simulated_arm_factory.h"
#include "main_window.h"
#include "tests/support/faulty_arm.h"
#include "tests/support/console_window.h"
#include "tests/support/qt_wait.h"
#include "tests/support/realtime_canary.h"
#include "tests/support/test_arm.h"
#include "widgets/cable_gauge_widget.h"
#include "widgets/controller_panel.h"
#include "widgets/event_log_widget.h"
#include "widgets/joint_target_panel.h"
#include "widgets/live_chart_widget.h"
#include "widgets/operation_panel.h"
#include "widgets/trajectory_panel.h"

namespace cdhm::console {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
using K = runtime::Command::Kind;

using test::waitFor;

struct Console : test::ConsoleWindow {
  explicit Console(hw::ArmFactory factory = sim::simulatedArmFactory())
      : ConsoleWindow(test::defaultArm(), std::move(factory)) {
    start();
  }
};

TEST(Console, APathPresetFeedsTheArmAndThePanelShowsProgressAndDeviation) {
  Console c;
  widgets::TrajectoryPanel* panel = c.window.trajectoryPanel();
  ASSERT_NE(panel, nullptr);
  ASSERT_TRUE(waitFor([&] { return c.window.operation()->button("enable")->isEnabled(); }, 5));
  QTest::mouseClick(c.window.operation()->button("enable"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kReady; }, 5));
  QTest::mouseClick(c.window.operation()->button("start"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kRunning; }, 5));
  panel->setFeedSpeed(0.05);
  ASSERT_TRUE(panel->selectPreset("paper-like")) << panel->statusText().toStdString();
  ASSERT_TRUE(waitFor([&] { return c.snap().path.loaded; }, 5)) << "the checked path reaches the control thread";
  // The arm bent 4° at joint 1 (the operator's target), away from the path's first pose: a start
  // here is refused with the joint that is off, and "Move to start" takes it to the first pose.
  Eigen::VectorXd bent = panel->firstPose();
  bent[0] += 4 * kDeg;
  c.session.setTargets(bent);
  ASSERT_TRUE(waitFor([&] { return std::abs(c.snap().angles_rad[0] - bent[0]) < 0.5 * kDeg; }, 30))
      << "J1 α at " << c.snap().angles_rad[0] / kDeg << "°";
  // The panel enables Start at its next refresh from the snapshot (a click on a disabled button
  // does nothing).
  ASSERT_TRUE(waitFor([&] { return panel->findChild<QPushButton*>("pathStart")->isEnabled(); }, 15));
  QTest::mouseClick(panel->findChild<QPushButton*>("pathStart"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().path.refusals > 0; }, 15))
      << "state " << runtime::stateName(c.snap().state) << ", " << c.snap().stale_commands
      << " stale commands, phase " << planning::pathPhaseName(c.snap().path.phase) << ", fault "
      << c.snap().fault.text.data();
  ASSERT_TRUE(waitFor([&] { return panel->statusText().contains("move the arm there first"); }, 15))
      << panel->statusText().toStdString();
  QTest::mouseClick(panel->findChild<QPushButton*>("pathToStart"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return (c.snap().angles_rad - panel->firstPose()).cwiseAbs().maxCoeff() < 0.2 * kDeg; }, 15));
  QTest::mouseClick(panel->findChild<QPushButton*>("pathStart"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return panel->progressPercent() > 5.0; }, 15))
      << panel->statusText().toStdString() << " / phase " << planning::pathPhaseName(c.snap().path.phase);
  EXPECT_EQ(c.snap().path.phase, planning::PathPhase::kFeedingIn);
  EXPECT_GT(c.snap().feed_m, 0.03);  // the linear actuator moves with the path
  EXPECT_TRUE(panel->statusText().contains("Feeding in")) << panel->statusText().toStdString();
  EXPECT_TRUE(panel->deviationText().contains("worst joint centre")) << panel->deviationText().toStdString();
  const double first = panel->progressPercent();
  ASSERT_TRUE(waitFor([&] { return panel->progressPercent() > first + 2.0; }, 10)) << "progress goes on";
  EXPECT_LT(c.snap().path.tip_error_m, 0.02);
  // Pause from the panel: the feed reference stops.
  QTest::mouseClick(panel->findChild<QPushButton*>("pathPause"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().path.phase == planning::PathPhase::kPaused; }, 5));
  // In control cycles (a slow or instrumented build runs fewer a second, and the path advances a
  // period a cycle): the feed brakes from 50 mm/s at 0.2 m/s² in 25 cycles; 50 cycles after the
  // pause it stands, and 30 cycles later too.
  const std::uint64_t paused_at = c.snap().loop.cycles;
  ASSERT_TRUE(waitFor([&] { return c.snap().loop.cycles > paused_at + 50; }, 30));
  const double held = c.snap().path.feed_ref_m;
  const std::uint64_t held_at = c.snap().loop.cycles;
  ASSERT_TRUE(waitFor([&] { return c.snap().loop.cycles > held_at + 30; }, 30));
  EXPECT_EQ(c.snap().path.feed_ref_m, held);
}

TEST(Console, TargetSetInThePanelMovesTheSimulatedArmAndTheDisplaysFollow) {
  Console c;
  // A gentle, stable law for this check: angle-only at k_θ = 3/s (docs/control.md).
  model::ControllerParams p = test::defaultArm().controller;
  p.type = model::ControllerType::kAngleOnly;
  p.k_theta_per_s = 3;
  c.window.controllerPanel()->setParams(p);
  c.window.controllerPanel()->apply();
  ASSERT_TRUE(waitFor([&] { return c.window.operation()->button("enable")->isEnabled(); }, 5));
  QTest::mouseClick(c.window.operation()->button("enable"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kReady; }, 5));
  QTest::mouseClick(c.window.operation()->button("start"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kRunning; }, 5));
  c.window.targets()->spinBox(2, model::Axis::kAlpha)->setValue(3.0);
  QTest::mouseClick(c.window.targets()->findChild<QPushButton*>("applyTargets"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return std::abs(c.snap().angles_rad[2] - 3 * kDeg) < 0.3 * kDeg; }, 15))
      << "α2 = " << c.snap().angles_rad[2] / kDeg;
  EXPECT_NEAR(c.snap().desired_rad[2], 3 * kDeg, 1e-12);
  // The chart of joint 2 shows it, and the gauges show this snapshot's roles.
  c.window.chart()->selectJoint(2);
  QTest::qWait(100);
  c.window.chart()->refresh();
  ASSERT_FALSE(c.window.chart()->seriesPoints(1).isEmpty());
  EXPECT_NEAR(c.window.chart()->seriesPoints(0).back().y(), 3.0, 1e-6);
  EXPECT_NEAR(c.window.chart()->seriesPoints(1).back().y(), 3.0, 0.5);
  const runtime::ArmSnapshot& s = c.snap();
  for (int j = 0; j < 36; ++j)
    EXPECT_EQ(c.window.gauges()->roleLetter(j), s.roles[j] == control::CableRole::kPuller ? QChar('P') : QChar('F'));
}

TEST(Console, EStopFromTheKeyboardHoldsTheArmWithinOneCycle) {
  Console c;
  c.session.post(runtime::Command::of(K::kLatch));
  c.session.post(runtime::Command::of(K::kStart));
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kRunning; }, 5));
  // Focus in a spin box, as an operator typing a target would have it.
  QApplication::setActiveWindow(&c.window);
  QDoubleSpinBox* focus = c.window.targets()->spinBox(1, model::Axis::kAlpha);
  focus->setFocus();
  const std::uint64_t before = c.snap().loop.cycles;
  QTest::keyClick(focus, Qt::Key_Escape);
  // The next cycle that starts after the key takes the e-stop: within one cycle of the press.
  ASSERT_TRUE(waitFor([&] { return c.snap().loop.cycles >= before + 3; }, 5));
  EXPECT_EQ(c.snap().state, runtime::State::kEStopped);
  EXPECT_TRUE(c.window.operation()->bannerText().contains("E-STOP"));
  EXPECT_TRUE(c.window.eventLog()->entries().join('\n').contains("E-stopped"));
}

TEST(Console, AFaultShowsTheBannerAndBlocksMotionUntilAcknowledged) {
  test::FaultyArm* arm = nullptr;
  Console c([&arm](const model::ArmModel& m) {
    auto a = std::make_unique<test::FaultyArm>(m);
    arm = a.get();
    return a;
  });
  c.session.post(runtime::Command::of(K::kLatch));
  c.session.post(runtime::Command::of(K::kStart));
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kRunning; }, 5));
  arm->injectFault(5, 1, "feedback of drive 5 missing for 3 cycles");
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kFault; }, 5));
  QTest::qWait(100);
  const QString banner = c.window.operation()->bannerText();
  EXPECT_TRUE(banner.contains("node 5")) << banner.toStdString();
  EXPECT_TRUE(banner.contains("bus 1"));
  EXPECT_TRUE(banner.contains("feedback of drive 5 missing"));
  EXPECT_FALSE(c.window.operation()->button("start")->isEnabled());
  // Motion is refused while faulted, whatever is asked.
  c.session.post(runtime::Command::of(K::kStart));
  QTest::qWait(200);
  EXPECT_EQ(c.snap().state, runtime::State::kFault);
  QTest::mouseClick(c.window.operation()->button("acknowledge"), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kReady; }, 5));
  EXPECT_TRUE(c.window.operation()->bannerText().isEmpty());
}

TEST(Console, SettingsPersistAcrossARestart) {
  {
    Console c;
    c.window.chart()->setWindowSeconds(60);
    c.window.chart()->setMode(widgets::LiveChartWidget::Mode::kTip);
    c.window.findChild<QDockWidget*>("dockLog")->hide();
    c.window.close();  // saves, as an operator closing the console would
  }
  Console again;
  EXPECT_EQ(again.window.chart()->windowSeconds(), 60);
  EXPECT_EQ(again.window.chart()->mode(), widgets::LiveChartWidget::Mode::kTip);
  EXPECT_TRUE(again.window.findChild<QDockWidget*>("dockLog")->isHidden());
  again.window.restoreDefaultLayout();
  EXPECT_FALSE(again.window.findChild<QDockWidget*>("dockLog")->isHidden());
}

TEST(Console, TheGuiNeverBlocksTheLoopAtFullRefresh) {
  // The machine's own wake-up latency over the loop's whole life (its timing window holds every
  // cycle since the start): realtime_canary.h.
  test::RealtimeCanary canary;
  Console c;
  c.session.post(runtime::Command::of(K::kLatch));
  c.session.post(runtime::Command::of(K::kStart));
  ASSERT_TRUE(c.window.targets()->startPreset("sine"));
  QTest::qWait(3000);  // every panel refreshing, the generator sending targets at 50 Hz
  const test::RealtimeCanary::Figures machine = canary.stop();
  const runtime::LoopStats& l = c.snap().loop;
  EXPECT_GT(l.cycles, 250u);
  std::printf("[ timing ] loop p99 jitter %.0f µs (real-time priority: %s); a thread doing nothing "
              "at a higher priority: p99 %.0f µs, worst %.0f µs late\n",
              l.jitter_p99_s * 1e6, l.realtime_priority ? "yes" : "no", machine.p99_late_s * 1e6,
              machine.max_late_s * 1e6);
  // Judged where the machine keeps the bar itself (realtime_canary.h); a VM that takes the CPU away
  // for milliseconds delays the canary too, and no GUI of ours is the cause.
  if (machine.realtime && machine.p99_late_s > 0.5e-3)
    GTEST_SKIP() << "this machine wakes a real-time thread doing nothing " << machine.p99_late_s * 1e6
                 << " µs late at p99: a 1 ms bar cannot be judged here (the loop: "
                 << l.jitter_p99_s * 1e6 << " µs)";
  EXPECT_LT(l.jitter_p99_s, 1e-3) << "p99 jitter " << l.jitter_p99_s * 1e6 << " µs (real-time priority: " << l.realtime_priority << ")";
}

}  // namespace
}  // namespace cdhm::console

#include <QMenuBar>
#include <QLabel>
#include <QStatusBar>

#include "core/io/build_version.h"
#include "language.h"

namespace cdhm::console {
namespace {

// Help → About and the status bar's state say which build this is (issue 33).
TEST(Console, HelpAboutAndTheStatusBarSayTheBuildsVersion) {
  Console c;
  const QString version = QString::fromUtf8(io::buildVersion());
  ASSERT_TRUE(version.startsWith("0.")) << version.toStdString();
  auto* help = c.window.findChild<QMenu*>("helpMenu");
  ASSERT_NE(help, nullptr);
  EXPECT_TRUE(help->actions().contains(c.window.findChild<QAction*>("about")));
  EXPECT_TRUE(c.window.aboutText().contains("cdhm-console " + version)) << c.window.aboutText().toStdString();
  EXPECT_TRUE(c.window.aboutText().contains(QString::fromStdString(test::defaultArm().name).toHtmlEscaped()));
  // Help → System check: cdhm doctor's findings for this console's arm file.
  EXPECT_TRUE(help->actions().contains(c.window.findChild<QAction*>("systemCheck")));
  const QString check = QString::fromStdString(c.window.systemCheckText());
  EXPECT_TRUE(check.contains(QRegularExpression(R"(ok +arm file +\S+: SJTU CDHM-12)"))) << check.toStdString();
  EXPECT_TRUE(check.contains("real-time")) << check.toStdString();
  // OpenGL, from the console's own process: offscreen here, so unavailable and said why.
  EXPECT_TRUE(check.contains(QRegularExpression(R"((advice +OpenGL +3D view unavailable)|(ok +OpenGL))"))) << check.toStdString();
  bool tooltip = false;
  for (QLabel* l : c.window.statusBar()->findChildren<QLabel*>()) tooltip |= l->toolTip() == "cdhm-console " + version;
  EXPECT_TRUE(tooltip) << "the status bar's state label names the build";
}

TEST(Console, ChineseTranslationSwitchesLiveAndBack) {
  Console c;
  Language language;
  auto viewMenuTitle = [&] { return c.window.findChild<QMenu*>("viewMenu")->title(); };
  auto dockTitle = [&](const char* name) { return c.window.findChild<QDockWidget*>(name)->windowTitle(); };
  ASSERT_EQ(viewMenuTitle(), "&View");
  ASSERT_TRUE(language.set("zh_CN"));
  c.window.setCurrentLanguage(language.current());
  QApplication::processEvents();
  EXPECT_EQ(viewMenuTitle(), QString::fromUtf8("视图(&V)"));
  EXPECT_TRUE(c.window.findChild<QAction*>("language_zh_CN")->isChecked()) << "the menu shows which language is on";
  EXPECT_FALSE(c.window.findChild<QAction*>("language_en")->isChecked());
  EXPECT_EQ(dockTitle("dockOperation"), QString::fromUtf8("操作"));
  EXPECT_EQ(c.window.operation()->button("estop")->text(), QString::fromUtf8("急停  (Esc)"));
  EXPECT_EQ(c.window.operation()->button("start")->text(), QString::fromUtf8("开始"));
  EXPECT_EQ(c.window.targets()->findChild<QPushButton*>("applyTargets")->text(), QString::fromUtf8("应用"));
  EXPECT_FALSE(language.set("fr")) << "no French translation";
  EXPECT_EQ(language.current(), "zh_CN");
  ASSERT_TRUE(language.set("en"));
  QApplication::processEvents();
  EXPECT_EQ(viewMenuTitle(), "&View");
  EXPECT_EQ(dockTitle("dockOperation"), "Operation");
}

}  // namespace
}  // namespace cdhm::console

#include <QAction>
#include <QDir>
#include <QSettings>
#include <QTemporaryDir>

namespace cdhm::console {
namespace {

TEST(Console, RecordFromTheMenuAndAnUnwritableDirectoryIsAnEvent) {
  Console c;
  c.session.post(runtime::Command::of(K::kLatch));
  c.session.post(runtime::Command::of(K::kStart));
  QTemporaryDir dir;
  QSettings().setValue("recording/directory", dir.path());
  QAction* record = c.window.findChild<QAction*>("record");
  ASSERT_NE(record, nullptr);
  record->trigger();
  ASSERT_TRUE(record->isChecked());
  ASSERT_TRUE(waitFor([&] { return c.session.recorder() && c.session.recorder()->rowsWritten() > 20; }, 10));
  record->trigger();
  EXPECT_EQ(c.session.recorder(), nullptr);
  const QStringList runs = QDir(dir.path()).entryList(QDir::Dirs | QDir::NoDotAndDotDot);
  ASSERT_EQ(runs.size(), 1);
  EXPECT_TRUE(QFile::exists(dir.path() + "/" + runs[0] + "/telemetry.csv"));
  EXPECT_TRUE(c.window.eventLog()->entries().join('\n').contains("Recording stopped"));
  // Unwritable: the action stays off, the log says why, and the loop keeps running.
  QSettings().setValue("recording/directory", "/proc/no-such-dir");
  const std::uint64_t before = c.snap().loop.cycles;
  record->trigger();
  EXPECT_FALSE(record->isChecked());
  EXPECT_TRUE(c.window.eventLog()->entries().join('\n').contains("Recording not started"));
  ASSERT_TRUE(waitFor([&] { return c.snap().loop.cycles > before + 20; }, 5));
  EXPECT_EQ(c.snap().state, runtime::State::kRunning);
}

}  // namespace
}  // namespace cdhm::console

#include <QCheckBox>
#include <QComboBox>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QRegularExpression>
#include <QTableWidget>

namespace cdhm::console {
namespace {

// Every text an operator can see on the console's panels: labels, buttons, group and dock titles,
// combo box items, check boxes, table headers.
QStringList visibleTexts(const QWidget* root) {
  QStringList out;
  auto add = [&out](const QObject* w, const QString& t) {
    if (!t.trimmed().isEmpty()) out << QString("%1: %2").arg(w->objectName().isEmpty() ? w->metaObject()->className() : w->objectName(), t);
  };
  for (const QWidget* w : root->findChildren<QWidget*>()) {
    if (!w->isVisibleTo(root)) continue;
    if (auto* l = qobject_cast<const QLabel*>(w)) add(l, l->text());
    else if (auto* b = qobject_cast<const QAbstractButton*>(w)) add(b, b->text());
    else if (auto* g = qobject_cast<const QGroupBox*>(w)) add(g, g->title());
    else if (auto* c = qobject_cast<const QComboBox*>(w))
      for (int k = 0; k < c->count(); ++k) add(c, c->itemText(k));
    else if (auto* d = qobject_cast<const QDockWidget*>(w)) add(d, d->windowTitle());
    if (auto* t = qobject_cast<const QTableWidget*>(w))
      for (int k = 0; k < t->columnCount(); ++k)
        if (t->horizontalHeaderItem(k)) add(t, t->horizontalHeaderItem(k)->text());
  }
  return out;
}

TEST(Console, InChineseNoPanelShowsEnglish) {
  Console c;
  c.session.post(runtime::Command::of(K::kLatch));
  c.session.post(runtime::Command::of(K::kStart));
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kRunning; }, 5));
  c.window.targets()->startPreset("six-joint");
  ASSERT_TRUE(waitFor([&] { return c.snap().targets_sequence.active; }, 5));
  Language language;
  ASSERT_TRUE(language.set("zh_CN"));
  // A word of three Latin letters or more is English, but for names that are the same in Chinese:
  // file formats, key names, the bus, units, and the display platform's name in the 3D view's
  // placeholder (offscreen here).
  static const QRegularExpression english("[A-Za-z]{3,}");
  static const QStringList same = {"CAN", "CSV", "PNG", "Esc", "Shift", "Space", "Hz", "mm", "deg", "offscreen", "OpenGL", "xvfb-run"};
  auto englishLeft = [&] {
    QStringList left;
    for (const QString& text : visibleTexts(&c.window)) {
      QString t = text.mid(text.indexOf(": ") + 2);
      for (const QString& s : same) t.remove(s);
      if (english.match(t).hasMatch()) left << text;
    }
    return left;
  };
  // The status line is rewritten with the next snapshots (100 ms apart on the optimised build,
  // more on an instrumented one).
  waitFor([&] { return englishLeft().isEmpty(); }, 10);
  const QStringList left = englishLeft();
  EXPECT_TRUE(left.isEmpty()) << "English on a panel in 中文:\n" << left.join('\n').toStdString();
  ASSERT_TRUE(language.set("en"));
}

}  // namespace
}  // namespace cdhm::console
