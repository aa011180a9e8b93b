#pragma once
// Live charts (Qt Charts): desired vs measured angles of the selected joint, elongations of its
// cables, or the tip position, over a 10/30/60/120 s window. A ring buffer holds the samples; a
// 25 Hz timer hands each visible series its points with one replace(), decimated to at most two
// points per pixel column. Pause to zoom (rubber band) and scroll (wheel); A/B cursors (click,
// shift+click) give Δt and Δvalue; export the visible range to CSV or PNG.

#include <QElapsedTimer>
#include <QWidget>
#include <deque>
#include <vector>

#include "core/runtime/arm_snapshot.h"
#include "widgets/nice_axis.h"

class QChart;
class QChartView;
class QComboBox;
class QCheckBox;
class QLabel;
class QPushButton;
class QLineSeries;
class QTimer;
class QCategoryAxis;
class QValueAxis;

namespace cdhm::widgets {

class LiveChartWidget : public QWidget {
  Q_OBJECT
 public:
  enum class Mode { kAngles = 0, kElongations = 1, kTip = 2 };
  explicit LiveChartWidget(const model::ArmModel& model, QWidget* parent = nullptr);

  void setMode(Mode mode);
  Mode mode() const;
  void setWindowSeconds(int seconds);
  int windowSeconds() const { return m_window_s; }
  void setPaused(bool paused);
  /// The time axis in the snapshots' own time (a replay: recording time) instead of relative to now.
  void setRecordingTime(bool on);
  bool recordingTime() const { return m_recording_time; }
  bool paused() const { return m_paused; }
  /// Sets cursor A or B at a time (s, relative to the newest sample: ≤ 0).
  void setCursor(bool b, double t_rel_s);
  QString cursorText() const;

  /// Writes the visible range of the shown series as CSV (t_s, one column per series). Returns
  /// false with `error` set when the file cannot be written.
  bool exportCsv(const QString& path, QString& error) const;
  bool exportPng(const QString& path, QString& error);

  /// The points last handed to series k (for tests).
  int seriesCount() const;
  QList<QPointF> seriesPoints(int k) const;
  int sampleCount() const { return static_cast<int>(m_samples.size()); }
  int selectedJoint() const { return m_joint; }
  /// The value axis as last set: round ends, a label on every step (nice_axis.h).
  const NiceAxis& valueAxis() const { return m_y_nice; }
  /// The note shown while the data is stale (a CAN fault stopped the readings), or empty.
  QString staleText() const;

 public slots:
  void addSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);
  /// Forgets every sample (another source of snapshots: a replay, the live arm again).
  void clear();
  void selectJoint(int joint);
  /// Redraws now (the timer calls it at 10 Hz while the chart is visible).
  void refresh();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void changeEvent(QEvent* e) override;

 private:
  struct Sample {
    double t;
    std::vector<float> values;  // the quantities of every mode for the selected joint
  };
  void rebuildSeries();
  void applyTimeTicks();
  void updateValueAxis(double lo, double hi);
  void retranslate();
  double valueOf(const Sample& s, int series) const;
  const model::ArmModel& m_arm;
  std::deque<Sample> m_samples;
  QChart* m_chart;
  QChartView* m_view;
  QValueAxis* m_x;    // time: fixed at [-window, 0] s live, ticked every nice step
  QCategoryAxis* m_y;  // values: a nice range that moves only when the data leaves it
  NiceAxis m_y_nice;
  bool m_y_nice_valid = false;  // false: the next refresh takes a range of its own
  std::vector<QLineSeries*> m_series;
  QComboBox *m_mode_box, *m_window_box, *m_joint_box;
  QLabel* m_stale;
  QCheckBox* m_pause_box;
  QLabel* m_cursor_label;
  QPushButton *m_csv, *m_png;
  QTimer* m_timer;
  int m_window_s = 30, m_joint = 1;
  bool m_paused = false, m_dirty = false, m_recording_time = false;
  // Redrawn at 10 Hz while a shown value moves by more than 1 % of the y range (and more than the
  // sensors' noise) since the last redraw, else at 4 Hz (the axis still scrolls).
  bool m_moving = true;
  std::vector<double> m_drawn_last;  // the newest value of each series at the last redraw
  double m_y_span = 1;
  QElapsedTimer m_since_refresh;
  double m_cursor_a = std::nan(""), m_cursor_b = std::nan("");
  double m_newest_t = 0;
};

}  // namespace cdhm::widgets
