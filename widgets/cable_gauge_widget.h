#pragma once
// 36 cable gauges grouped by joint (three each): ε in mm against ε_d and the safe band, or each
// cable's tension as the observer estimates it (N, against the pretension and the safe load); the
// live puller/follower role, slack and over-stretch alarms; a tooltip per gauge (both figures, and
// the arm's own tension: the simulated arm's truth, or what a CAN arm reads from its drives'
// currents, named as such). Right-click switches.

#include <QWidget>
#include <vector>

#include "core/hw/arm.h"
#include "core/runtime/arm_snapshot.h"

namespace cdhm::widgets {

class CableGaugeWidget : public QWidget {
  Q_OBJECT
 public:
  enum class Alarm { kNone, kSlack, kOverStretched };
  /// What the bars show: ε − ε_d (mm), or the observer's estimated tension (N).
  enum class Show { kElongation, kTension };
  explicit CableGaugeWidget(const model::ArmModel& model, QWidget* parent = nullptr);
  void setShow(Show show);
  Show show() const { return m_show; }
  /// The observer's estimate of cable j's tension (N), NaN before its latch.
  double estimatedTension(int j) const { return m_est_N[j]; }
  /// A cable's tension below this reads as slack on the tension bars (blue).
  static constexpr double kSlackTension_N = 5.0;

  /// Where the arm's own tension (the snapshot's) comes from, as the tooltip names it.
  enum class TensionSource { kNone, kTruth, kCurrent };
  void setTensionSource(const hw::ArmCapabilities& arm) {
    m_source = !arm.measures_tension ? TensionSource::kNone : arm.tension_from_current ? TensionSource::kCurrent : TensionSource::kTruth;
  }

  /// Half-width of the safe band around ε_d (m); ±2 mm by default.
  void setSafeBand(double band_m);
  double safeBand() const { return m_band_m; }

  // What is shown for cable j (0-based), for tests and tooltips.
  QColor gaugeColor(int j) const;
  Alarm alarm(int j) const;
  QChar roleLetter(int j) const;
  /// The gauge rectangle of cable j in widget coordinates.
  QRect gaugeRect(int j) const;
  /// The cable furthest from ε_d (0-based) and the legend line under the gauges ("worst: cable 13
  /// +1.14 mm …"), as drawn.
  int worstCable() const;
  QString summaryText() const;
  /// The number on cable j's bar (ε − ε_d, mm, one decimal, never "-0.0"; or the estimated
  /// tension, N, no decimal) and its tooltip.
  QString barText(int j) const;
  QString toolTipText(int j) const;
  /// Whether the gauges show stale data (greyed: a CAN fault stopped the readings).
  bool stale() const { return m_stale_since_s >= 0; }

 public slots:
  void showSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);

 signals:
  /// A cable left the safe band or came back into it (for the event log).
  void bandChanged(const QString& text);

 protected:
  void paintEvent(QPaintEvent*) override;
  bool event(QEvent* e) override;
  QSize sizeHint() const override { return {560, 170}; }
  void contextMenuEvent(QContextMenuEvent* e) override;

 private:
  void paintElongation(QPainter& p, int j, const QRect& r);
  void paintTension(QPainter& p, int j, const QRect& r);
  QString tensionSummaryText() const;
  const model::ArmModel& m_arm;
  double m_band_m = 0.002;
  Show m_show = Show::kElongation;
  std::vector<double> m_eps_m, m_tension_N, m_motor_m, m_est_N;
  TensionSource m_source = TensionSource::kTruth;
  std::vector<control::CableRole> m_roles;
  std::vector<Alarm> m_alarms;  // as last told (bandChanged)
  struct Painted {
    double eps_m, tension_N, motor_m, est_N;
    control::CableRole role;
  };
  std::vector<Painted> m_painted;  // what the last repaint showed
  double m_t_s = 0, m_stale_since_s = -1;
};

}  // namespace cdhm::widgets
