#include "widgets/steering_keys.h"

#include <QApplication>
#include <QKeyEvent>
#include <QKeySequence>

namespace cdhm::widgets {

SteeringKeys::SteeringKeys(QObject* parent) : QObject(parent) {
  for (int a = 0; a < kActions; ++a) m_keys[a] = defaultKey(static_cast<Action>(a));
  // A key released while another application has the focus never reaches us: let go of all.
  connect(qApp, &QGuiApplication::applicationStateChanged, this, [this](Qt::ApplicationState state) {
    if (state != Qt::ApplicationActive) {
      releaseAll();
      m_draining = 0;
      if (!m_armed) qApp->removeEventFilter(this);
    }
  });
}

SteeringKeys::~SteeringKeys() { qApp->removeEventFilter(this); }

void SteeringKeys::setArmed(bool armed) {
  if (armed == m_armed) return;
  m_armed = armed;
  if (armed) {
    m_draining = 0;
    qApp->installEventFilter(this);
  } else {
    // Keys still held when steering ends (an E-STOP with the dead-man down) are swallowed until
    // they are let go: else the held Space's auto-repeat would reach whatever button the focus
    // moved to when steering ended (the E-STOP button, Acknowledge, Start) and click it on release.
    m_draining = m_held;
    releaseAll();
    if (m_draining == 0) qApp->removeEventFilter(this);
  }
}

const char* SteeringKeys::actionName(Action a) {
  static const char* const names[kActions] = {"deadman", "in", "back", "left", "right", "up", "down", "faster", "slower"};
  return names[a];
}

int SteeringKeys::defaultKey(Action a) {
  static const int keys[kActions] = {Qt::Key_Space, Qt::Key_W, Qt::Key_S, Qt::Key_A, Qt::Key_D,
                                     Qt::Key_R,     Qt::Key_F, Qt::Key_BracketRight, Qt::Key_BracketLeft};
  return keys[a];
}

bool SteeringKeys::setKey(Action a, int key, QString* why) {
  const auto refuse = [&](const QString& reason) {
    if (why) *why = reason;
    return false;
  };
  if (key == 0 || key == Qt::Key_unknown) return refuse(tr("no key"));
  if (key == Qt::Key_Escape) return refuse(tr("Esc is E-STOP"));
  if (key == Qt::Key_Shift || key == Qt::Key_Control || key == Qt::Key_Alt || key == Qt::Key_Meta)
    return refuse(tr("a modifier key cannot steer"));
  if (key == Qt::Key_Up || key == Qt::Key_Down || key == Qt::Key_Left || key == Qt::Key_Right)
    return refuse(tr("the arrow keys are the second keys of feeding and turning"));
  for (int b = 0; b < kActions; ++b)
    if (b != a && m_keys[b] == key)
      return refuse(tr("%1 is already the key of another action").arg(QKeySequence(key).toString(QKeySequence::NativeText)));
  releaseAll();
  m_keys[a] = key;
  return true;
}

QString SteeringKeys::keyText(Action a) const { return QKeySequence(m_keys[a]).toString(QKeySequence::NativeText); }

std::uint8_t SteeringKeys::keyBit(int key) const {
  if (key == m_keys[kActDeadMan]) return kDeadMan;
  if (key == m_keys[kActIn] || key == Qt::Key_Up) return kIn;
  if (key == m_keys[kActBack] || key == Qt::Key_Down) return kBack;
  if (key == m_keys[kActLeft] || key == Qt::Key_Left) return kLeft;
  if (key == m_keys[kActRight] || key == Qt::Key_Right) return kRight;
  if (key == m_keys[kActUp]) return kUp;
  if (key == m_keys[kActDown]) return kDown;
  return 0;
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
  if (key->key() == m_keys[kActFaster] || key->key() == m_keys[kActSlower]) {
    if (type == QEvent::ShortcutOverride) event->accept();
    if (type == QEvent::KeyPress && !key->isAutoRepeat()) emit scaleStep(key->key() == m_keys[kActFaster] ? 1 : -1);
    return true;
  }
  const std::uint8_t bit = keyBit(key->key());
  if (bit == 0) return false;
  if (!m_armed) {  // draining: only the keys held when steering ended, until their release
    if (!(m_draining & bit)) return false;
    if (type == QEvent::ShortcutOverride) {
      event->accept();
      return true;
    }
    if (type == QEvent::KeyPress && !key->isAutoRepeat()) {  // a new press: its release was missed
      m_draining &= static_cast<std::uint8_t>(~bit);
      if (m_draining == 0) qApp->removeEventFilter(this);
      return false;
    }
    if (type == QEvent::KeyRelease && !key->isAutoRepeat()) m_draining &= static_cast<std::uint8_t>(~bit);
    if (m_draining == 0) qApp->removeEventFilter(this);
    return true;
  }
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
