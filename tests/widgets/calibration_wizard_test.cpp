// The sensor-calibration wizard (Arm → Calibrate sensors…), offscreen: pairs CSVs of synthetic
// sensors with known mappings (one unplugged, one glitching), the status of every sensor, the
// residual plot against the fit, refused and poor sensors blocking the file until a person accepts
// the poor one by name, a bad CSV named with its line, and the collection on the simulator off the
// GUI thread with its progress and cancel.

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QChart>
#include <QCheckBox>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QProgressBar>
#include <QPushButton>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QValueAxis>
#include <cmath>
#include <functional>
#include <random>

#include "arm_connection.h"
#include "core/calibration/pairs_csv.h"
#include "core/calibration/sim_collection.h"
#include "core/io/calibration_file.h"
#include "core/sim/simulated_arm_factory.h"
#include "main_window.h"
#include "tests/support/qt_wait.h"
#include "tests/support/test_arm.h"
#include "widgets/calibration_wizard.h"

namespace cdhm::widgets {
namespace {
// The console's collector: collectJointByJoint on the simulated arm.
calibration::Collector onTheSimulator() {
  return [](const model::ArmModel& arm, const calibration::SimCollectionOptions& o,
            const std::function<void(int)>& progress) {
    return calibration::collectJointByJoint(arm, sim::simulatedArmFactory(), o, progress);
  };
}
}  // namespace
namespace {

using calibration::ArmPoints;
using calibration::CalibrationPoint;
using calibration::FitStatus;

constexpr int kJoints = 12;
constexpr int kSensors = 2 * kJoints;
constexpr int kGlitching =
    9;  // joint 5 beta: every fourth point +300 counts → 23 of 90 rejected, poor
constexpr int kUnplugged = 15;  // joint 8 beta: the counts never change → refused

// Known mappings, different for every sensor.
double trueGain(int s) { return 48.0 + 0.37 * s; }
double trueOffset(int s) { return 2000.0 + 7.3 * s; }

// 90 pairs a sensor over ±20° (9 poses × 10 samples), ADC counts with 1 count of noise, rounded.
ArmPoints syntheticPairs(unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  ArmPoints points(kSensors);
  for (int s = 0; s < kSensors; ++s)
    for (int pose = 0; pose < 9; ++pose)
      for (int n = 0; n < 10; ++n) {
        const double a = -20.0 + 5.0 * pose + 0.01 * n;
        points[static_cast<size_t>(s)].push_back(
            {a, std::round(trueOffset(s) + trueGain(s) * a + noise(rng)), pose});
      }
  return points;
}

void glitch(ArmPoints& p, int sensor, int every) {
  auto& v = p[static_cast<size_t>(sensor)];
  for (size_t k = 0; k < v.size(); k += static_cast<size_t>(every)) v[k].counts += 300;
}

void unplug(ArmPoints& p, int sensor) {
  for (CalibrationPoint& q : p[static_cast<size_t>(sensor)]) q.counts = 2048;
}

struct Files {
  QTemporaryDir dir;
  QString pairs(const ArmPoints& p, const QString& name = "pairs.csv") {
    const QString path = dir.filePath(name);
    calibration::writePairsCsv(path.toStdString(), p);
    return path;
  }
  QString out() const { return dir.filePath("calibration.json"); }
};

const model::ArmModel& arm() { return test::defaultArm(); }

TEST(CalibrationWizard, ARefusedSensorIsNamedWithItsReasonAndBlocksSaving) {
  ArmPoints p = syntheticPairs();
  glitch(p, kGlitching, 4);
  unplug(p, kUnplugged);
  Files files;
  CalibrationWizard w(arm(), true, onTheSimulator());
  w.setPairsPath(files.pairs(p));
  w.setSavePath(files.out());
  QTest::mouseClick(w.button("load"), Qt::LeftButton);
  ASSERT_NE(w.calibration(), nullptr) << w.statusText().toStdString();
  EXPECT_EQ(w.currentPage(), CalibrationWizard::kSensorsPage);

  // Every sensor's status in the list.
  for (int s = 0; s < kSensors; ++s) {
    const QString text = w.sensorItemText(s);
    const FitStatus st = w.calibration()->fits[static_cast<size_t>(s)].status;
    if (s == kUnplugged) {
      EXPECT_EQ(st, FitStatus::kRefused);
      EXPECT_EQ(text, "joint 8 beta — refused");
    } else if (s == kGlitching) {
      EXPECT_EQ(st, FitStatus::kPoor);
      EXPECT_EQ(text, "joint 5 beta — POOR");
    } else {
      EXPECT_EQ(st, FitStatus::kUsable) << s;
      EXPECT_TRUE(text.endsWith("— usable")) << text.toStdString();
    }
  }
  // The refused sensor: its figures are not shown, the reason is.
  w.selectSensor(kUnplugged);
  EXPECT_EQ(w.figureText("gain"), "— (refused)");
  EXPECT_TRUE(w.problemText().contains("the counts do not change (all 90 points read 2048)"))
      << w.problemText().toStdString();
  EXPECT_FALSE(w.acceptBox()->isVisible());
  EXPECT_EQ(w.usedSeries()->count(), 0);

  // Saving is blocked, naming the refused sensor and why, even with the poor one accepted.
  w.setAcceptPoor(kGlitching, true);
  const QString blocked = w.saveBlockedReason();
  EXPECT_TRUE(blocked.contains("joint 8 beta is refused: the counts do not change"))
      << blocked.toStdString();
  EXPECT_FALSE(blocked.contains("joint 5 beta")) << "accepted: " << blocked.toStdString();
  EXPECT_FALSE(w.button("next")->isEnabled());
  EXPECT_EQ(w.statusText(), blocked) << "shown under the list";
  w.setPage(CalibrationWizard::kSavePage);
  EXPECT_EQ(w.currentPage(), CalibrationWizard::kSensorsPage) << "no way to the save page";
  EXPECT_FALSE(w.save());
  EXPECT_FALSE(QFile::exists(files.out()));
}

TEST(CalibrationWizard, TheResidualPlotShowsThePointsUsedAndTheSavedFileHoldsTheKnownMappings) {
  ArmPoints p = syntheticPairs();
  glitch(p, 3, 30);  // joint 2 beta: 3 glitches of 90, rejected, still usable
  Files files;
  CalibrationWizard w(arm(), true, onTheSimulator());
  w.setPairsPath(files.pairs(p));
  w.setSavePath(files.out());
  ASSERT_TRUE(w.loadPairs()) << w.statusText().toStdString();
  const calibration::ArmCalibration& cal = *w.calibration();
  ASSERT_EQ(cal.fits.size(), static_cast<size_t>(kSensors));
  for (int s = 0; s < kSensors; ++s) {
    const calibration::SensorFit& f = cal.fits[static_cast<size_t>(s)];
    ASSERT_EQ(f.status, FitStatus::kUsable) << s;
    w.selectSensor(s);
    ASSERT_EQ(w.selectedSensor(), s);
    // As many points in the plot as the fit used, the rejected ones in their own series.
    ASSERT_EQ(w.usedSeries()->count(), f.points_used) << s;
    ASSERT_EQ(w.rejectedSeries()->count(), static_cast<int>(f.rejected.size())) << s;
    // The plot is the fit's residual: its RMS is the residual RMS reported.
    double ss = 0;
    for (const QPointF& q : w.usedSeries()->points()) ss += q.y() * q.y();
    EXPECT_NEAR(std::sqrt(ss / f.points_used), f.residual_rms_deg, 1e-9) << s;
  }
  EXPECT_EQ(cal.fits[3].rejected.size(), 3u);
  w.selectSensor(3);
  EXPECT_EQ(w.figureText("points"), "87 used of 90 given, 3 rejected");
  for (const QPointF& q : w.rejectedSeries()->points())
    EXPECT_GT(std::abs(q.y()), 5.0) << "300 counts ≈ 6°";
  EXPECT_TRUE(w.figureText("gain").startsWith(
      QString::number(cal.fits[3].mapping.gain_counts_per_deg, 'f', 4)));
  // The scale is the points used' (≈ 0.02°); the glitches are off it, and the title says so, until
  // the whole range is asked for.
  QValueAxis* y = nullptr;
  for (QAbstractAxis* a : w.usedSeries()->attachedAxes())
    if (a->orientation() == Qt::Vertical) y = qobject_cast<QValueAxis*>(a);
  ASSERT_NE(y, nullptr);
  EXPECT_LT(y->max(), 0.2);
  EXPECT_TRUE(w.usedSeries()->chart()->title().contains("3 rejected points off the scale"))
      << w.usedSeries()->chart()->title().toStdString();
  w.findChild<QCheckBox*>("wholeRange")->click();
  EXPECT_GT(y->max(), 5.8);
  EXPECT_FALSE(w.usedSeries()->chart()->title().contains("off the scale"));
  w.findChild<QCheckBox*>("wholeRange")->click();

  ASSERT_TRUE(w.saveBlockedReason().isEmpty()) << w.saveBlockedReason().toStdString();
  ASSERT_TRUE(w.button("next")->isEnabled());
  QTest::mouseClick(w.button("next"), Qt::LeftButton);
  ASSERT_EQ(w.currentPage(), CalibrationWizard::kSavePage);
  QSignalSpy saved(&w, &CalibrationWizard::saved);
  QTest::mouseClick(w.button("save"), Qt::LeftButton);
  ASSERT_EQ(saved.count(), 1) << w.statusText().toStdString();
  EXPECT_TRUE(w.statusText().contains(files.out())) << w.statusText().toStdString();

  // The file loads back for this arm, and its mappings are the known ones within the fit's errors.
  const io::CalibrationFile file = io::loadCalibrationFile(files.out().toStdString(), kJoints);
  EXPECT_EQ(file.arm, arm().name);
  EXPECT_EQ(file.method, "recorded pairs: pairs.csv");
  ASSERT_EQ(file.sensors.size(), static_cast<size_t>(kSensors));
  for (const io::CalibrationSensor& s : file.sensors) {
    const int k = s.index();
    const calibration::SensorFit& f = cal.fits[static_cast<size_t>(k)];
    EXPECT_TRUE(s.usable());
    EXPECT_FALSE(s.accept_poor);
    EXPECT_DOUBLE_EQ(s.mapping.gain_counts_per_deg, f.mapping.gain_counts_per_deg);
    EXPECT_DOUBLE_EQ(s.mapping.offset_counts, f.mapping.offset_counts);
    EXPECT_LT(std::abs(s.mapping.gain_counts_per_deg - trueGain(k)), 4 * f.gain_std_error) << k;
    EXPECT_LT(std::abs(s.mapping.offset_counts - trueOffset(k)), 4 * f.offset_std_error) << k;
  }
  EXPECT_EQ(file.sensors[3].points_rejected, 3);
  model::SensorParams sensors = arm().sensors;
  io::applyCalibrationFile(file, sensors);  // throws if any sensor were flagged
  EXPECT_DOUBLE_EQ(sensors.calibration[5].gain_counts_per_deg,
                   cal.fits[5].mapping.gain_counts_per_deg);
}

TEST(CalibrationWizard, APoorSensorIsWrittenOnlyWhenItsAcceptBoxIsTicked) {
  ArmPoints p = syntheticPairs();
  glitch(p, kGlitching, 4);
  Files files;
  CalibrationWizard w(arm(), true, onTheSimulator());
  w.setPairsPath(files.pairs(p));
  w.setSavePath(files.out());
  ASSERT_TRUE(w.loadPairs());
  ASSERT_EQ(w.calibration()->poor(), std::vector<int>{kGlitching});
  EXPECT_TRUE(w.calibration()->refused().empty());

  // Not accepted: blocked by name, nothing written.
  EXPECT_TRUE(w.saveBlockedReason().contains("joint 5 beta is flagged poor and not accepted"))
      << w.saveBlockedReason().toStdString();
  EXPECT_FALSE(w.button("next")->isEnabled());
  EXPECT_FALSE(w.save());
  EXPECT_FALSE(QFile::exists(files.out()));

  // Its flags and the box, on that sensor only.
  w.selectSensor(kGlitching);
  EXPECT_TRUE(w.problemText().contains("Flagged poor")) << w.problemText().toStdString();
  EXPECT_TRUE(w.problemText().contains("26 % of the points rejected (more than 20 %)"))
      << w.problemText().toStdString();
  w.show();
  ASSERT_TRUE(w.acceptBox()->isVisible());
  EXPECT_FALSE(w.acceptBox()->isChecked());
  w.selectSensor(0);
  EXPECT_FALSE(w.acceptBox()->isVisible()) << "a usable sensor has no accept box";
  w.setAcceptPoor(0, true);
  EXPECT_TRUE(w.acceptedPoor().empty()) << "only a poor fit can be accepted";

  // Ticked: the file is written, that sensor recorded as flagged and accepted by a person.
  w.selectSensor(kGlitching);
  w.acceptBox()->click();
  ASSERT_TRUE(w.acceptBox()->isChecked());
  EXPECT_EQ(w.acceptedPoor(), std::vector<int>{kGlitching});
  EXPECT_EQ(w.sensorItemText(kGlitching), "joint 5 beta — poor, accepted");
  EXPECT_TRUE(w.saveBlockedReason().isEmpty()) << w.saveBlockedReason().toStdString();
  ASSERT_TRUE(w.button("next")->isEnabled());
  QTest::mouseClick(w.button("next"), Qt::LeftButton);
  ASSERT_EQ(w.currentPage(), CalibrationWizard::kSavePage);
  EXPECT_TRUE(w.findChild<QLabel*>("saveSummary")->text().contains("joint 5 beta"));
  // The file is in a temporary directory, not beside the arm file: the hint gives its absolute
  // path (what the arm file's loader resolves it to) and names the arm file.
  EXPECT_EQ(w.armFileReference(), QFileInfo(files.out()).absoluteFilePath());
  EXPECT_TRUE(w.findChild<QLabel*>("useText")->text().contains(
      "\"calibration_file\": \"" + QFileInfo(files.out()).absoluteFilePath() + "\""))
      << w.findChild<QLabel*>("useText")->text().toStdString();
  EXPECT_TRUE(w.findChild<QLabel*>("useText")->text().contains(QString::fromStdString(arm().source)));
  ASSERT_TRUE(w.save()) << w.statusText().toStdString();
  const io::CalibrationFile file = io::loadCalibrationFile(files.out().toStdString(), kJoints);
  for (const io::CalibrationSensor& s : file.sensors) {
    EXPECT_EQ(s.accept_poor, s.index() == kGlitching) << s.index();
    EXPECT_EQ(s.usable(), s.index() != kGlitching) << s.index();
  }
  model::SensorParams sensors = arm().sensors;
  io::applyCalibrationFile(file, sensors);  // accepted by name: applies
  EXPECT_DOUBLE_EQ(sensors.calibration[kGlitching].gain_counts_per_deg,
                   w.calibration()->fits[kGlitching].mapping.gain_counts_per_deg);

  // Unticked again: blocked again, and the file written before is not touched.
  QFile::remove(files.out());
  w.setPage(CalibrationWizard::kSensorsPage);
  w.selectSensor(kGlitching);
  w.acceptBox()->click();
  EXPECT_TRUE(w.acceptedPoor().empty());
  EXPECT_FALSE(w.save());
  EXPECT_FALSE(QFile::exists(files.out()));
}

TEST(CalibrationWizard, ABadCsvIsRefusedWithItsFileAndLineAndNothingIsWritten) {
  Files files;
  CalibrationWizard w(arm(), false, onTheSimulator());
  w.setSavePath(files.out());
  // A good load first: a bad one afterwards must not leave it behind.
  w.setPairsPath(files.pairs(syntheticPairs()));
  ASSERT_TRUE(w.loadPairs());
  w.setPage(CalibrationWizard::kSourcePage);

  const QString bad = files.dir.filePath("bad.csv");
  {
    QFile f(bad);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Text));
    f.write("joint,axis,reference_deg,counts\n1,alpha,-20,1040\n# a comment\n2,alpha,nan,2048\n");
  }
  w.setPairsPath(bad);
  QTest::mouseClick(w.button("load"), Qt::LeftButton);
  EXPECT_EQ(w.calibration(), nullptr);
  EXPECT_EQ(w.currentPage(), CalibrationWizard::kSourcePage);
  const QString status = w.statusText();
  EXPECT_TRUE(status.contains(bad)) << status.toStdString();
  EXPECT_TRUE(status.contains("line 4")) << status.toStdString();
  EXPECT_TRUE(status.contains("joint 2 alpha: reference_deg must be a finite number, got \"nan\""))
      << status.toStdString();
  EXPECT_FALSE(w.button("next")->isEnabled());
  EXPECT_FALSE(w.save());
  EXPECT_FALSE(QFile::exists(files.out()));

