#include "widgets/live_chart_widget.h"

#include <QCategoryAxis>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QEvent>
#include <QComboBox>
#include <QFile>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QMouseEvent>
#include <QPushButton>
#include <QTimer>
#include <QValueAxis>
#include <QVBoxLayout>
#include <QFileDialog>
#include <QTextStream>
#include <algorithm>
#include <cmath>

#include "core/model/units.h"
#include "widgets/number_text.h"

namespace cdhm::widgets {
namespace {
constexpr int kMaxWindowS = 120;
}  // namespace

LiveChartWidget::LiveChartWidget(const model::ArmModel& model, QWidget* parent) : QWidget(parent), m_arm(model) {
  m_chart = new QChart();
  m_chart->legend()->setAlignment(Qt::AlignTop);
  m_x = new QValueAxis();
  m_y = new QCategoryAxis();

  m_chart->addAxis(m_x, Qt::AlignBottom);
  m_chart->addAxis(m_y, Qt::AlignLeft);
  applyTimeTicks();
  // Paused, a zoom or a scroll gets round ticks of its own range (live, the ranges are ours).
  connect(m_x, &QValueAxis::rangeChanged, this, [this](qreal lo, qreal hi) {
    if (!m_paused) return;
    const NiceAxis t = niceAxis(lo, hi, 6);
    applyNiceTicks(*m_x, t.step, t.decimals);
  });
  connect(m_y, &QValueAxis::rangeChanged, this, [this](qreal lo, qreal hi) {
    if (m_paused) applyNiceLabels(*m_y, niceAxis(lo, hi, 6));
  });
  m_view = new QChartView(m_chart, this);
  m_view->setRenderHint(QPainter::Antialiasing, false);
  m_view->viewport()->installEventFilter(this);
  m_mode_box = new QComboBox(this);
  m_mode_box->addItems({QString(), QString(), QString()});
  m_window_box = new QComboBox(this);
  for (int s : {10, 30, 60, 120}) m_window_box->addItem(QString(), s);
  m_window_box->setCurrentIndex(1);
  // The signal picker: which joint the chart shows (it also follows the joint clicked in the 3D
  // view and the joint the operator moves).
  m_joint_box = new QComboBox(this);
  m_joint_box->setObjectName("chartJoint");
  for (int i = 1; i <= model.joints(); ++i) m_joint_box->addItem(QString(), i);
  m_stale = new QLabel(this);
  m_stale->setObjectName("chartStale");
  m_stale->setStyleSheet("QLabel { background: #5d5d5d; color: white; padding: 4px; }");
  m_stale->setWordWrap(true);
  m_stale->hide();
  m_pause_box = new QCheckBox(this);
  m_cursor_label = new QLabel(this);
  auto* csv = m_csv = new QPushButton(this);
  auto* png = m_png = new QPushButton(this);
  auto* bar = new QHBoxLayout;
  bar->addWidget(m_mode_box);
  bar->addWidget(m_joint_box);
  bar->addWidget(m_window_box);
  bar->addWidget(m_pause_box);
  bar->addWidget(m_cursor_label, 1);
  bar->addWidget(csv);
  bar->addWidget(png);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(bar);
  layout->addWidget(m_stale);
  layout->addWidget(m_view, 1);
  connect(m_mode_box, &QComboBox::currentIndexChanged, this, [this] { rebuildSeries(); });
  connect(m_joint_box, &QComboBox::activated, this, [this](int index) { selectJoint(index + 1); });
  connect(m_window_box, &QComboBox::currentIndexChanged, this, [this] { setWindowSeconds(m_window_box->currentData().toInt()); });
  connect(m_pause_box, &QCheckBox::toggled, this, &LiveChartWidget::setPaused);
  connect(csv, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export the visible range"), {}, tr("CSV (*.csv)"));
    QString err;
    if (!f.isEmpty() && !exportCsv(f, err)) m_cursor_label->setText(err);
  });
  connect(png, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export the chart"), {}, tr("PNG (*.png)"));
    QString err;
    if (!f.isEmpty() && !exportPng(f, err)) m_cursor_label->setText(err);
  });
  m_timer = new QTimer(this);
  m_timer->setInterval(100);  // 10 Hz: a 30 s window moves 1 px per ~20 ms; 10 Hz reads as smooth and costs a quarter of 25 Hz
  connect(m_timer, &QTimer::timeout, this, &LiveChartWidget::refresh);
  m_timer->start();
  retranslate();
}

