// The calibration wizard (calibration_wizard.h), page 1: where the pairs come from (a pairs CSV, or a
// collection on the simulated arm off the GUI thread).

#include "widgets/calibration_wizard.h"

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QDir>
#include <QElapsedTimer>
#include <QEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QScatterSeries>
#include <QSplitter>
#include <QStackedWidget>
#include <QStyle>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QValueAxis>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/calibration/pairs_csv.h"
#include "core/io/calibration_file.h"

namespace cdhm::widgets {

using calibration::FitStatus;
using calibration::SensorFit;

/// What the collection thread hands back: the pairs of every joint swept, or why it stopped.
struct CalibrationWizard::Collected {
  calibration::SimCollection collection;
  std::string error;  // empty: every joint swept
  double wall_s = 0;
};

CalibrationWizard::~CalibrationWizard() {
  m_watcher.disconnect(this);
  m_watcher.cancel();
  m_watcher.waitForFinished();
}

// ---------------------------------------------------------------------------------------------
// Page 1: where the pairs come from.

QWidget* CalibrationWizard::buildSourcePage() {
  auto* page = new QWidget;
  m_sim_text = new QLabel;
  m_sim_text->setObjectName("simulatedText");
  m_sim_text->setWordWrap(true);
  m_collect = new QPushButton;
  m_collect->setObjectName("collect");
  m_cancel = new QPushButton;
  m_cancel->setObjectName("cancelCollection");
  m_progress = new QProgressBar;
  m_progress->setObjectName("collectionProgress");
  m_progress->setRange(0, m_arm.joints());
  m_progress->setValue(0);
  m_csv_text = new QLabel;
  m_csv_text->setWordWrap(true);
  m_pairs_path = new QLineEdit;
  m_pairs_path->setObjectName("pairsPath");
  m_browse_pairs = new QPushButton;
  m_browse_pairs->setObjectName("browsePairs");
  m_load = new QPushButton;
  m_load->setObjectName("load");
  m_threshold_label = new QLabel;
  m_max_residual = new BoundedSpinBox;  // an entry beyond the range is refused, not changed
  m_max_residual->setObjectName("maxResidualDeg");
  m_max_residual->setDecimals(3);
  m_max_residual->setRange(0.001, 10.0);
  m_max_residual->setSingleStep(0.005);
  m_max_residual->setValue(calibration::FitOptions{}.max_residual_rms_deg);
  m_source_status = new QLabel;
  m_source_status->setObjectName("sourceStatus");
  m_source_status->setWordWrap(true);
  m_source_status->setTextInteractionFlags(Qt::TextSelectableByMouse);

  connect(m_collect, &QPushButton::clicked, this, &CalibrationWizard::startCollection);
  connect(m_cancel, &QPushButton::clicked, this, &CalibrationWizard::cancelCollection);
  connect(m_load, &QPushButton::clicked, this, &CalibrationWizard::loadPairs);
  connect(m_pairs_path, &QLineEdit::returnPressed, this, &CalibrationWizard::loadPairs);
  connect(m_browse_pairs, &QPushButton::clicked, this, [this] {
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Calibration pairs"), m_pairs_path->text(),
                                     tr("Pairs CSV (*.csv);;All files (*)"));
    if (path.isEmpty()) return;
    m_pairs_path->setText(path);
    loadPairs();
  });
  // Another threshold refits the same pairs.
  connect(m_max_residual, &QDoubleSpinBox::valueChanged, this, [this] {
    if (!m_calibration) return;
    const int selected = selectedSensor();
    fit(m_points, m_method, m_source);
    if (selected >= 0) selectSensor(selected);
  });

  auto* sim_row = new QHBoxLayout;
  sim_row->addWidget(m_collect);
  sim_row->addWidget(m_progress, 1);
  sim_row->addWidget(m_cancel);
  auto* csv_row = new QHBoxLayout;
  csv_row->addWidget(m_pairs_path, 1);
  csv_row->addWidget(m_browse_pairs);
  csv_row->addWidget(m_load);
  auto* threshold_row = new QHBoxLayout;
  threshold_row->addWidget(m_threshold_label);
  threshold_row->addWidget(m_max_residual);
  threshold_row->addStretch(1);
  auto* layout = new QVBoxLayout(page);
  layout->addWidget(m_sim_text);
  layout->addLayout(sim_row);
  layout->addSpacing(12);
  layout->addWidget(m_csv_text);
  layout->addLayout(csv_row);
  layout->addSpacing(12);
  layout->addLayout(threshold_row);
  layout->addWidget(m_source_status);
  layout->addStretch(1);
  return page;
}

void CalibrationWizard::setSimulatedAvailable(bool simulated) {
  m_simulated = simulated && m_collect_on_sim;
  retranslate();
  updateButtons();
}

void CalibrationWizard::setCollectionOptions(const calibration::SimCollectionOptions& options) {
  m_collection_options = options;
  m_collection_options.sensors.clear();
}

void CalibrationWizard::setPairsPath(const QString& path) { m_pairs_path->setText(path); }