  // A file that does not exist, and a wrong header.
  w.setPairsPath(files.dir.filePath("missing.csv"));
  EXPECT_FALSE(w.loadPairs());
  EXPECT_TRUE(w.statusText().contains("missing.csv")) << w.statusText().toStdString();
  {
    QFile f(bad);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text));
    f.write("\njoint,axis,angle,counts\n");
  }
  w.setPairsPath(bad);
  EXPECT_FALSE(w.loadPairs());
  EXPECT_TRUE(w.statusText().contains("line 2")) << w.statusText().toStdString();
  EXPECT_FALSE(QFile::exists(files.out()));
}

TEST(CalibrationWizard, TheDefaultFileIsBesideTheArmFileWhichNamesItRelativeToItself) {
  // An arm file in a writable directory: the default file is beside it, and the hint's name is
  // relative; the loader finds the saved file from the arm file's "calibration_file".
  QTemporaryDir dir;
  model::ArmModel a = arm();
  a.source = dir.filePath("arm.json").toStdString();
  CalibrationWizard w(a, false, onTheSimulator());
  EXPECT_EQ(w.findChild<QLineEdit*>("savePath")->text(), dir.filePath("sjtu-cdhm-12-wu-et-al-calibration.json"));
  EXPECT_EQ(w.armFileReference(), "sjtu-cdhm-12-wu-et-al-calibration.json");
  w.setSavePath(dir.filePath("cal/today.json"));
  EXPECT_EQ(w.armFileReference(), "cal/today.json");
  // Elsewhere: the absolute path, which the loader takes as it is.
  w.setSavePath("/tmp/elsewhere/today.json");
  EXPECT_EQ(w.armFileReference(), "/tmp/elsewhere/today.json");
}

