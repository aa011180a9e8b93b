#include "widgets/cable_gauge_widget.h"

#include <QActionGroup>
#include <QContextMenuEvent>
#include <QHelpEvent>
#include <QMenu>
#include <QPainter>
#include <QToolTip>
#include <cmath>
#include <numbers>

#include "widgets/arm_scene.h"
#include "widgets/number_text.h"

namespace cdhm::widgets {

CableGaugeWidget::CableGaugeWidget(const model::ArmModel& model, QWidget* parent)
    : QWidget(parent),
      m_arm(model),
      m_eps_m(model.cables(), 0.0),
      m_tension_N(model.cables(), std::nan("")),
      m_motor_m(model.cables(), 0.0),
      m_est_N(model.cables(), std::nan("")),
      m_roles(model.cables(), control::CableRole::kPuller),
      m_alarms(model.cables(), Alarm::kNone),
      m_painted(model.cables(), Painted{0.0, std::nan(""), 0.0, std::nan(""), control::CableRole::kPuller}) {
  setMinimumHeight(150);
  setMouseTracking(true);
}

void CableGaugeWidget::setSafeBand(double band_m) {
  m_band_m = band_m;
  update();
}

void CableGaugeWidget::setShow(Show show) {
  m_show = show;
  update();
}

void CableGaugeWidget::contextMenuEvent(QContextMenuEvent* e) {
  QMenu menu(this);
  auto* group = new QActionGroup(&menu);
  QAction* eps = menu.addAction(tr("Show elongation ε − ε_d (mm)"));
  QAction* tension = menu.addAction(tr("Show estimated tension (N, the observer)"));
  for (QAction* a : {eps, tension}) {
    a->setCheckable(true);
    group->addAction(a);
  }
  (m_show == Show::kElongation ? eps : tension)->setChecked(true);
  const QAction* chosen = menu.exec(e->globalPos());
  if (chosen) setShow(chosen == eps ? Show::kElongation : Show::kTension);
}

void CableGaugeWidget::showSnapshot(const runtime::ArmSnapshot& s) {
  // Repainted only for a visible change: 0.1 mm of elongation (the numbers' last digit; holding
  // still the sensors' noise moves ε by up to 0.16 mm between snapshots), a role, 1 N of tension
  // or 0.1 mm of motor travel.
  auto differs = [](double a, double b, double tol) { return std::isnan(a) != std::isnan(b) || std::abs(a - b) > tol; };
  // Stale data (readings stopped): greyed, with its age (a change of a second is a change).
  const double stale_since = s.stale_since_s;
  bool changed = (stale_since >= 0) != (m_stale_since_s >= 0) ||
                 (stale_since >= 0 && std::floor(s.t_s - stale_since) != std::floor(m_t_s - m_stale_since_s));
  m_stale_since_s = stale_since;
  m_t_s = s.t_s;
  if (stale_since >= 0) {
    if (changed) update();
    return;
  }
  // The values are always the newest (tooltips, colours, alarms); the repaint waits for a change
  // from what was last painted.
  for (int j = 0; j < m_arm.cables(); ++j) {
    const double est = s.observer.valid ? s.observer.tension_N[j] : std::nan("");
    changed = changed || differs(s.eps_m[j], m_painted[j].eps_m, 1e-4) || s.roles[j] != m_painted[j].role ||
              differs(s.tension_N[j], m_painted[j].tension_N, 1.0) || differs(s.motor_m[j], m_painted[j].motor_m, 1e-4) ||
              (m_show == Show::kTension && differs(est, m_painted[j].est_N, 1.0));  // shown only then
    m_est_N[j] = est;
    m_eps_m[j] = s.eps_m[j];
    m_tension_N[j] = s.tension_N[j];
    m_motor_m[j] = s.motor_m[j];
    m_roles[j] = s.roles[j];
  }
  // Band breaches and returns while the arm runs, each once, for the event log (before the latch
  // and while pretensioning the elongations mean nothing yet).
  for (int j = 0; j < m_arm.cables(); ++j) {
    const Alarm a = alarm(j);
    if (a == m_alarms[j]) continue;
    if (s.state != runtime::State::kRunning && s.state != runtime::State::kHolding) {
      m_alarms[j] = a;
      continue;
    }
    const QString eps = tr("%1 mm").arg(fixedText((m_eps_m[j] - m_arm.controller.eps_desired_m) * 1000, 2));
    if (a == Alarm::kNone)
      emit bandChanged(tr("t = %1 s: cable %2 back within the ±%3 mm band (ε − ε_d %4)").arg(s.t_s, 0, 'f', 2).arg(j + 1).arg(m_band_m * 1000, 0, 'f', 1).arg(eps));
    else
      emit bandChanged(tr("t = %1 s: cable %2 %3: ε − ε_d %4, beyond the ±%5 mm band")
                           .arg(s.t_s, 0, 'f', 2)
                           .arg(j + 1)
                           .arg(a == Alarm::kSlack ? tr("slackening") : tr("over-stretched"))
                           .arg(eps)
                           .arg(m_band_m * 1000, 0, 'f', 1));
    m_alarms[j] = a;
  }
  if (!changed) return;
  for (int j = 0; j < m_arm.cables(); ++j) m_painted[j] = {m_eps_m[j], m_tension_N[j], m_motor_m[j], m_est_N[j], m_roles[j]};
  update();
}

int CableGaugeWidget::worstCable() const {
  int worst = 0;
  for (int j = 1; j < m_arm.cables(); ++j)
    if (std::abs(m_eps_m[j] - m_arm.controller.eps_desired_m) > std::abs(m_eps_m[worst] - m_arm.controller.eps_desired_m)) worst = j;
  return worst;
}

QString CableGaugeWidget::summaryText() const {
  if (stale()) return tr("No live data for %1 s: the last values, greyed").arg(m_t_s - m_stale_since_s, 0, 'f', 0);
  if (m_show == Show::kTension) return tensionSummaryText();
  const int w = worstCable();
  return tr("Worst: cable %1 (J%2) %3 mm from ε_d    Bars: ε − ε_d, ±%4 mm; green: the ±%5 mm band; red frame: outside it; P puller, F follower")
      .arg(w + 1)
      .arg(w % m_arm.joints() + 1)
      .arg(fixedText((m_eps_m[w] - m_arm.controller.eps_desired_m) * 1000, 2))
      .arg(1.5 * m_band_m * 1000, 0, 'f', 1)
      .arg(m_band_m * 1000, 0, 'f', 1);
}

QString CableGaugeWidget::tensionSummaryText() const {
  int least = -1, most = -1;
  for (int j = 0; j < m_arm.cables(); ++j) {
    if (std::isnan(m_est_N[j])) continue;
    if (least < 0 || m_est_N[j] < m_est_N[least]) least = j;
    if (most < 0 || m_est_N[j] > m_est_N[most]) most = j;
  }
  if (least < 0) return tr("Estimated tension: none yet (the observer starts at the initial status: pretension or latch)");
  return tr("Estimated tension (observer): least cable %1 %2 N, most cable %3 %4 N    Bars: 0–%5 N; line: pretension %6 N; "
            "blue under %7 N, red over %5 N")
      .arg(least + 1)
      .arg(oneDecimal(m_est_N[least]))
      .arg(most + 1)
      .arg(oneDecimal(m_est_N[most]))
      .arg(m_arm.cable.max_tension_N, 0, 'f', 0)
      .arg(m_arm.cable.pretension_N, 0, 'f', 0)
      .arg(kSlackTension_N, 0, 'f', 0);
}

QColor CableGaugeWidget::gaugeColor(int j) const { return elongationColor(m_eps_m[j], m_arm.controller.eps_desired_m, m_band_m); }

CableGaugeWidget::Alarm CableGaugeWidget::alarm(int j) const {
  const double d = m_eps_m[j] - m_arm.controller.eps_desired_m;
  if (d < -m_band_m) return Alarm::kSlack;
  if (d > m_band_m) return Alarm::kOverStretched;
  return Alarm::kNone;
}

QChar CableGaugeWidget::roleLetter(int j) const { return m_roles[j] == control::CableRole::kPuller ? 'P' : 'F'; }

QRect CableGaugeWidget::gaugeRect(int j) const {
  // Joints side by side, the joint's three cables (local #1..#3) in its group.
  const int joint = (j % m_arm.joints()), local = j / m_arm.joints();
  const double group_w = double(width() - 10) / m_arm.joints();
  const int bar_w = std::max(6, int(group_w / 3.0) - 4);
  const int x = 5 + int(joint * group_w) + local * (bar_w + 3) + 2;
  return QRect(x, 18, bar_w, height() - 56);
}

void CableGaugeWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  for (int j = 0; j < m_arm.cables(); ++j) {
    const QRect r = gaugeRect(j);
    p.fillRect(r, QColor(40, 42, 48));
    if (m_show == Show::kTension) paintTension(p, j, r);
    else paintElongation(p, j, r);
    p.setPen(palette().windowText().color());
    p.drawText(QRect(r.left() - 2, r.bottom() + 2, r.width() + 4, 14), Qt::AlignHCenter, QString(roleLetter(j)));
    // The number where the bar is wide enough for it.
    if (r.width() >= 30) {
      p.setPen(QColor(235, 235, 235));
      p.drawText(r.adjusted(0, 2, 0, 0), Qt::AlignHCenter | Qt::AlignTop, barText(j));
    }
  }
  if (stale()) p.fillRect(rect(), QColor(128, 128, 128, 150));
  p.setPen(stale() ? QColor(255, 255, 255) : palette().windowText().color());
  p.drawText(QRect(5, height() - 20, width() - 10, 18), Qt::AlignLeft | Qt::AlignVCenter, summaryText());
  // Joint labels.
  for (int i = 0; i < m_arm.joints(); ++i) {
    const QRect a = gaugeRect(i), c = gaugeRect(i + 2 * m_arm.joints());
    p.drawText(QRect(a.left(), 2, c.right() - a.left(), 14), Qt::AlignHCenter, tr("J%1").arg(i + 1));
  }
}