void LiveChartWidget::retranslate() {
  m_x->setTitleText(m_recording_time ? tr("t (s, recording time)") : tr("t (s, relative to now)"));
  m_mode_box->setItemText(0, tr("Angles (deg)"));
  m_mode_box->setItemText(1, tr("Elongations (mm)"));
  m_mode_box->setItemText(2, tr("Tip position (mm)"));
  for (int k = 0; k < m_window_box->count(); ++k) m_window_box->setItemText(k, tr("%1 s").arg(m_window_box->itemData(k).toInt()));
  for (int k = 0; k < m_joint_box->count(); ++k) m_joint_box->setItemText(k, tr("Joint %1").arg(k + 1));
  m_joint_box->setToolTip(tr("The joint the chart shows (also: click it in the 3D view)"));
  m_pause_box->setText(tr("Pause"));
  m_csv->setText(tr("Export CSV…"));
  m_png->setText(tr("Export PNG…"));
  m_cursor_label->setText(cursorText());
  rebuildSeries();  // series names and the axis title
}

void LiveChartWidget::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

void LiveChartWidget::setRecordingTime(bool on) {
  if (on == m_recording_time) return;
  m_recording_time = on;
  if (!on) m_x->setRange(-m_window_s, 0);
  m_x->setTitleText(on ? tr("t (s, recording time)") : tr("t (s, relative to now)"));
  m_dirty = m_moving = true;
}

void LiveChartWidget::setMode(Mode mode) { m_mode_box->setCurrentIndex(static_cast<int>(mode)); }
LiveChartWidget::Mode LiveChartWidget::mode() const { return static_cast<Mode>(m_mode_box->currentIndex()); }

void LiveChartWidget::setWindowSeconds(int seconds) {
  m_window_s = std::clamp(seconds, 1, kMaxWindowS);
  const int idx = m_window_box->findData(m_window_s);
  if (idx >= 0 && idx != m_window_box->currentIndex()) m_window_box->setCurrentIndex(idx);
  m_x->setRange(-m_window_s, 0);
  applyTimeTicks();
  m_dirty = m_moving = true;
}

void LiveChartWidget::applyTimeTicks() {
  // A tick every 2, 5, 10 or 20 s (10, 30, 60, 120 s windows), anchored at 0: set once per window,
  // never per frame (the relative axis keeps its range; a replay's scrolls under fixed ticks).
  const NiceAxis t = niceAxis(-m_window_s, 0, 6);
  applyNiceTicks(*m_x, t.step, t.decimals);
}

void LiveChartWidget::updateValueAxis(double lo, double hi) {
  // Round ends and a label on every step; the range stays while the data fits it (no jump per
  // frame), with at least the sensors' noise as margin (0.1°, 0.2 mm, 2 mm).
  const double margin = mode() == Mode::kAngles ? 0.1 : mode() == Mode::kElongations ? 0.2 : 2.0;
  m_y_nice = followNiceAxis(m_y_nice, m_y_nice_valid, lo, hi, 6, margin);
  m_y_nice_valid = true;
  applyNiceAxis(*m_y, m_y_nice);
  m_y_span = m_y_nice.max - m_y_nice.min;
}

void LiveChartWidget::setPaused(bool paused) {
  m_paused = paused;
  if (m_pause_box->isChecked() != paused) m_pause_box->setChecked(paused);
  // Paused: zoom with a rubber band, scroll with the wheel; live: the fixed relative window.
  m_view->setRubberBand(paused ? QChartView::RectangleRubberBand : QChartView::NoRubberBand);
  if (!paused) {
    m_x->setRange(-m_window_s, 0);
    applyTimeTicks();
    m_dirty = m_moving = true;
  }
}

void LiveChartWidget::selectJoint(int joint) {
  if (joint < 1 || joint > m_arm.joints()) return;
  m_joint = joint;
  m_joint_box->setCurrentIndex(joint - 1);
  rebuildSeries();
}

QString LiveChartWidget::staleText() const { return m_stale->isHidden() ? QString() : m_stale->text(); }

void LiveChartWidget::rebuildSeries() {
  for (QLineSeries* s : m_series) {
    m_chart->removeSeries(s);
    delete s;
  }
  m_series.clear();
  QStringList names;
  const QString j = QString::number(m_joint);
  switch (mode()) {
    case Mode::kAngles:
      names = {tr("α%1 desired").arg(j), tr("α%1").arg(j), tr("β%1 desired").arg(j), tr("β%1").arg(j)};
      m_y->setTitleText(tr("angle (deg)"));
      break;
    case Mode::kElongations:
      for (int local = 0; local < 3; ++local) names << tr("ε cable %1").arg(m_arm.jointCable(m_joint - 1, local) + 1);
      m_y->setTitleText(tr("elongation (mm)"));
      break;
    case Mode::kTip:
      names = {tr("tip x"), tr("tip y"), tr("tip z")};
      m_y->setTitleText(tr("tip (mm)"));
      break;
  }
  for (const QString& n : names) {
    auto* s = new QLineSeries();
    s->setName(n);
    m_chart->addSeries(s);
    // One-pixel cosmetic lines: the raster engine draws them directly, where the theme's 2 px pen
    // goes through QStroker (joins, atan2) for every point: most of the GUI thread's time while
    // holding still (perf, docs/performance.md).
    QPen pen = s->pen();
    pen.setWidth(1);
    pen.setCosmetic(true);
    s->setPen(pen);
    s->attachAxis(m_x);
    s->attachAxis(m_y);
    m_series.push_back(s);
  }
  m_x->setRange(-m_window_s, 0);
  m_y_nice_valid = false;  // another quantity: a range of its own
  m_dirty = m_moving = true;
  refresh();
}