TEST(CalibrationWizard, OnACanArmTheSimulatorIsNotOffered) {
  CalibrationWizard w(arm(), false, onTheSimulator());
  EXPECT_TRUE(w.findChild<QLineEdit*>("savePath")
                  ->text()
                  .endsWith("/sjtu-cdhm-12-wu-et-al-calibration.json"))
      << "the arm's name as a file name";
  EXPECT_FALSE(w.button("collect")->isEnabled());
  EXPECT_TRUE(w.findChild<QLabel*>("simulatedText")->text().contains("not available"))
      << "with the reason";
  w.startCollection();
  EXPECT_FALSE(w.collecting());
  w.setSimulatedAvailable(true);
  EXPECT_TRUE(w.button("collect")->isEnabled());
}

using test::waitFor;

TEST(CalibrationWizard, CollectsOnTheSimulatorOffTheGuiThreadWithProgressAndCancel) {
  // A shorter sweep than the default (3 poses of 5 samples per axis): the threading, progress and
  // cancel are under test here; the collection itself is tests/core/calibration's.
  calibration::SimCollectionOptions quick;
  quick.levels = 3;
  quick.samples_per_pose = 5;
  {
    CalibrationWizard w(arm(), true, onTheSimulator());
    w.setCollectionOptions(quick);
    QElapsedTimer clock;
    clock.start();
    QTest::mouseClick(w.button("collect"), Qt::LeftButton);
    ASSERT_TRUE(w.collecting());
    EXPECT_FALSE(w.button("collect")->isEnabled());
    EXPECT_FALSE(w.button("load")->isEnabled());
    EXPECT_TRUE(w.button("cancelCollection")->isEnabled());
    // The GUI thread keeps running its events while the simulator works.
    int ticks = 0;
    QTimer tick;
    QObject::connect(&tick, &QTimer::timeout, [&] { ++ticks; });
    tick.start(20);
    ASSERT_TRUE(waitFor([&] { return w.statusText().contains("joint 2 of 12"); }, 30))
        << w.statusText().toStdString();
    QTest::mouseClick(w.button("cancelCollection"), Qt::LeftButton);
    // Within a control cycle of the simulation: the cycle under way, not the joint being swept
    // (one joint is seconds here, a minute under the sanitizers).
    QElapsedTimer cancel;
    cancel.start();
    ASSERT_TRUE(waitFor([&] { return !w.collecting(); }, 10));
    std::printf("stopped %lld ms after the cancel\n", static_cast<long long>(cancel.elapsed()));
    EXPECT_EQ(w.calibration(), nullptr);
    EXPECT_TRUE(w.statusText().contains("cancelled")) << w.statusText().toStdString();
    EXPECT_TRUE(w.button("collect")->isEnabled());
    EXPECT_GT(ticks, 5) << "events ran during the collection";
    std::printf("cancelled after %.1f s\n", clock.elapsed() / 1000.0);
  }
  CalibrationWizard w(arm(), true, onTheSimulator());
  w.setCollectionOptions(quick);
  w.startCollection();
  // A hang guard, not a bar: 27 s on the optimised build, about 6 times that under the sanitizers.
  ASSERT_TRUE(waitFor([&] { return !w.collecting(); }, 280));
  ASSERT_NE(w.calibration(), nullptr) << w.statusText().toStdString();
  EXPECT_EQ(w.currentPage(), CalibrationWizard::kSensorsPage);
  EXPECT_EQ(w.findChild<QProgressBar*>("collectionProgress")->value(), kJoints);
  for (const calibration::SensorFit& f : w.calibration()->fits) {
    // 3 poses × 5 samples, less the samples taken while the joint still moved.
    EXPECT_LE(f.points_given, 15) << f.sensor;
    EXPECT_GE(f.points_given, 10) << f.sensor;
    EXPECT_NE(f.status, FitStatus::kRefused) << f.sensor << ": " << f.refusal;
  }
  std::printf("%s\n", qPrintable(w.findChild<QLabel*>("sourceStatus")->text()));
}

}  // namespace
}  // namespace cdhm::widgets

