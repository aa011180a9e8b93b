#include "widgets/calibration_wizard.h"

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QDir>
#include <QDoubleSpinBox>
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

namespace {

// The figure rows of page 2, by object name, in order.
const char* const kFigures[] = {"gain",       "offset", "rms",   "maxError",
                                "resolution", "span",   "points"};

// Angle error of a point through the fitted mapping (what the residual plot shows).
double residualDeg(const SensorFit& f, const calibration::CalibrationPoint& p) {
  return f.angleDeg(p.counts) - p.reference_deg;
}

}  // namespace

CalibrationWizard::CalibrationWizard(const model::ArmModel& arm, bool simulated,
                                     const can::BusMap* bus, QWidget* parent)
    : QDialog(parent), m_arm(arm), m_simulated(simulated) {
  setObjectName("calibrationWizard");
  if (bus) m_bus = *bus;
  m_title = new QLabel;
  m_title->setObjectName("pageTitle");
  m_title->setStyleSheet(QStringLiteral("QLabel { font-weight: bold; font-size: 14px; }"));
  m_pages = new QStackedWidget;
  m_pages->addWidget(buildSourcePage());
  m_pages->addWidget(buildSensorsPage());
  m_pages->addWidget(buildSavePage());

  m_back = new QPushButton;
  m_back->setObjectName("back");
  m_next = new QPushButton;
  m_next->setObjectName("next");
  m_next->setDefault(true);
  m_close = new QPushButton;
  m_close->setObjectName("close");
  connect(m_back, &QPushButton::clicked, this, [this] { setPage(currentPage() - 1); });
  connect(m_next, &QPushButton::clicked, this, [this] { setPage(currentPage() + 1); });
  connect(m_close, &QPushButton::clicked, this, &CalibrationWizard::reject);
  auto* buttons = new QHBoxLayout;
  buttons->addStretch(1);
  buttons->addWidget(m_back);
  buttons->addWidget(m_next);
  buttons->addWidget(m_close);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(m_title);
  layout->addWidget(m_pages, 1);
  layout->addLayout(buttons);
  resize(1000, 760);

  connect(&m_watcher, &QFutureWatcherBase::progressValueChanged, this, [this](int joint) {
    if (m_watcher.isCanceled()) return;
    m_progress->setValue(joint);
    if (joint < m_arm.joints())
      showStatus(m_source_status,
                 tr("Sweeping joint %1 of %2 on the simulator…").arg(joint + 1).arg(m_arm.joints()),
                 false);
  });
  connect(&m_watcher, &QFutureWatcherBase::finished, this, &CalibrationWizard::collectionFinished);
  // The default file: the arm's name as a file name ("SJTU CDHM-12 (Wu et al.)" →
  // sjtu-cdhm-12-wu-et-al).
  QString stem = QString::fromStdString(m_arm.name).toLower();
  stem.replace(QRegularExpression(QStringLiteral("[^a-z0-9]+")), QStringLiteral("-"));
  stem.remove(QRegularExpression(QStringLiteral("^-+|-+$")));
  // Beside the arm file where that directory is writable (the arm file names it relative to
  // itself), otherwise in the home directory.
  const QString file_name = (stem.isEmpty() ? QStringLiteral("arm") : stem) + "-calibration.json";
  const QFileInfo arm_dir(QFileInfo(QString::fromStdString(m_arm.source)).absolutePath());
  m_save_path->setText(!m_arm.source.empty() && arm_dir.isDir() && arm_dir.isWritable()
                           ? QDir(arm_dir.absoluteFilePath()).filePath(file_name)
                           : QDir::home().filePath(file_name));
  retranslate();
  setSimulatedAvailable(simulated);
  setPage(kSourcePage);
}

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
  m_max_residual = new QDoubleSpinBox;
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
  m_simulated = simulated;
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
  // when cancelled. A fresh simulator per joint (same arm file, same seed, so the same true
  // sensors): collectOnSimulatedArm has no progress of its own.
  const model::ArmModel arm = m_arm;
  const calibration::SimCollectionOptions options = m_collection_options;
  m_collecting = true;
  m_watcher.setFuture(
      QtConcurrent::run([arm, options](QPromise<std::shared_ptr<Collected>>& promise) {
        QElapsedTimer clock;
        clock.start();
        auto out = std::make_shared<Collected>();
        calibration::SimCollection& all = out->collection;
        all.points.resize(static_cast<size_t>(arm.angles()));
        promise.setProgressRange(0, arm.joints());
        try {
          for (int j = 0; j < arm.joints(); ++j) {
            if (promise.isCanceled()) return;
            promise.setProgressValue(j);
            calibration::SimCollectionOptions o = options;
            o.sensors = {2 * j, 2 * j + 1};
            o.cancelled = [&promise] { return promise.isCanceled(); };
            const calibration::SimCollection c = calibration::collectOnSimulatedArm(arm, o);
            for (int s : o.sensors)
              for (calibration::CalibrationPoint p : c.points[static_cast<size_t>(s)]) {
                p.pose += all.poses;
                all.points[static_cast<size_t>(s)].push_back(p);
              }
            all.poses += c.poses;
            all.sim_time_s += c.sim_time_s;
            if (all.truth.empty()) all.truth = c.truth;
          }
          promise.setProgressValue(arm.joints());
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

// ---------------------------------------------------------------------------------------------
// Page 2: the sensors one by one.

QWidget* CalibrationWizard::buildSensorsPage() {
  auto* page = new QWidget;
  m_summary = new QLabel;
  m_summary->setObjectName("summary");
  m_summary->setWordWrap(true);
  m_list = new QListWidget;
  m_list->setObjectName("sensors");
  m_list->setMinimumWidth(220);
  connect(m_list, &QListWidget::currentRowChanged, this, &CalibrationWizard::showSensor);

  m_figures = new QFormLayout;
  for (const char* name : kFigures) {
    auto* value = new QLabel;
    value->setObjectName(name);
    value->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_figure_values.push_back(value);
    m_figures->addRow(new QLabel, value);
  }
  m_problem = new QLabel;
  m_problem->setObjectName("problem");
  m_problem->setWordWrap(true);
  m_problem->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_accept = new QCheckBox;
  m_accept->setObjectName("acceptPoor");
  connect(m_accept, &QCheckBox::toggled, this,
          [this](bool on) { setAcceptPoor(selectedSensor(), on); });

  m_chart = new QChart;
  m_chart->legend()->setAlignment(Qt::AlignBottom);
  m_used = new QScatterSeries;
  m_used->setObjectName("usedPoints");
  m_used->setMarkerShape(QScatterSeries::MarkerShapeCircle);
  m_used->setMarkerSize(6);
  m_used->setColor(QColor(0x2e, 0x6d, 0xb4));
  m_used->setBorderColor(QColor(0x2e, 0x6d, 0xb4));
  m_rejected_series = new QScatterSeries;
  m_rejected_series->setObjectName("rejectedPoints");
  m_rejected_series->setMarkerShape(QScatterSeries::MarkerShapeRectangle);
  m_rejected_series->setMarkerSize(9);
  m_rejected_series->setColor(QColor(0xc0, 0x39, 0x2b));
  m_rejected_series->setBorderColor(QColor(0x7b, 0x24, 0x1c));
  m_chart->addSeries(m_used);
  m_chart->addSeries(m_rejected_series);
  m_axis_x = new QValueAxis;
  m_axis_y = new QValueAxis;
  m_chart->addAxis(m_axis_x, Qt::AlignBottom);
  m_chart->addAxis(m_axis_y, Qt::AlignLeft);
  for (QScatterSeries* s : {m_used, m_rejected_series}) {
    s->attachAxis(m_axis_x);
    s->attachAxis(m_axis_y);
  }
  m_chart_view = new QChartView(m_chart);
  m_chart_view->setObjectName("residualChart");
  m_chart_view->setRenderHint(QPainter::Antialiasing);
  m_chart_view->setMinimumHeight(260);
  m_whole_range = new QCheckBox;
  m_whole_range->setObjectName("wholeRange");
  connect(m_whole_range, &QCheckBox::toggled, this, [this] { showSensor(selectedSensor()); });

  m_rejected_label = new QLabel;
  m_rejected = new QTableWidget(0, 5);
  m_rejected->setObjectName("rejectedTable");
  m_rejected->setEditTriggers(QAbstractItemView::NoEditTriggers);
  m_rejected->horizontalHeader()->setStretchLastSection(true);
  m_rejected->verticalHeader()->hide();
  m_rejected->setMaximumHeight(120);
  m_blocked = new QLabel;
  m_blocked->setObjectName("saveBlocked");
  m_blocked->setWordWrap(true);
  m_blocked->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_blocked->setStyleSheet(QStringLiteral("QLabel { color: #c0392b; }"));

  auto* detail = new QWidget;
  auto* detail_layout = new QVBoxLayout(detail);
  detail_layout->setContentsMargins(0, 0, 0, 0);
  auto* top = new QHBoxLayout;
  top->addLayout(m_figures);
  auto* problem_box = new QVBoxLayout;
  problem_box->addWidget(m_problem);
  problem_box->addWidget(m_accept);
  problem_box->addStretch(1);
  top->addLayout(problem_box, 1);
  detail_layout->addLayout(top);
  detail_layout->addWidget(m_chart_view, 1);
  detail_layout->addWidget(m_whole_range);
  detail_layout->addWidget(m_rejected_label);
  detail_layout->addWidget(m_rejected);
  auto* split = new QSplitter;
  split->addWidget(m_list);
  split->addWidget(detail);
  split->setStretchFactor(1, 1);
  auto* layout = new QVBoxLayout(page);
  layout->addWidget(m_summary);
  layout->addWidget(split, 1);
  layout->addWidget(m_blocked);
  return page;
}

QString CalibrationWizard::sensorLabel(int sensor) const {
  return sensor % 2 ? tr("joint %1 beta").arg(sensor / 2 + 1)
                    : tr("joint %1 alpha").arg(sensor / 2 + 1);
}

QString CalibrationWizard::statusWord(int sensor) const {
  const SensorFit& f = m_calibration->fits[static_cast<size_t>(sensor)];
  switch (f.status) {
    case FitStatus::kUsable:
      return tr("usable");
    case FitStatus::kPoor:
      return m_accepted.count(sensor) ? tr("poor, accepted") : tr("POOR");
    case FitStatus::kRefused:
      return tr("refused");
  }
  return {};
}

QString CalibrationWizard::sensorItemText(int sensor) const {
  if (!m_calibration || sensor < 0 || sensor >= static_cast<int>(m_calibration->fits.size()))
    return {};
  return tr("%1 — %2").arg(sensorLabel(sensor), statusWord(sensor));
}

QString CalibrationWizard::summary() const {
  if (!m_calibration) return {};
  const int n = static_cast<int>(m_calibration->fits.size());
  const int poor = static_cast<int>(m_calibration->poor().size());
  const int refused = static_cast<int>(m_calibration->refused().size());
  return tr("%1 sensors from %2: %3 usable, %4 poor (%5 accepted), %6 refused. Poor: residual RMS "
            "above %7° or more than %8 % of the points rejected.")
      .arg(n)
      .arg(m_source)
      .arg(n - poor - refused)
      .arg(poor)
      .arg(m_accepted.size())
      .arg(refused)
      .arg(m_calibration->options.max_residual_rms_deg)
      .arg(100.0 * m_calibration->options.max_rejected_fraction);
}

void CalibrationWizard::showSensors() {
  const int keep = std::max(0, m_list->currentRow());
  const QSignalBlocker quiet(m_list);
  m_list->clear();
  if (!m_calibration) return;
  for (const SensorFit& f : m_calibration->fits) {
    const QStyle::StandardPixmap icon =
        f.status == FitStatus::kUsable ? QStyle::SP_DialogApplyButton
        : f.status == FitStatus::kPoor ? QStyle::SP_MessageBoxWarning
                                       : QStyle::SP_MessageBoxCritical;
    auto* item = new QListWidgetItem(style()->standardIcon(icon), sensorItemText(f.sensor));
    item->setData(Qt::UserRole, f.sensor);
    m_list->addItem(item);
  }
  m_summary->setText(summary());
  m_list->setCurrentRow(std::min(keep, m_list->count() - 1));
  showSensor(m_list->currentRow());
}

void CalibrationWizard::selectSensor(int sensor) { m_list->setCurrentRow(sensor); }

int CalibrationWizard::selectedSensor() const { return m_calibration ? m_list->currentRow() : -1; }

void CalibrationWizard::showSensor(int sensor) {
  m_used->clear();
  m_rejected_series->clear();
  m_rejected->setRowCount(0);
  if (!m_calibration || sensor < 0 || sensor >= static_cast<int>(m_calibration->fits.size())) {
    for (QLabel* l : m_figure_values) l->clear();
    m_problem->clear();
    m_accept->hide();
    return;
  }
  const SensorFit& f = m_calibration->fits[static_cast<size_t>(sensor)];
  const std::vector<calibration::CalibrationPoint>& points = m_points[static_cast<size_t>(sensor)];
  m_chart->setTitle(tr("%1: residual of the fit").arg(sensorLabel(sensor)));
  const bool fitted = f.status != FitStatus::kRefused;
  const auto value = [this](const char* name) {
    return m_figure_values[static_cast<size_t>(
        std::find_if(std::begin(kFigures), std::end(kFigures),
                     [name](const char* n) { return qstrcmp(n, name) == 0; }) -
        std::begin(kFigures))];
  };
  if (fitted) {
    value("gain")->setText(tr("%1 ± %2 counts/°")
                               .arg(f.mapping.gain_counts_per_deg, 0, 'f', 4)
                               .arg(f.gain_std_error, 0, 'f', 4));
    value("offset")->setText(tr("%1 ± %2 counts")
                                 .arg(f.mapping.offset_counts, 0, 'f', 2)
                                 .arg(f.offset_std_error, 0, 'f', 2));
    value("rms")->setText(tr("%1 counts (%2°)")
                              .arg(f.residual_rms_counts, 0, 'f', 3)
                              .arg(f.residual_rms_deg, 0, 'f', 4));
    value("maxError")->setText(tr("%1°").arg(f.max_error_deg, 0, 'f', 4));
    value("resolution")->setText(tr("%1° per count").arg(f.resolution_deg_per_count, 0, 'f', 5));
    value("span")->setText(
        tr("%1° to %2°").arg(f.span_min_deg, 0, 'f', 2).arg(f.span_max_deg, 0, 'f', 2));
  } else {
    for (const char* n : {"gain", "offset", "rms", "maxError", "resolution", "span"})
      value(n)->setText(tr("— (refused)"));
  }
  value("points")->setText(tr("%1 used of %2 given, %3 rejected")
                               .arg(f.points_used)
                               .arg(f.points_given)
                               .arg(f.rejected.size()));

  // Flags of a poor fit with its accept box; the reason of a refusal.
  m_problem->setStyleSheet(
      f.status == FitStatus::kUsable ? QString() : QStringLiteral("QLabel { color: #c0392b; }"));
  if (f.status == FitStatus::kPoor) {
    QStringList flags;
    for (const std::string& fl : f.flags) flags << QString::fromStdString(fl);
    m_problem->setText(tr("Flagged poor, not used unless you accept it: %1").arg(flags.join("; ")));
  } else if (f.status == FitStatus::kRefused) {
    m_problem->setText(tr("Refused, no mapping: %1").arg(QString::fromStdString(f.refusal)));
  } else {
    m_problem->setText(tr("Usable: within the thresholds."));
  }
  {
    const QSignalBlocker quiet(m_accept);
    m_accept->setChecked(m_accepted.count(sensor) > 0);
  }
  m_accept->setVisible(f.status == FitStatus::kPoor);

  // Rejected points with their reasons.
  m_rejected->setRowCount(static_cast<int>(f.rejected.size()));
  std::vector<bool> rejected(points.size(), false);
  for (size_t r = 0; r < f.rejected.size(); ++r) {
    const calibration::RejectedPoint& p = f.rejected[r];
    if (p.index >= 0 && static_cast<size_t>(p.index) < rejected.size())
      rejected[static_cast<size_t>(p.index)] = true;
    const QStringList cells = {
        QString::number(p.index + 1), QString::number(p.point.reference_deg, 'f', 3),
        QString::number(p.point.counts, 'f', 0), QString::number(p.residual_counts, 'f', 1),
        QString::fromStdString(p.reason)};
    for (int c = 0; c < cells.size(); ++c)
      m_rejected->setItem(static_cast<int>(r), c, new QTableWidgetItem(cells[c]));
  }
  if (!fitted) {
    m_axis_x->setRange(-1, 1);
    m_axis_y->setRange(-1, 1);
    return;
  }
  // The residual plot: angle error through the fitted mapping against the reference angle.
  QList<QPointF> used, out;
  for (size_t i = 0; i < points.size(); ++i) {
    const QPointF p(points[i].reference_deg, residualDeg(f, points[i]));
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    (rejected[i] ? out : used) << p;
  }
  m_used->replace(used);
  m_rejected_series->replace(out);
  // The scale: the points used (their residual pattern is what matters), or every point. Rejected
  // points off that scale are not drawn; the title says how many and how far.
  double x0 = 0, x1 = 0, y = 0, y_out = 0;
  bool first = true;
  for (const QList<QPointF>* l : {&used, &out})
    for (const QPointF& p : *l) {
      x0 = first ? p.x() : std::min(x0, p.x());
      x1 = first ? p.x() : std::max(x1, p.x());
      first = false;
    }
  for (const QPointF& p : used) y = std::max(y, std::abs(p.y()));
  for (const QPointF& p : out) y_out = std::max(y_out, std::abs(p.y()));
  if (m_whole_range->isChecked()) y = std::max(y, y_out);
  y = y > 0 ? 1.15 * y : 0.01;
  const auto off_scale =
      std::count_if(out.begin(), out.end(), [y](const QPointF& p) { return std::abs(p.y()) > y; });
  if (off_scale > 0)
    m_chart->setTitle(tr("%1: residual of the fit (%2 rejected points off the scale, up to %3°)")
                          .arg(sensorLabel(sensor))
                          .arg(off_scale)
                          .arg(y_out, 0, 'f', 2));
  const double mx = std::max(0.5, 0.05 * (x1 - x0));
  m_axis_x->setRange(x0 - mx, x1 + mx);
  m_axis_y->setRange(-y, y);
}

void CalibrationWizard::setAcceptPoor(int sensor, bool accept) {
  if (!m_calibration || sensor < 0 || sensor >= static_cast<int>(m_calibration->fits.size()))
    return;
  if (m_calibration->fits[static_cast<size_t>(sensor)].status != FitStatus::kPoor) return;
  if (accept)
    m_accepted.insert(sensor);
  else
    m_accepted.erase(sensor);
  if (QListWidgetItem* item = m_list->item(sensor)) item->setText(sensorItemText(sensor));
  if (sensor == selectedSensor()) {
    const QSignalBlocker quiet(m_accept);
    m_accept->setChecked(accept);
  }
  m_summary->setText(summary());
  updateButtons();
}

QString CalibrationWizard::armFileReference() const {
  const QString path = m_save_path->text().trimmed();
  if (path.isEmpty()) return {};
  const QString file = QFileInfo(path).absoluteFilePath();
  if (m_arm.source.empty()) return file;
  // The loader resolves the name against the arm file's directory and takes an absolute path as
  // it is (core/io/arm_file.cpp): relative where the file is in that directory or below it.
  const QString relative = QFileInfo(QString::fromStdString(m_arm.source)).absoluteDir().relativeFilePath(file);
  return relative.startsWith("..") ? file : relative;
}

QString CalibrationWizard::saveBlockedReason() const {
  if (!m_calibration) return tr("No calibration yet: collect or load the pairs first.");
  QStringList lines;
  for (const SensorFit& f : m_calibration->fits)
    if (f.status == FitStatus::kRefused)
      lines
          << tr("%1 is refused: %2").arg(sensorLabel(f.sensor), QString::fromStdString(f.refusal));
  for (const SensorFit& f : m_calibration->fits)
    if (f.status == FitStatus::kPoor && !m_accepted.count(f.sensor))
      lines << tr("%1 is flagged poor and not accepted: look at its residuals and tick \"Accept "
                  "this poor fit\", "
                  "or collect its pairs again.")
                   .arg(sensorLabel(f.sensor));
  if (lines.isEmpty()) return {};
  return tr("Nothing can be saved (the file needs a usable mapping for every sensor):\n%1")
      .arg(lines.join('\n'));
}

QString CalibrationWizard::figureText(const QString& name) const {
  for (QLabel* l : m_figure_values)
    if (l->objectName() == name) return l->text();
  return {};
}

QString CalibrationWizard::problemText() const { return m_problem->text(); }

// ---------------------------------------------------------------------------------------------
// Page 3: the file.

QWidget* CalibrationWizard::buildSavePage() {
  auto* page = new QWidget;
  m_save_summary = new QLabel;
  m_save_summary->setObjectName("saveSummary");
  m_save_summary->setWordWrap(true);
  m_path_label = new QLabel;
  m_save_path = new QLineEdit;
  m_save_path->setObjectName("savePath");
  m_browse_save = new QPushButton;
  m_browse_save->setObjectName("browseSave");
  m_save = new QPushButton;
  m_save->setObjectName("save");
  m_use_text = new QLabel;
  m_use_text->setObjectName("useText");
  m_use_text->setWordWrap(true);
  m_use_text->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_save_status = new QLabel;
  m_save_status->setObjectName("saveStatus");
  m_save_status->setWordWrap(true);
  m_save_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
  connect(m_save, &QPushButton::clicked, this, &CalibrationWizard::save);
  connect(m_save_path, &QLineEdit::textChanged, this, &CalibrationWizard::retranslate);
  connect(m_browse_save, &QPushButton::clicked, this, [this] {
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Calibration file"), m_save_path->text(),
                                     tr("Calibration file (*.json);;All files (*)"));
    if (!path.isEmpty()) m_save_path->setText(path);
  });
  auto* row = new QHBoxLayout;
  row->addWidget(m_path_label);
  row->addWidget(m_save_path, 1);
  row->addWidget(m_browse_save);
  row->addWidget(m_save);
  auto* layout = new QVBoxLayout(page);
  layout->addWidget(m_save_summary);
  layout->addLayout(row);
  layout->addWidget(m_save_status);
  layout->addWidget(m_use_text);
  layout->addStretch(1);
  return page;
}

void CalibrationWizard::setSavePath(const QString& path) { m_save_path->setText(path); }

bool CalibrationWizard::save() {
  const QString blocked = saveBlockedReason();
  if (!blocked.isEmpty()) {
    showStatus(m_save_status, blocked, true);
    return false;
  }
  const QString path = m_save_path->text().trimmed();
  if (path.isEmpty()) {
    showStatus(m_save_status, tr("Choose where to save the calibration file."), true);
    return false;
  }
  try {
    // The core's own rule decides too: refused or unaccepted poor sensors make it throw.
    model::SensorParams check = m_arm.sensors;
    calibration::applyCalibration(*m_calibration, check, calibration::ApplyOptions{acceptedPoor()});
    io::CalibrationFile file = calibration::toCalibrationFile(
        *m_calibration, m_arm, m_bus ? &*m_bus : nullptr, m_method.toStdString());
    // A ticked box is a person's acceptance by name: the file says so on that sensor.
    for (io::CalibrationSensor& s : file.sensors)
      if (m_accepted.count(s.index())) s.accept_poor = true;
    io::saveCalibrationFile(path.toStdString(), file);
  } catch (const std::exception& e) {
    showStatus(m_save_status, tr("Not saved: %1").arg(QString::fromStdString(e.what())), true);
    return false;
  }
  showStatus(m_save_status, tr("Wrote %1.").arg(path), false);
  emit saved(path);
  return true;
}

// ---------------------------------------------------------------------------------------------

int CalibrationWizard::currentPage() const { return m_pages->currentIndex(); }

void CalibrationWizard::setPage(int page) {
  page = std::clamp(page, 0, m_pages->count() - 1);
  if (page > kSourcePage && !m_calibration) page = kSourcePage;
  if (page == kSavePage && !saveBlockedReason().isEmpty()) page = kSensorsPage;
  m_pages->setCurrentIndex(page);
  if (page == kSavePage) {
    m_save_status->clear();
    QStringList accepted;
    for (int s : m_accepted) accepted << sensorLabel(s);
    m_save_summary->setText(
        accepted.isEmpty()
            ? tr("All %1 sensors are usable.").arg(m_calibration->fits.size())
            : tr("%1 sensors; poor fits accepted by you, recorded with \"accept_poor\": %2.")
                  .arg(m_calibration->fits.size())
                  .arg(accepted.join(", ")));
  }
  retranslate();
  updateButtons();
}

void CalibrationWizard::updateButtons() {
  const bool busy = collecting();
  const int page = currentPage();
  m_collect->setEnabled(m_simulated && !busy);
  m_cancel->setEnabled(busy);
  m_load->setEnabled(!busy);
  m_browse_pairs->setEnabled(!busy);
  m_max_residual->setEnabled(!busy);
  m_back->setEnabled(page > kSourcePage && !busy);
  const QString blocked = m_calibration ? saveBlockedReason() : QString();
  m_blocked->setText(blocked);
  m_blocked->setVisible(!blocked.isEmpty());
  m_next->setVisible(page != kSavePage);
  m_next->setEnabled(!busy && ((page == kSourcePage && m_calibration) ||
                               (page == kSensorsPage && blocked.isEmpty())));
  m_save->setEnabled(page == kSavePage && blocked.isEmpty() && m_calibration);
}

QPushButton* CalibrationWizard::button(const QString& object_name) const {
  return findChild<QPushButton*>(object_name);
}

QString CalibrationWizard::statusText() const {
  switch (currentPage()) {
    case kSourcePage:
      return m_source_status->text();
    case kSensorsPage:
      return m_blocked->text();
    default:
      return m_save_status->text();
  }
}

void CalibrationWizard::showStatus(QLabel* label, const QString& text, bool error) {
  label->setStyleSheet(error ? QStringLiteral("QLabel { color: #c0392b; }") : QString());
  label->setText(text);
}

void CalibrationWizard::reject() {
  cancelCollection();
  QDialog::reject();
}

void CalibrationWizard::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) {
    retranslate();
    if (m_calibration) {
      for (int k = 0; k < m_list->count(); ++k) m_list->item(k)->setText(sensorItemText(k));
      m_summary->setText(summary());
      showSensor(selectedSensor());
      updateButtons();
    }
  }
  QDialog::changeEvent(e);
}

void CalibrationWizard::retranslate() {
  setWindowTitle(tr("Calibrate sensors"));
  const QString titles[] = {tr("1 of 3: the calibration pairs"),
                            tr("2 of 3: the sensors one by one"),
                            tr("3 of 3: save the calibration file")};
  m_title->setText(titles[std::clamp(currentPage(), 0, 2)]);
  m_sim_text->setText(m_simulated ? tr("Collect on the simulated arm: a second simulator of this "
                                       "arm file (same seed, so the same "
                                       "sensors as the console's) sweeps every axis over ±%1° in "
                                       "%2 poses, one joint at a time, "
                                       "and pairs the simulator's true angle with the raw ADC "
                                       "count. The running arm is not moved. "
                                       "It takes 10–30 s, depending on the machine.")
                                        .arg(m_collection_options.amplitude_deg)
                                        .arg(m_collection_options.levels)
                                  : tr("Collect on the simulated arm: not available, the console "
                                       "runs a CAN arm. Record the pairs "
                                       "against a reference and load them as a CSV."));
  m_collect->setText(tr("Collect"));
  m_cancel->setText(tr("Cancel"));
  m_csv_text->setText(
      tr("Or load recorded pairs: a CSV with the header joint,axis,reference_deg,counts and one "
         "pair a line (joint 1-based, alpha or beta, degrees, ADC counts)."));
  m_pairs_path->setPlaceholderText(tr("pairs.csv"));
  m_browse_pairs->setText(tr("Browse…"));
  m_load->setText(tr("Load"));
  m_threshold_label->setText(tr("Flag a sensor poor above a residual RMS of"));
  m_max_residual->setSuffix(tr(" °"));

  const QStringList figures = {tr("Gain"),          tr("Offset"),     tr("Residual RMS"),
                               tr("Largest error"), tr("Resolution"), tr("Span"),
                               tr("Points")};
  for (int row = 0; row < figures.size(); ++row)
    if (auto* item = m_figures->itemAt(row, QFormLayout::LabelRole))
      if (auto* label = qobject_cast<QLabel*>(item->widget())) label->setText(figures[row]);
  m_accept->setText(tr("Accept this poor fit"));
  m_whole_range->setText(tr("Scale the plot to the rejected points too"));
  m_used->setName(tr("points used"));
  m_rejected_series->setName(tr("rejected points"));
  m_axis_x->setTitleText(tr("reference angle (°)"));
  m_axis_y->setTitleText(tr("residual (°)"));
  m_rejected_label->setText(tr("Rejected points"));
  m_rejected->setHorizontalHeaderLabels(
      {tr("Point"), tr("Reference (°)"), tr("Counts"), tr("Residual (counts)"), tr("Reason")});

  m_path_label->setText(tr("File"));
  m_browse_save->setText(tr("Browse…"));
  m_save->setText(tr("Save"));
  const QString reference = armFileReference();
  m_use_text->setText(
      tr("The console does not change the sensor mappings of the arm it runs (the session keeps "
         "the arm file's model for its whole run), so this calibration is not applied now. To use "
         "it, set \"sensors\": {\"calibration_file\": \"%1\"} in the arm file %2 and restart the "
         "console.")
          .arg(reference.isEmpty() ? tr("CALIBRATION.json") : reference,
               m_arm.source.empty() ? QString() : QString::fromStdString(m_arm.source)));
  m_back->setText(tr("< Back"));
  m_next->setText(tr("Next >"));
  m_close->setText(tr("Close"));
}

}  // namespace cdhm::widgets
