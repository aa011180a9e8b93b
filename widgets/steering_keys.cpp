#include "widgets/steering_keys.h"

#include <QApplication>
#include <QKeyEvent>

namespace cdhm::widgets {

SteeringKeys::SteeringKeys(QObject* parent) : QObject(parent) {
  // A key released while another application has the focus never reaches us: let go of all.
  connect(qApp, &QGuiApplication::applicationStateChanged, this, [this](Qt::ApplicationState state) {
    if (state != Qt::ApplicationActive) releaseAll();
  });
}

SteeringKeys::~SteeringKeys() { setArmed(false); }

void SteeringKeys::setArmed(bool armed) {
  if (armed == m_armed) return;
  m_armed = armed;
  if (armed) {
    qApp->installEventFilter(this);
  } else {
    qApp->removeEventFilter(this);
    releaseAll();
  }
}

std::uint8_t SteeringKeys::keyBit(int key) {
  switch (key) {
    case Qt::Key_Space: return kDeadMan;
    case Qt::Key_W:
    case Qt::Key_Up: return kIn;
    case Qt::Key_S:
    case Qt::Key_Down: return kBack;
    case Qt::Key_A:
    case Qt::Key_Left: return kLeft;
    case Qt::Key_D:
    case Qt::Key_Right: return kRight;
    case Qt::Key_R: return kUp;
    case Qt::Key_F: return kDown;
    default: return 0;
  }
}

planning::SteerCommand SteeringKeys::command(double feed_m_s, double curvature_rad_per_m) const {
  planning::SteerCommand c;
  if (!deadMan()) return c;
  const auto axis = [this](Key plus, Key minus) { return ((m_held & plus) ? 1.0 : 0.0) - ((m_held & minus) ? 1.0 : 0.0); };
  c.feed_m_s = feed_m_s * axis(kIn, kBack);
  c.yaw_rad_per_m = curvature_rad_per_m * axis(kLeft, kRight);
  c.pitch_rad_per_m = curvature_rad_per_m * axis(kUp, kDown);
  return c;
}

void SteeringKeys::releaseAll() {
  if (m_held == 0) return;
  m_held = 0;
  emit changed();
}

bool SteeringKeys::eventFilter(QObject* watched, QEvent* event) {
  const QEvent::Type type = event->type();
  if (type != QEvent::KeyPress && type != QEvent::KeyRelease && type != QEvent::ShortcutOverride)
    return QObject::eventFilter(watched, event);
  auto* key = static_cast<QKeyEvent*>(event);
  // Only plain keys: a modifier chord (Ctrl+S, Alt+F) is the application's.
  if (key->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) return false;
  if (type == QEvent::KeyPress && (key->key() == Qt::Key_BracketRight || key->key() == Qt::Key_BracketLeft)) {
    if (!key->isAutoRepeat()) emit scaleStep(key->key() == Qt::Key_BracketRight ? 1 : -1);
    return true;
  }
  const std::uint8_t bit = keyBit(key->key());
  if (bit == 0) return false;
  // Taken before any widget or shortcut sees it (a spin box's arrows, a button's Space).
  if (type == QEvent::ShortcutOverride) {
    event->accept();
    return true;
  }
  if (key->isAutoRepeat()) return true;
  const std::uint8_t before = m_held;
  if (type == QEvent::KeyPress) m_held |= bit;
  else m_held &= static_cast<std::uint8_t>(~bit);
  if (m_held != before) emit changed();
  return true;
}

}  // namespace cdhm::widgets
