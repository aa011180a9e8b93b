#include "widgets/trajectory_panel.h"

#include "core/env/fixture.h"
#include "core/env/path_clearance.h"

#include <QComboBox>
#include <QEvent>
#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSlider>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "core/io/path_file.h"
#include "core/planning/path_csv.h"
#include "core/planning/path_presets.h"
#include "core/planning/tip_following_planner.h"
#include "widgets/bounded_spin_box.h"
#include "widgets/number_text.h"

namespace cdhm::widgets {
namespace {

constexpr int kScrubSteps = 1000;
constexpr int kSweptShapes = 8;
const char* const kPresets[] = {"paper-like", "arc", "s-curve", "helix", "straight"};
constexpr double kReadoutPeriodS = 0.25;  // the tip's place and deviation, written at most 4 times a second

std::vector<Eigen::Vector3d> shapeOf(const planning::TipFollowingPlan& plan) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(plan.center_m.cols() + 1);
  for (int i = 0; i < plan.center_m.cols(); ++i) pts.push_back(plan.center_m.col(i));
  pts.push_back(plan.tip_m);
  return pts;
}

}  // namespace

TrajectoryPanel::TrajectoryPanel(const model::ArmModel& model, QWidget* parent)
    : QWidget(parent), m_model(model), m_x0(planning::straightTipX(model)) {
  auto* top = new QVBoxLayout(this);
  top->addWidget(buildPathBox());
  top->addWidget(buildRunBox());
  top->addStretch(1);
  m_preset->setObjectName("pathPreset");
  m_check->setObjectName("pathCheck");
  m_to_start->setObjectName("pathToStart");
  m_start->setObjectName("pathStart");
  m_pause->setObjectName("pathPause");
  m_reverse->setObjectName("pathReverse");
  m_stop->setObjectName("pathStop");

  connectButtons();
  retranslate();
  updateButtons(planning::PathPhase::kIdle, false);
}

// The path: a preset or a file, its waypoints in a table, the check and the preview.
QGroupBox* TrajectoryPanel::buildPathBox() {
  m_path_box = new QGroupBox(this);
  auto* pg = new QGridLayout(m_path_box);
  m_preset_label = new QLabel(m_path_box);
  m_preset = new QComboBox(m_path_box);
  // First an entry that is no preset: the combo never names a path the table does not hold.
  m_preset->addItem(QString(), QString());
  for (const char* p : kPresets) m_preset->addItem(QString::fromLatin1(p), QString::fromLatin1(p));
  m_load = new QPushButton(m_path_box);
  m_save = new QPushButton(m_path_box);
  pg->addWidget(m_preset_label, 0, 0);
  pg->addWidget(m_preset, 0, 1);
  pg->addWidget(m_load, 0, 2);
  pg->addWidget(m_save, 0, 3);
  m_table = new QTableWidget(0, 4, m_path_box);
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  m_table->verticalHeader()->setDefaultSectionSize(20);
  m_table->setMinimumHeight(120);
  pg->addWidget(m_table, 1, 0, 1, 4);
  m_add = new QPushButton(m_path_box);
  m_remove = new QPushButton(m_path_box);
  m_check = new QPushButton(m_path_box);
  pg->addWidget(m_add, 2, 0);
  pg->addWidget(m_remove, 2, 1);
  pg->addWidget(m_check, 2, 2, 1, 2);
  m_preview_label = new QLabel(m_path_box);
  m_scrub = new QSlider(Qt::Horizontal, m_path_box);
  m_scrub->setRange(0, kScrubSteps);
  pg->addWidget(m_preview_label, 3, 0);
  pg->addWidget(m_scrub, 3, 1, 1, 3);
  return m_path_box;

}

