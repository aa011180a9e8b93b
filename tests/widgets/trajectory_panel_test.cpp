// The trajectory panel offscreen: presets, editing and checking a path (refusals with the arc
// length), the preview, files, and what it shows from snapshots.

#include "widgets/trajectory_panel.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>

#include "core/io/arm_file.h"
#include "language.h"
#include "tests/support/test_arm.h"
#include "widgets/bounded_spin_box.h"

namespace cdhm::widgets {
namespace {

TEST(TrajectoryPanel, APresetIsCheckedAndDrawnWithItsMarkersAndSweptShape) {
  TrajectoryPanel p(test::defaultArm());
  int prepared = 0, overlays = 0;
  QObject::connect(&p, &TrajectoryPanel::pathPrepared, [&] { ++prepared; });
  QObject::connect(&p, &TrajectoryPanel::overlayChanged, [&](const ArmScene::PathOverlay&) { ++overlays; });
  ASSERT_TRUE(p.selectPreset("paper-like")) << p.statusText().toStdString();
  EXPECT_EQ(prepared, 1);
  EXPECT_GE(overlays, 1);
  EXPECT_EQ(p.waypointCount(), 8);
  EXPECT_TRUE(p.statusText().contains("checked")) << p.statusText().toStdString();
  EXPECT_GT(p.overlay().polyline.size(), 100u);
  EXPECT_EQ(p.overlay().markers.size(), 6u);
  EXPECT_EQ(p.overlay().swept.size(), 9u);
  ASSERT_EQ(p.overlay().preview.size(), 13u);  // 12 joint centres and the tip
  const Eigen::Vector3d tip_at_start = p.overlay().preview.back();
  p.setPreviewFraction(1.0);
  EXPECT_GT((p.overlay().preview.back() - tip_at_start).norm(), 0.5);  // the previewed arm moved along
  EXPECT_EQ(p.firstPose().size(), 24);
  auto run = p.takePrepared();
  ASSERT_TRUE(run);
  EXPECT_EQ(run->phase(), planning::PathPhase::kIdle);
  EXPECT_NEAR(run->feedBegin(), 0.0, 1e-12);
  EXPECT_FALSE(p.takePrepared()) << "handed over once";
  EXPECT_FALSE(p.selectPreset("spiral"));
}

// A live language switch rewrites the status line in the new language.
TEST(TrajectoryPanel, ItsStatusFollowsALanguageSwitch) {
  TrajectoryPanel p(test::defaultArm());
  ASSERT_TRUE(p.selectPreset("paper-like")) << p.statusText().toStdString();
  const QLabel* shown = p.findChild<QLabel*>("pathStatus");
  ASSERT_NE(shown, nullptr);
  EXPECT_TRUE(shown->text().startsWith("Path of ")) << shown->text().toStdString();
  console::Language language;  // what View → Language sets
  ASSERT_TRUE(language.set("zh_CN"));
  QApplication::processEvents();
  EXPECT_TRUE(shown->text().startsWith(QString::fromUtf8("已检查长度"))) << shown->text().toStdString();
  ASSERT_TRUE(language.set("en"));
  QApplication::processEvents();
  EXPECT_TRUE(shown->text().startsWith("Path of ")) << shown->text().toStdString();
}

// A fresh panel names no preset while its table is empty (it showed "Paper-like curve" over an
// empty table), and checking the empty table says what to do, not a path file's field name.
TEST(TrajectoryPanel, AFreshPanelNamesNoPresetAndCheckingItsEmptyTableSaysWhatToDo) {
  TrajectoryPanel p(test::defaultArm());
  const QComboBox* preset = p.findChild<QComboBox*>("pathPreset");
  ASSERT_NE(preset, nullptr);
  EXPECT_EQ(preset->currentText(), QString::fromUtf8("Choose a preset…"));
  EXPECT_EQ(p.waypointCount(), 0);
  EXPECT_FALSE(p.check());
  EXPECT_EQ(p.statusText(), "A path needs at least 2 waypoints, the table has 0: choose a preset, load a file or add waypoints");
  ASSERT_TRUE(p.selectPreset("arc")) << p.statusText().toStdString();
  EXPECT_EQ(preset->currentText(), "Arc");
  // A path from elsewhere (a file, the command line) is not the preset the combo showed.
  QTemporaryDir dir;
  const QString file = dir.filePath("arc.csv");
  ASSERT_TRUE(p.saveFile(file)) << p.statusText().toStdString();
  ASSERT_TRUE(p.loadFile(file)) << p.statusText().toStdString();
  EXPECT_EQ(preset->currentText(), QString::fromUtf8("Choose a preset…"));
}

// A feed speed typed beyond the feed's limit is refused and said, the box keeps its value (a
// plain spin box made "500" into 50).
TEST(TrajectoryPanel, AFeedSpeedBeyondTheLimitIsRefusedNotChanged) {
  TrajectoryPanel p(test::defaultArm());
  p.show();
  QApplication::setActiveWindow(&p);
  auto* speed = p.findChild<BoundedSpinBox*>("pathFeedSpeed");
  ASSERT_NE(speed, nullptr);
  const double before = speed->value();
  speed->setFocus();
  speed->selectAll();
  QTest::keyClicks(speed, "500");
  QTest::keyClick(speed, Qt::Key_Return);
  EXPECT_EQ(speed->value(), before);
  EXPECT_DOUBLE_EQ(p.feedSpeed(), before / 1000);
  EXPECT_TRUE(speed->marked());
  EXPECT_TRUE(p.statusText().startsWith("Feed speed: 500 refused, the range is 1.0")) << p.statusText().toStdString();
}

TEST(TrajectoryPanel, BadEntriesAndImpossiblePathsAreRefusedSayingWhere) {
  TrajectoryPanel p(test::defaultArm());
  ASSERT_TRUE(p.selectPreset("straight"));
  auto* table = p.findChild<QTableWidget*>();
  ASSERT_NE(table, nullptr);
  table->item(1, 1)->setText("abc");
  EXPECT_FALSE(p.check());
  EXPECT_TRUE(p.statusText().contains("Waypoint 2")) << p.statusText().toStdString();
  EXPECT_TRUE(p.statusText().contains("abc")) << p.statusText().toStdString();
  EXPECT_FALSE(p.takePrepared());
  // A corner of 90° after 400 mm: no joint can follow it; the refusal gives the arc length.
  table->setRowCount(0);
  const double rows[][3] = {{0, 0, 0}, {400, 0, 0}, {410, 200, 0}, {800, 200, 0}};
  for (const auto& r : rows) {
    const int row = table->rowCount();
    table->insertRow(row);
    for (int c = 0; c < 3; ++c) table->setItem(row, c, new QTableWidgetItem(QString::number(r[c])));
    table->setItem(row, 3, new QTableWidgetItem());
  }
  EXPECT_FALSE(p.check());
  EXPECT_TRUE(p.statusText().contains("Refused: s = ")) << p.statusText().toStdString();
  EXPECT_TRUE(p.overlay().polyline.empty());
}

TEST(TrajectoryPanel, SavesAndLoadsTheBaseFrameAsCsvAndJson) {
  TrajectoryPanel p(test::defaultArm());
  ASSERT_TRUE(p.selectPreset("paper-like"));
  QTemporaryDir dir;
  const QString file = dir.path() + "/p.csv";
  ASSERT_TRUE(p.saveFile(file)) << p.statusText().toStdString();
  TrajectoryPanel q(test::defaultArm());
  ASSERT_TRUE(q.loadFile(file)) << q.statusText().toStdString();
  EXPECT_EQ(q.waypointCount(), 8);
  ASSERT_EQ(q.overlay().markers.size(), 6u);
  for (size_t k = 0; k < 6; ++k) EXPECT_LT((q.overlay().markers[k] - p.overlay().markers[k]).norm(), 1e-4);
  // And as JSON.
  ASSERT_TRUE(p.saveFile(dir.path() + "/p.json")) << p.statusText().toStdString();
  TrajectoryPanel j(test::defaultArm());
  ASSERT_TRUE(j.loadFile(dir.path() + "/p.json")) << j.statusText().toStdString();
  ASSERT_EQ(j.overlay().markers.size(), 6u);
  for (size_t k = 0; k < 6; ++k) EXPECT_LT((j.overlay().markers[k] - p.overlay().markers[k]).norm(), 1e-4);
  EXPECT_FALSE(q.loadFile(dir.path() + "/missing.csv"));
  EXPECT_TRUE(q.statusText().contains("missing.csv")) << q.statusText().toStdString();
}

TEST(TrajectoryPanel, ShowsProgressDeviationAndWhyAStartWasRefused) {
  const model::ArmModel& arm = test::defaultArm();
  TrajectoryPanel p(arm);
  ASSERT_TRUE(p.selectPreset("paper-like"));
  runtime::ArmSnapshot s(arm);
  s.path.loaded = true;
  s.path.phase = planning::PathPhase::kFeedingIn;
  s.path.progress = 0.425;
  s.path.tip_s_m = 0.43;
  s.path.feed_ref_m = 0.425;
  s.path.tip_error_m = 0.0021;
  s.path.max_center_error_m = 0.0034;
  s.path.worst_joint = 12;
  p.showSnapshot(s);
  EXPECT_DOUBLE_EQ(p.progressPercent(), 42.5);
  EXPECT_TRUE(p.deviationText().contains("tip 2.1 mm")) << p.deviationText().toStdString();
  EXPECT_TRUE(p.deviationText().contains("3.4 mm (joint 12)")) << p.deviationText().toStdString();
  EXPECT_TRUE(p.statusText().contains("Feeding in")) << p.statusText().toStdString();
  s.path.phase = planning::PathPhase::kIdle;
  s.path.refusals = 1;
  std::snprintf(s.path.refusal.data(), s.path.refusal.size(), "joint 3 α is 5.70° from the path's first pose");
  p.showSnapshot(s);
  EXPECT_TRUE(p.statusText().contains("Start refused: joint 3")) << p.statusText().toStdString();
}

// Holding still, the deviation from the path changes at every snapshot with the sensors' noise
// (1 to 5 mm at the tip, measured in the console E-stopped); the panel writes it at most 4 times a
// second instead of relaying itself 30 times, and a tip just behind the start reads 0 mm, not -0.
TEST(TrajectoryPanel, TheTipsPlaceAndDeviationAreWrittenAtMostFourTimesASecond) {
  const model::ArmModel& arm = test::defaultArm();
  TrajectoryPanel p(arm);
  ASSERT_TRUE(p.selectPreset("paper-like"));
  runtime::ArmSnapshot s(arm);
  s.path.loaded = true;
  s.path.phase = planning::PathPhase::kIdle;
  s.path.tip_s_m = -0.0003;
  s.path.worst_joint = 12;
  int writes = 0;
  QString shown;
  for (int n = 0; n < 60; ++n) {  // 2 s of snapshots at 30 Hz
    s.t_s = 10.0 + n / 30.0;
    s.path.tip_error_m = 0.001 + 0.0001 * (n % 7);
    p.showSnapshot(s);
    if (p.deviationText() != shown) ++writes, shown = p.deviationText();
  }
  EXPECT_GE(writes, 7);
  EXPECT_LE(writes, 9);
  const QLabel* arc = nullptr;
  for (const QLabel* l : p.findChildren<QLabel*>())
    if (l->text().startsWith("Tip at ")) arc = l;
  ASSERT_NE(arc, nullptr);
  EXPECT_EQ(arc->text(), "Tip at 0 mm along the path, feed 0 mm");
  // A change of phase is written at once.
  s.t_s += 0.01;
  s.path.phase = planning::PathPhase::kFeedingIn;
  s.path.tip_error_m = 0.0042;
  p.showSnapshot(s);
  EXPECT_TRUE(p.deviationText().contains("tip 4.2 mm")) << p.deviationText().toStdString();
}

}  // namespace
}  // namespace cdhm::widgets