void LiveChartWidget::addSnapshot(const runtime::ArmSnapshot& s) {
  if (m_paused) return;
  // Readings stopped (a CAN fault): the lines end where the data did, under a note with its age;
  // nothing flat is drawn on as if live.
  if (s.stale_since_s >= 0) {
    m_stale->setText(tr("No live data since t = %1 s (%2 s ago): %3")
                         .arg(s.stale_since_s, 0, 'f', 2)
                         .arg(s.t_s - s.stale_since_s, 0, 'f', 0)
                         .arg(QString::fromUtf8(s.fault.text.data())));
    if (m_stale->isHidden()) {
      m_stale->show();
      m_chart->setBackgroundBrush(QColor(200, 200, 200));
    }
    return;
  }
  if (!m_stale->isHidden()) {
    m_stale->hide();
    m_chart->setBackgroundBrush(Qt::white);
  }
  // Time going back: a new run (the console switched arms, its loop starts at 0 again).
  if (s.t_s < m_newest_t) m_samples.clear();
  Sample sample;
  sample.t = s.t_s;
  sample.values.reserve(2 * s.angles_rad.size() + s.eps_m.size() + 3);
  for (Eigen::Index k = 0; k < s.angles_rad.size(); ++k) {
    sample.values.push_back(float(s.desired_rad[k] * kRadToDeg));
    sample.values.push_back(float(s.angles_rad[k] * kRadToDeg));
  }
  for (Eigen::Index j = 0; j < s.eps_m.size(); ++j) sample.values.push_back(float(s.eps_m[j] * 1000));
  for (int k = 0; k < 3; ++k) sample.values.push_back(float(s.tip_m[k] * 1000));
  m_samples.push_back(std::move(sample));
  m_newest_t = s.t_s;
  if (!m_moving && m_drawn_last.size() == m_series.size()) {
    // Moving: beyond 1 % of the y range and beyond the sensors' noise holding still (0.1° of an
    // angle, 0.2 mm of an elongation, 2 mm of the tip: docs/performance.md).
    const double noise = mode() == Mode::kAngles ? 0.1 : mode() == Mode::kElongations ? 0.2 : 2.0;
    const double tol = std::max(0.01 * m_y_span, noise);
    for (std::size_t k = 0; k < m_series.size() && !m_moving; ++k)
      m_moving = std::abs(valueOf(m_samples.back(), int(k)) - m_drawn_last[k]) > tol;
  }
  while (!m_samples.empty() && m_samples.front().t < m_newest_t - kMaxWindowS) m_samples.pop_front();
  m_dirty = true;
}

void LiveChartWidget::clear() {
  m_samples.clear();
  m_newest_t = 0;
  m_y_nice_valid = false;
  m_dirty = m_moving = true;
}

double LiveChartWidget::valueOf(const Sample& s, int series) const {
  const int n = m_arm.angles();
  switch (mode()) {
    case Mode::kAngles: {
      // series 0..3: α desired, α, β desired, β; values are [des0, act0, des1, act1, …].
      const int axis = series / 2, measured = series % 2;
      return s.values[2 * (2 * (m_joint - 1) + axis) + measured];
    }
    case Mode::kElongations: return s.values[2 * n + m_arm.jointCable(m_joint - 1, series)];
    case Mode::kTip: return s.values[2 * n + m_arm.cables() + series];
  }
  return 0;
}