// The run: feed speed, to the start, start / pause / reverse / stop, progress and deviation.
QGroupBox* TrajectoryPanel::buildRunBox() {
  const model::ArmModel& model = m_model;
  m_run_box = new QGroupBox(this);
  auto* rg = new QGridLayout(m_run_box);
  m_speed_label = new QLabel(m_run_box);
  m_speed = new BoundedSpinBox(m_run_box);  // an entry beyond the feed's speed is refused, not changed
  m_speed->setObjectName("pathFeedSpeed");
  m_speed->setRange(1.0, model.feed.max_speed_m_s * 1000.0);
  m_speed->setDecimals(1);
  m_speed->setValue(std::min(20.0, model.feed.max_speed_m_s * 1000.0));
  m_speed->setSuffix(QStringLiteral(" mm/s"));
  connect(m_speed, &BoundedSpinBox::entryRefused, this, [this](const QString& entry) {
    setStatus(tr("Feed speed: %1 refused, the range is %2").arg(entry, m_speed->rangeText()), true);
  });
  rg->addWidget(m_speed_label, 0, 0);
  rg->addWidget(m_speed, 0, 1);
  m_to_start = new QPushButton(m_run_box);
  rg->addWidget(m_to_start, 0, 2, 1, 2);
  m_start = new QPushButton(m_run_box);
  m_pause = new QPushButton(m_run_box);
  m_reverse = new QPushButton(m_run_box);
  m_stop = new QPushButton(m_run_box);
  rg->addWidget(m_start, 1, 0);
  rg->addWidget(m_pause, 1, 1);
  rg->addWidget(m_reverse, 1, 2);
  rg->addWidget(m_stop, 1, 3);
  m_progress = new QProgressBar(m_run_box);
  m_progress->setRange(0, 1000);
  rg->addWidget(m_progress, 2, 0, 1, 4);
  m_arc = new QLabel(m_run_box);
  m_deviation = new QLabel(m_run_box);
  m_status = new QLabel(m_run_box);
  m_status->setObjectName("pathStatus");
  m_status->setWordWrap(true);
  rg->addWidget(m_arc, 3, 0, 1, 4);
  rg->addWidget(m_deviation, 4, 0, 1, 4);
  rg->addWidget(m_status, 5, 0, 1, 4);
  return m_run_box;
}

void TrajectoryPanel::connectButtons() {
  connect(m_preset, &QComboBox::activated, this, [this](int index) { selectPreset(m_preset->itemData(index).toString()); });
  connect(m_check, &QPushButton::clicked, this, [this] { check(); });
  connect(m_load, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Load path"), QString(), tr("Paths (*.json *.csv);;All files (*)"));
    if (!f.isEmpty()) loadFile(f);
  });
  connect(m_save, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Save path"), QString(), tr("Path JSON (*.json);;Path CSV (*.csv)"));
    if (!f.isEmpty()) saveFile(f);
  });
  connect(m_add, &QPushButton::clicked, this, [this] {
    const int row = std::max(0, m_table->currentRow() + 1);
    m_table->insertRow(row);
    for (int c = 0; c < 4; ++c) m_table->setItem(row, c, new QTableWidgetItem(c < 3 ? QStringLiteral("0") : QString()));
  });
  connect(m_remove, &QPushButton::clicked, this, [this] {
    if (m_table->currentRow() >= 0) m_table->removeRow(m_table->currentRow());
  });
  connect(m_scrub, &QSlider::valueChanged, this, [this] { updatePreview(); });
  connect(m_to_start, &QPushButton::clicked, this, [this] {
    if (m_first_pose.size()) emit moveToStartRequested(m_first_pose);
  });
  connect(m_start, &QPushButton::clicked, this, [this] {
    // A new start hands over a freshly checked run (the speed may have changed).
    if (m_phase == planning::PathPhase::kIdle || m_phase == planning::PathPhase::kDone ||
        m_phase == planning::PathPhase::kStopped || !m_loaded) {
      if (!check()) return;
    }
    emit startRequested();
  });
  connect(m_pause, &QPushButton::clicked, this, [this] {
    if (m_phase == planning::PathPhase::kPaused) emit resumeRequested();
    else emit pauseRequested();
  });
  connect(m_reverse, &QPushButton::clicked, this, &TrajectoryPanel::reverseRequested);
  connect(m_stop, &QPushButton::clicked, this, &TrajectoryPanel::stopRequested);
}

TrajectoryPanel::~TrajectoryPanel() = default;

