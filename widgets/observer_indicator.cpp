#include "widgets/observer_indicator.h"

#include <cmath>

#include "core/session/session.h"

namespace cdhm::widgets {

ObserverIndicator::ObserverIndicator(QWidget* parent) : QLabel(parent) {
  setObjectName("observerIndicator");
  setLook(Level::kWaiting, tr("Observer: waiting for the initial status"));
}

void ObserverIndicator::setLook(Level level, const QString& text) {
  if (text != this->text()) setText(text);
  // The style only when the level changes: a style sheet re-polishes the label (the force's
  // figure changes at the refresh rate during a contact).
  if (level == m_level && m_styled) return;
  m_level = level;
  m_styled = true;
  switch (level) {
    case Level::kWaiting: setStyleSheet("QLabel { color: #9e9e9e; }"); break;
    case Level::kQuiet: setStyleSheet(QString()); break;
    case Level::kExpected: setStyleSheet("QLabel { color: #ffaa28; font-weight: bold; }"); break;
    case Level::kAlarm: setStyleSheet("QLabel { color: white; background: #c62828; font-weight: bold; padding: 0 4px; }"); break;
  }
}

void ObserverIndicator::showObserverEvent(const observer::ObserverEvent& e) {
  const QString text = session::Session::observerEventText(e);
  m_last_text = text;
  if (!e.holds) return;
  m_held = true;
  m_held_t_s = e.t_s;
  using K = observer::ObserverEvent::Kind;
  QString what;
  switch (e.kind) {
    case K::kContact: what = tr("unexpected contact, link %1, %2 N").arg(e.link).arg(std::lround(e.force_N)); break;
    case K::kCableBreak: what = tr("cable %1 broke").arg(e.cable + 1); break;
    case K::kCableSlip: what = tr("cable %1 slipped %2 mm").arg(e.cable + 1).arg(e.slip_mm, 0, 'f', 1); break;
    case K::kOverTension: what = tr("cable %1 at %2 N").arg(e.cable + 1).arg(std::lround(e.force_N)); break;
    case K::kSensor: what = text; break;
  }
  m_held_text = tr("held at t = %1 s: %2").arg(e.t_s, 0, 'f', 2).arg(what);
}

void ObserverIndicator::showSnapshot(const runtime::ArmSnapshot& s) {
  using runtime::State;
  const runtime::ArmSnapshot::ObserverState& o = s.observer;
  // What held the arm stays in view while the arm is held; Start (Running again) clears it, and so
  // does another arm (its control time starts again from 0).
  if (m_held && (s.t_s < m_held_t_s || (s.t_s > m_held_t_s && s.state == State::kRunning))) m_held = false;
  QString tip;
  if (o.valid) {
    int least = 0, most = 0;
    for (int j = 1; j < o.tension_N.size(); ++j) {
      if (o.tension_N[j] < o.tension_N[least]) least = j;
      if (o.tension_N[j] > o.tension_N[most]) most = j;
    }
    // Whole newtons: the tooltip changes (and is rebuilt) only when a figure does.
    tip = tr("Estimated tensions: least cable %1 %2 N, most cable %3 %4 N")
              .arg(least + 1)
              .arg(std::lround(o.tension_N[least]))
              .arg(most + 1)
              .arg(std::lround(o.tension_N[most]));
  }
  if (!m_last_text.isEmpty()) tip += (tip.isEmpty() ? QString() : QStringLiteral("\n")) + tr("Last event: %1").arg(m_last_text);
  if (tip != toolTip()) setToolTip(tip);
  if (m_held && (s.state == State::kHolding || s.state == State::kFault)) return setLook(Level::kAlarm, tr("Observer: %1").arg(m_held_text));
  if (!o.valid) return setLook(Level::kWaiting, tr("Observer: waiting for the initial status"));
  if (o.contact_link > 0)
    return setLook(o.contact_expected ? Level::kExpected : Level::kAlarm,
                   (o.contact_expected ? tr("Contact (expected): link %1, %2 N") : tr("Contact: link %1, %2 N"))
                       .arg(o.contact_link)
                       .arg(std::lround(o.contact_force_N)));
  setLook(Level::kQuiet, tr("Observer: nothing unexplained"));
}

}  // namespace cdhm::widgets
