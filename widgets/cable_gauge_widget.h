#pragma once
// 36 cable elongation gauges grouped by joint (three each): ε in mm against ε_d and the safe band,
// the live puller/follower role, slack and over-stretch alarms; a tooltip per gauge.

#include <QWidget>
#include <vector>

#include "core/runtime/arm_snapshot.h"

namespace cdhm::widgets {

class CableGaugeWidget : public QWidget {
  Q_OBJECT
 public:
  enum class Alarm { kNone, kSlack, kOverStretched };
  explicit CableGaugeWidget(const model::ArmModel& model, QWidget* parent = nullptr);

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
  /// The number on cable j's bar (ε − ε_d, mm, one decimal; never "-0.0") and its tooltip.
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

 private:
  const model::ArmModel& m_arm;
  double m_band_m = 0.002;
  std::vector<double> m_eps_m, m_tension_N, m_motor_m;
  std::vector<control::CableRole> m_roles;
  std::vector<Alarm> m_alarms;  // as last told (bandChanged)
  struct Painted {
    double eps_m, tension_N, motor_m;
    control::CableRole role;
  };
  std::vector<Painted> m_painted;  // what the last repaint showed
  double m_t_s = 0, m_stale_since_s = -1;
};

}  // namespace cdhm::widgets