void TrajectoryPanel::retranslate() {
  m_path_box->setTitle(tr("Path"));
  m_run_box->setTitle(tr("Feed and trace"));
  m_preset_label->setText(tr("Preset"));
  // The presets by name for the operator (their data stays the file and command-line name).
  const std::pair<const char*, QString> preset_names[] = {{"paper-like", tr("Paper-like curve")}, {"arc", tr("Arc")},
                                                          {"s-curve", tr("S-curve")}, {"helix", tr("Helix")}, {"straight", tr("Straight")}};
  m_preset->setItemText(0, tr("Choose a preset…"));
  for (const auto& [id, text] : preset_names)
    if (const int k = m_preset->findData(QString::fromLatin1(id)); k >= 0) m_preset->setItemText(k, text);
  m_load->setText(tr("Load…"));
  m_save->setText(tr("Save…"));
  m_table->setHorizontalHeaderLabels({tr("x (mm)"), tr("y (mm)"), tr("z (mm)"), tr("marker")});
  m_table->setToolTip(tr("Waypoints in millimetres from the arm's tip at feed 0 (x along the feed, y left, z up)"));
  m_add->setText(tr("Add waypoint"));
  m_remove->setText(tr("Remove waypoint"));
  m_check->setText(tr("Check path"));
  m_preview_label->setText(tr("Preview"));
  m_scrub->setToolTip(tr("The planned arm along the path, from the first feed to the last"));
  m_speed_label->setText(tr("Feed speed"));
  m_to_start->setText(tr("Move to start"));
  m_start->setText(tr("Start"));
  m_pause->setText(m_phase == planning::PathPhase::kPaused ? tr("Resume") : tr("Pause"));
  m_reverse->setText(tr("Reverse out"));
  m_stop->setText(tr("Stop"));
  m_progress->setFormat(tr("%p %"));
  m_status->setText(m_status_text ? m_status_text() : tr("No path checked yet."));
}

bool TrajectoryPanel::selectPreset(const QString& name) {
  const std::optional<planning::Path> p = planning::namedPreset(name.toStdString(), m_x0);
  if (!p) return false;
  const int index = m_preset->findData(name);
  if (index >= 0) m_preset->setCurrentIndex(index);
  fillTable(p->spec());
  return check();
}

bool TrajectoryPanel::loadFile(const QString& file) {
  try {
    fillTable(file.endsWith(".json", Qt::CaseInsensitive) ? io::loadPathFile(file.toStdString())
                                                          : planning::readPathCsvFile(file.toStdString()));
  } catch (const std::exception& e) {
    setStatus(tr("Cannot load %1: %2").arg(file, QString::fromStdString(e.what())), true);
    return false;
  }
  m_preset->setCurrentIndex(0);  // the table holds the file's path, not a preset
  return check();
}

bool TrajectoryPanel::loadSpec(const planning::PathSpec& spec) {
  fillTable(spec);
  m_preset->setCurrentIndex(0);
  return check();
}

bool TrajectoryPanel::saveFile(const QString& file) {
  QString error;
  const planning::PathSpec spec = tableSpec(error);
  if (!error.isEmpty()) {
    setStatus(error, true);
    return false;
  }
  try {
    if (file.endsWith(".json", Qt::CaseInsensitive)) io::savePathFile(file.toStdString(), spec);
    else planning::writePathCsvFile(file.toStdString(), spec);
  } catch (const std::exception& e) {
    setStatus(tr("Cannot save %1: %2").arg(file, QString::fromStdString(e.what())), true);
    return false;
  }
  setStatus(tr("Saved %1.").arg(file), false);
  return true;
}

void TrajectoryPanel::fillTable(const planning::PathSpec& spec) {
  m_table->setRowCount(0);
  for (size_t k = 0; k < spec.waypoints_m.size(); ++k) {
    const Eigen::Vector3d w = spec.waypoints_m[k] - Eigen::Vector3d(m_x0, 0, 0);
    const int row = m_table->rowCount();
    m_table->insertRow(row);
    for (int c = 0; c < 3; ++c) m_table->setItem(row, c, new QTableWidgetItem(fixedText(w[c] * 1000.0, 1)));
    QString marker;
    for (const planning::MarkerSpec& m : spec.markers)
      if (m.waypoint == static_cast<int>(k)) marker = QString::fromStdString(m.name);
    m_table->setItem(row, 3, new QTableWidgetItem(marker));
  }
}