void CableGaugeWidget::paintElongation(QPainter& p, int j, const QRect& r) {
  const double range = 1.5 * m_band_m;  // the bar spans ±1.5 × the safe band
  auto yOf = [&](double eps_rel) {
    const double f = std::clamp((eps_rel + range) / (2 * range), 0.0, 1.0);
    return r.bottom() - int(f * r.height());
  };
  // Safe band and the ε_d line.
  p.fillRect(QRect(QPoint(r.left(), yOf(m_band_m)), QPoint(r.right(), yOf(-m_band_m))), QColor(60, 75, 60));
  p.setPen(QColor(200, 200, 200));
  p.drawLine(r.left(), yOf(0), r.right(), yOf(0));
  // The value as a bar from ε_d.
  const double rel = m_eps_m[j] - m_arm.controller.eps_desired_m;
  const int y0 = yOf(0), y1 = yOf(rel);
  p.fillRect(QRect(QPoint(r.left() + 1, std::min(y0, y1)), QPoint(r.right() - 1, std::max(y0, y1))), gaugeColor(j));
  if (alarm(j) != Alarm::kNone) {
    p.setPen(QPen(QColor(255, 60, 60), 2));
    p.drawRect(r.adjusted(-1, -1, 1, 1));
  }
}

void CableGaugeWidget::paintTension(QPainter& p, int j, const QRect& r) {
  const double max = m_arm.cable.max_tension_N, t = m_est_N[j];
  auto yOf = [&](double tension) { return r.bottom() - int(std::clamp(tension / max, 0.0, 1.0) * r.height()); };
  p.setPen(QColor(200, 200, 200));
  p.drawLine(r.left(), yOf(m_arm.cable.pretension_N), r.right(), yOf(m_arm.cable.pretension_N));
  if (std::isnan(t)) return;
  const QColor c = t < kSlackTension_N ? QColor(60, 120, 255) : t > max ? QColor(255, 60, 60) : t > 0.8 * max ? QColor(255, 170, 40) : QColor(80, 200, 90);
  p.fillRect(QRect(QPoint(r.left() + 1, yOf(t)), QPoint(r.right() - 1, r.bottom())), c);
  if (t < kSlackTension_N || t > max) {
    p.setPen(QPen(QColor(255, 60, 60), 2));
    p.drawRect(r.adjusted(-1, -1, 1, 1));
  }
}