namespace cdhm::console {
namespace {

TEST(Console, TheArmMenuOpensTheCalibrationWizard) {
  const io::ArmFile f = io::loadArmFileWithBusMap(test::resourcePath("arms/sjtu-cdhm12.json"));
  session::Session session(f.model, sim::simulatedArmFactory());
  ArmConnection connection(session, f.bus_map);
  MainWindow window(session, &connection);
  auto* action = window.findChild<QAction*>("calibrateSensors");
  ASSERT_NE(action, nullptr);
  EXPECT_EQ(action->text(), "Calibrate sensors…");
  ASSERT_TRUE(window.findChild<QMenu*>("armMenu")->actions().contains(action));
  action->trigger();
  auto* wizard = window.findChild<widgets::CalibrationWizard*>("calibrationWizard");
  ASSERT_NE(wizard, nullptr);
  EXPECT_TRUE(wizard->isVisible());
  EXPECT_TRUE(wizard->simulatedAvailable()) << "the console runs the simulated arm";
  // The console hands the wizard the arm file's bus map: the saved file records which board and
  // channel read each sensor (checked against the arm when the file is loaded again).
  widgets::Files files;
  wizard->setPairsPath(files.pairs(widgets::syntheticPairs()));
  wizard->setSavePath(files.out());
  QTest::mouseClick(wizard->button("load"), Qt::LeftButton);
  ASSERT_NE(wizard->calibration(), nullptr) << wizard->statusText().toStdString();
  ASSERT_TRUE(wizard->save()) << wizard->statusText().toStdString();
  const io::CalibrationFile saved = io::loadCalibrationFile(files.out().toStdString(), f.model.joints());
  ASSERT_EQ(saved.sensors.size(), 24u);
  for (const io::CalibrationSensor& c : saved.sensors) {
    const int joint = c.index() / 2 + 1;
    EXPECT_EQ(c.board, 0x41 + (joint - 1) / 2) << c.index();
    EXPECT_EQ(c.channel, c.index() % 4) << c.index();
  }
  wizard->close();
}

}  // namespace
}  // namespace cdhm::console