planning::PathSpec TrajectoryPanel::tableSpec(QString& error) const {
  planning::PathSpec spec;
  if (const int rows = m_table->rowCount(); rows < 2) {
    error = tr("A path needs at least 2 waypoints, the table has %1: choose a preset, load a file or add waypoints").arg(rows);
    return {};
  }
  for (int row = 0; row < m_table->rowCount(); ++row) {
    Eigen::Vector3d w;
    for (int c = 0; c < 3; ++c) {
      const QTableWidgetItem* item = m_table->item(row, c);
      bool ok = false;
      const double v = item ? item->text().trimmed().toDouble(&ok) : 0.0;
      if (!ok || !std::isfinite(v)) {
        error = tr("Waypoint %1, %2: \"%3\" is not a number of millimetres")
                    .arg(row + 1)
                    .arg(m_table->horizontalHeaderItem(c)->text(), item ? item->text() : QString());
        return {};
      }
      w[c] = v / 1000.0;
    }
    spec.waypoints_m.push_back(w + Eigen::Vector3d(m_x0, 0, 0));
    const QTableWidgetItem* marker = m_table->item(row, 3);
    if (marker && !marker->text().trimmed().isEmpty())
      spec.markers.push_back({marker->text().trimmed().toStdString(), row});
  }
  return spec;
}

bool TrajectoryPanel::check() {
  m_prepared.reset();
  m_preview.reset();
  m_first_pose.resize(0);
  m_overlay = {};
  QString error;
  const planning::PathSpec spec = tableSpec(error);
  if (error.isEmpty()) {
    try {
      planning::FeedSettings feed;
      feed.speed_m_s = feedSpeed();
      feed.begin_m = m_model.feed.travel_min_m;
      auto run = std::make_unique<planning::PathExecution>(m_model, planning::Path(spec), feed);
      m_preview = std::make_unique<planning::TipFollowingPlanner>(run->planner());
      m_feed_begin = run->feedBegin();
      m_feed_end = run->feedEnd();
      m_first_pose = run->firstPose();
      if (m_clearance) {
        const auto issue = env::checkPathClearance(run->planner(), m_feed_begin, m_feed_end, *m_clearance, m_env->margin_m,
                                                   env::FixtureSettings{}.tracking_m);
        if (issue) throw std::runtime_error(issue->message);
      }
      const double length_mm = run->path().length() * 1000.0, feed_mm = (m_feed_end - m_feed_begin) * 1000.0;
      const QString warning = run->warnings().empty() ? QString() : QString::fromStdString(run->warnings().front());
      m_prepared = std::move(run);
      setStatus([length_mm, feed_mm, warning] {
        QString text = tr("Path of %1 mm checked: the tip traces it over %2 mm of feed.").arg(length_mm, 0, 'f', 0).arg(feed_mm, 0, 'f', 0);
        if (!warning.isEmpty()) text += QLatin1Char(' ') + tr("Warning: %1").arg(warning);
        return text;
      }, false);
    } catch (const std::exception& e) {
      error = tr("Refused: %1").arg(QString::fromStdString(e.what()));
    }
  }
  if (!error.isEmpty()) {
    setStatus(error, true);
    emit overlayChanged(m_overlay);
    return false;
  }
  // The path, its markers and the swept shape for the 3D view.
  const planning::Path& path = m_prepared->path();
  for (const Eigen::Vector3d& p : path.polyline(0.01)) m_overlay.polyline.push_back(p);
  for (const planning::Marker& m : path.markers()) m_overlay.markers.push_back(m.point_m);
  planning::TipFollowingPlan plan;
  plan.resize(m_model.joints());
  for (int k = 0; k <= kSweptShapes; ++k) {
    m_preview->plan(m_feed_begin + (m_feed_end - m_feed_begin) * k / kSweptShapes, plan);
    m_overlay.swept.push_back(shapeOf(plan));
  }
  updatePreview();
  emit pathPrepared();
  return true;
}

std::unique_ptr<planning::PathExecution> TrajectoryPanel::takePrepared() { return std::move(m_prepared); }

void TrajectoryPanel::setEnvironment(std::shared_ptr<const env::Environment> environment) {
  m_env = std::move(environment);
  m_clearance = m_env ? std::make_unique<env::Clearance>(*m_env, m_model) : nullptr;
}

void TrajectoryPanel::updatePreview() {
  if (!m_preview) return;
  planning::TipFollowingPlan plan;
  plan.resize(m_model.joints());
  const double f = m_feed_begin + (m_feed_end - m_feed_begin) * m_scrub->value() / kScrubSteps;
  m_preview->plan(f, plan);
  m_overlay.preview = shapeOf(plan);
  m_scrub->setToolTip(tr("Feed %1 mm: tip at %2 mm along the path").arg(f * 1000.0, 0, 'f', 0).arg(plan.tip_s_m * 1000.0, 0, 'f', 0));
  emit overlayChanged(m_overlay);
}