void LiveChartWidget::refresh() {
  // Nothing to draw while nobody can see it (a hidden dock or tab, a minimised window).
  if (!m_dirty || m_paused || !isVisible() || visibleRegion().isEmpty()) return;
  if (!m_moving && m_since_refresh.isValid() && m_since_refresh.elapsed() < 250) return;
  m_since_refresh.start();
  m_moving = false;
  m_dirty = false;
  // Decimate to ≤ 2 points (min and max) per two pixel columns of the plot area: Qt Charts builds
  // a stroked hit-test shape of every series at each refresh (QStroker: atan2 per point), the GUI
  // thread's largest cost (perf); with 1 px lines an envelope per 2 px looks the same.
  const int columns = std::max(50, int(m_chart->plotArea().width()) / 2);
  const double t0 = m_newest_t - m_window_s, per_column = double(m_window_s) / columns;
  double lo = 1e300, hi = -1e300;
  for (size_t k = 0; k < m_series.size(); ++k) {
    QList<QPointF> pts;
    pts.reserve(2 * columns + 2);
    int column = -1;
    QPointF cmin, cmax;
    auto flush = [&] {
      if (column < 0) return;
      if (cmin.x() <= cmax.x()) {
        pts.append(cmin);
        if (cmax != cmin) pts.append(cmax);
      } else {
        pts.append(cmax);
        pts.append(cmin);
      }
    };
    for (const Sample& s : m_samples) {
      if (s.t < t0) continue;
      const QPointF p(m_recording_time ? s.t : s.t - m_newest_t, valueOf(s, int(k)));
      const int c = int((s.t - t0) / per_column);
      if (c != column) {
        flush();
        column = c;
        cmin = cmax = p;
      } else {
        if (p.y() < cmin.y()) cmin = p;
        if (p.y() > cmax.y()) cmax = p;
      }
      lo = std::min(lo, p.y());
      hi = std::max(hi, p.y());
    }
    flush();
    m_series[k]->replace(pts);
  }
  if (m_recording_time) m_x->setRange(t0, m_newest_t);
  if (hi >= lo) updateValueAxis(lo, hi);
  m_drawn_last.assign(m_series.size(), 0.0);
  if (!m_samples.empty())
    for (std::size_t k = 0; k < m_series.size(); ++k) m_drawn_last[k] = valueOf(m_samples.back(), int(k));
}

int LiveChartWidget::seriesCount() const { return static_cast<int>(m_series.size()); }
QList<QPointF> LiveChartWidget::seriesPoints(int k) const { return m_series[k]->points(); }

void LiveChartWidget::setCursor(bool b, double t_rel_s) {
  (b ? m_cursor_b : m_cursor_a) = t_rel_s;
  m_cursor_label->setText(cursorText());
}

QString LiveChartWidget::cursorText() const {
  auto valueAt = [&](double t_rel) {
    // The first series' value at the sample nearest to the cursor.
    const Sample* best = nullptr;
    for (const Sample& s : m_samples)
      if (!best || std::abs(s.t - m_newest_t - t_rel) < std::abs(best->t - m_newest_t - t_rel)) best = &s;
    return best ? valueOf(*best, 0) : std::nan("");
  };
  if (std::isnan(m_cursor_a)) return tr("Click: cursor A, Shift+click: cursor B");
  const double va = valueAt(m_cursor_a);
  if (std::isnan(m_cursor_b)) return tr("A: t %1 s, %2").arg(fixedText(m_cursor_a, 2), fixedText(va, 3));
  const double vb = valueAt(m_cursor_b);
  return tr("A: %1 s  B: %2 s  Δt %3 s  Δ %4 (%5)")
      .arg(fixedText(m_cursor_a, 2), fixedText(m_cursor_b, 2), fixedText(m_cursor_b - m_cursor_a, 3),
           fixedText(vb - va, 3), m_series.empty() ? QString() : m_series[0]->name());
}

bool LiveChartWidget::eventFilter(QObject* watched, QEvent* event) {
  if (watched == m_view->viewport()) {
    if (event->type() == QEvent::MouseButtonPress && !m_paused) {
      auto* e = static_cast<QMouseEvent*>(event);
      const QPointF value = m_chart->mapToValue(e->position());
      setCursor(e->modifiers() & Qt::ShiftModifier, value.x());
      return true;
    }
    if (event->type() == QEvent::Wheel && m_paused) {
      auto* e = static_cast<QWheelEvent*>(event);
      m_chart->scroll(-e->angleDelta().y() / 4.0, 0);
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

bool LiveChartWidget::exportCsv(const QString& path, QString& error) const {
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) {
    error = tr("%1: cannot be written: %2").arg(path, f.errorString());
    return false;
  }
  QTextStream out(&f);
  out << "t_s";
  for (QLineSeries* s : m_series) out << ',' << '"' << s->name() << '"';
  out << '\n';
  const double x0 = m_x->min() + m_newest_t, x1 = m_x->max() + m_newest_t;
  for (const Sample& s : m_samples) {
    if (s.t < x0 || s.t > x1) continue;
    out << QString::number(s.t, 'f', 4);
    for (size_t k = 0; k < m_series.size(); ++k) out << ',' << QString::number(valueOf(s, int(k)), 'g', 8);
    out << '\n';
  }
  return true;
}

bool LiveChartWidget::exportPng(const QString& path, QString& error) {
  if (!m_view->grab().save(path, "PNG")) {
    error = tr("%1: cannot be written").arg(path);
    return false;
  }
  return true;
}

}  // namespace cdhm::widgets