QString CableGaugeWidget::barText(int j) const {
  if (m_show == Show::kTension) return std::isnan(m_est_N[j]) ? QStringLiteral("–") : QString::number(std::lround(m_est_N[j]));
  return oneDecimal((m_eps_m[j] - m_arm.controller.eps_desired_m) * 1000);
}

QString CableGaugeWidget::toolTipText(int j) const {
  const QString value = std::isnan(m_tension_N[j]) ? tr("n/a") : tr("%1 N").arg(oneDecimal(m_tension_N[j]));
  const QString tension = m_source == TensionSource::kNone      ? tr("n/a (not measured)")
                          : m_source == TensionSource::kCurrent ? tr("%1 (read from the drive's current)").arg(value)
                                                                : tr("%1 (simulated truth)").arg(value);
  const QString est = std::isnan(m_est_N[j]) ? tr("n/a") : tr("%1 N").arg(oneDecimal(m_est_N[j]));
  return tr("Cable %1 (joint %2, local #%3)\nHole angle %4°\nε %5 mm (ε_d %6 mm)\nRole: %7\nTension %8\nMotor %9 mm\n"
            "Estimated tension (observer) %10")
      .arg(j + 1)
      .arg(m_arm.cable_joint[j])
      .arg(j / m_arm.joints() + 1)
      .arg(m_arm.hole_angle_rad[j] * 180 / std::numbers::pi, 0, 'f', 0)
      .arg(fixedText(m_eps_m[j] * 1000, 3))
      .arg(m_arm.controller.eps_desired_m * 1000, 0, 'f', 2)
      .arg(m_roles[j] == control::CableRole::kPuller ? tr("puller") : tr("follower"))
      .arg(tension)
      .arg(fixedText(m_motor_m[j] * 1000, 3))
      .arg(est);
}

bool CableGaugeWidget::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip) {
    auto* help = static_cast<QHelpEvent*>(e);
    for (int j = 0; j < m_arm.cables(); ++j) {
      if (!gaugeRect(j).adjusted(-1, 0, 1, 16).contains(help->pos())) continue;
      QToolTip::showText(help->globalPos(), toolTipText(j), this);
      return true;
    }
    QToolTip::hideText();
    e->ignore();
    return true;
  }
  return QWidget::event(e);
}

}  // namespace cdhm::widgets