void TrajectoryPanel::showSnapshot(const runtime::ArmSnapshot& s) {
  const runtime::ArmSnapshot::PathState& p = s.path;
  m_loaded = p.loaded;
  if (!p.loaded) {
    updateButtons(planning::PathPhase::kIdle, false);
    return;
  }
  m_progress->setValue(static_cast<int>(std::lround(p.progress * 1000.0)));
  if (s.t_s - m_readout_t_s >= kReadoutPeriodS || s.t_s < m_readout_t_s || p.phase != m_phase) {
    m_readout_t_s = s.t_s;
    // Whole millimetres: a tip just behind the path's start reads 0, not -0 (number_text.h).
    m_arc->setText(tr("Tip at %1 mm along the path, feed %2 mm")
                       .arg(fixedText(p.tip_s_m * 1000.0, 0))
                       .arg(fixedText(p.feed_ref_m * 1000.0, 0)));
    m_deviation->setText(tr("Deviation: tip %1 mm, worst joint centre %2 mm (joint %3)")
                             .arg(fixedText(p.tip_error_m * 1000.0, 1))
                             .arg(fixedText(p.max_center_error_m * 1000.0, 1))
                             .arg(p.worst_joint));
  }
  if (p.refusals != m_refusals_seen) {
    m_refusals_seen = p.refusals;
    setStatus(tr("Start refused: %1").arg(QString::fromUtf8(p.refusal.data())), true);
  } else if (p.phase != m_phase) {
    switch (p.phase) {
      case planning::PathPhase::kFeedingIn: setStatus([] { return tr("Feeding in."); }, false); break;
      case planning::PathPhase::kReversing: setStatus([] { return tr("Backing out along the path."); }, false); break;
      case planning::PathPhase::kPaused: setStatus([] { return tr("Paused."); }, false); break;
      case planning::PathPhase::kAtEnd: setStatus([] { return tr("At the end of the path."); }, false); break;
      case planning::PathPhase::kDone: setStatus([] { return tr("Back at the start."); }, false); break;
      case planning::PathPhase::kStopped: setStatus([] { return tr("Stopped."); }, false); break;
      case planning::PathPhase::kIdle: break;
    }
  }
  updateButtons(p.phase, true);
}

void TrajectoryPanel::updateButtons(planning::PathPhase phase, bool loaded) {
  m_phase = phase;
  using P = planning::PathPhase;
  const bool moving = phase == P::kFeedingIn || phase == P::kReversing;
  m_start->setEnabled(!moving && phase != P::kPaused && phase != P::kAtEnd);
  m_pause->setEnabled(loaded && (moving || phase == P::kPaused));
  m_pause->setText(phase == P::kPaused ? tr("Resume") : tr("Pause"));
  m_reverse->setEnabled(loaded && (phase == P::kFeedingIn || phase == P::kPaused || phase == P::kAtEnd));
  m_stop->setEnabled(loaded && (moving || phase == P::kPaused || phase == P::kAtEnd));
  m_to_start->setEnabled(m_first_pose.size() > 0 && !moving);
  // No editing while a path runs.
  m_path_box->setEnabled(!moving && phase != P::kPaused);
}

void TrajectoryPanel::setStatus(const QString& text, bool error) {
  setStatus([text] { return text; }, error);
}

void TrajectoryPanel::setStatus(std::function<QString()> text, bool error) {
  m_status_text = std::move(text);
  m_status_error = error;
  m_status->setText(m_status_text());
  m_status->setStyleSheet(error ? QStringLiteral("color: #d04040;") : QString());
}

void TrajectoryPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

QString TrajectoryPanel::statusText() const { return m_status_text ? m_status_text() : QString(); }
double TrajectoryPanel::progressPercent() const { return m_progress->value() / 10.0; }
QString TrajectoryPanel::deviationText() const { return m_deviation->text(); }
int TrajectoryPanel::waypointCount() const { return m_table->rowCount(); }
double TrajectoryPanel::feedSpeed() const { return m_speed->value() / 1000.0; }
void TrajectoryPanel::setFeedSpeed(double m_s) { m_speed->setValue(m_s * 1000.0); }
void TrajectoryPanel::setPreviewFraction(double fraction) {
  m_scrub->setValue(static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * kScrubSteps)));
}

}  // namespace cdhm::widgets