void CalibrationWizard::setMaxResidualDeg(double deg) { m_max_residual->setValue(deg); }

calibration::FitOptions CalibrationWizard::fitOptions() const {
  calibration::FitOptions o;
  o.max_count = m_arm.sensors.maxCount();
  o.max_residual_rms_deg = m_max_residual->value();
  return o;
}

bool CalibrationWizard::loadPairs() {
  if (collecting()) return false;
  // A new source replaces what was shown: a failed load leaves no calibration behind.
  m_calibration.reset();
  m_points.clear();
  m_accepted.clear();
  const QString path = m_pairs_path->text().trimmed();
  if (path.isEmpty()) {
    showStatus(m_source_status, tr("Choose a pairs CSV first."), true);
    updateButtons();
    return false;
  }
  calibration::ArmPoints points;
  try {
    points = calibration::readPairsCsv(path.toStdString(), m_arm.joints());
  } catch (const std::exception& e) {
    showStatus(m_source_status, tr("Not loaded: %1").arg(QString::fromStdString(e.what())), true);
    updateButtons();
    return false;
  }
  fit(points, QStringLiteral("recorded pairs: ") + QFileInfo(path).fileName(), path);
  setPage(kSensorsPage);
  return true;
}

void CalibrationWizard::startCollection() {
  if (!m_simulated || collecting()) return;
  m_calibration.reset();
  m_points.clear();
  m_accepted.clear();
  m_progress->setValue(0);
  showStatus(m_source_status, tr("Starting the simulator…"), false);
  // The thread gets copies only; it reports a joint at a time and stops within a control cycle
  // when cancelled (the collector: calibration::collectJointByJoint in the console).
  const model::ArmModel arm = m_arm;
  const calibration::SimCollectionOptions options = m_collection_options;
  const calibration::Collector collect = m_collect_on_sim;
  m_collecting = true;
  m_watcher.setFuture(
      QtConcurrent::run([arm, options, collect](QPromise<std::shared_ptr<Collected>>& promise) {
        QElapsedTimer clock;
        clock.start();
        auto out = std::make_shared<Collected>();
        promise.setProgressRange(0, arm.joints());
        calibration::SimCollectionOptions o = options;
        o.cancelled = [&promise] { return promise.isCanceled(); };
        try {
          out->collection =
              collect(arm, o, [&promise](int joint) { promise.setProgressValue(joint); });
        } catch (const calibration::CollectionCancelled&) {
          return;
        } catch (const std::exception& e) {
          out->error = e.what();
        }
        out->wall_s = clock.elapsed() / 1000.0;
        promise.addResult(out);
      }));
  updateButtons();
}

void CalibrationWizard::cancelCollection() {
  if (!collecting()) return;
  m_watcher.cancel();
  showStatus(m_source_status, tr("Cancelling…"), false);
  updateButtons();
}

bool CalibrationWizard::collecting() const { return m_collecting; }

void CalibrationWizard::collectionFinished() {
  m_collecting = false;
  if (m_watcher.isCanceled() || m_watcher.future().resultCount() == 0) {
    m_progress->setValue(0);
    showStatus(m_source_status, tr("Collection cancelled: nothing was fitted."), false);
    updateButtons();
    return;
  }
  const std::shared_ptr<Collected> out = m_watcher.result();
  if (!out->error.empty()) {
    showStatus(m_source_status,
               tr("The collection failed: %1").arg(QString::fromStdString(out->error)), true);
    updateButtons();
    return;
  }
  char method[256];
  std::snprintf(method, sizeof method,
                "simulated arm: true angles from the simulator (seed %u, sensor gain spread %g %%, "
                "offset spread %g counts); each axis swept over +-%g deg in %d poses, %d samples "
                "per pose (console)",
                m_arm.sim.seed, 100.0 * m_arm.sim.sensor_gain_spread,
                m_arm.sim.sensor_offset_spread_counts, m_collection_options.amplitude_deg,
                m_collection_options.levels, m_collection_options.samples_per_pose);
  fit(out->collection.points, QString::fromUtf8(method), tr("the simulated arm"));
  showStatus(m_source_status,
             tr("Collected on the simulator: %1 poses, %2 s simulated in %3 s.")
                 .arg(out->collection.poses)
                 .arg(out->collection.sim_time_s, 0, 'f', 1)
                 .arg(out->wall_s, 0, 'f', 1),
             false);
  setPage(kSensorsPage);
}

void CalibrationWizard::fit(const calibration::ArmPoints& points, const QString& method,
                            const QString& source) {
  m_points = points;
  m_method = method;
  m_source = source;
  m_calibration = calibration::fitArm(points, fitOptions());
  // An acceptance holds for a sensor that is still poor only.
  std::set<int> still;
  for (int s : m_accepted)
    if (m_calibration->fits[static_cast<size_t>(s)].status == FitStatus::kPoor) still.insert(s);
  m_accepted = still;
  showStatus(m_source_status,
             tr("Fitted %1 sensors from %2.").arg(m_calibration->fits.size()).arg(source), false);
  showSensors();
  updateButtons();
}


}  // namespace cdhm::widgets
