#include "estop_key.h"

#include <QApplication>
#include <QKeyEvent>
#include <QKeySequenceEdit>

namespace cdhm::console {

EStopKey::EStopKey(QObject* parent, std::function<void()> estop) : QObject(parent), m_estop(std::move(estop)) {
  qApp->installEventFilter(this);
}

EStopKey::~EStopKey() { qApp->removeEventFilter(this); }

bool EStopKey::eventFilter(QObject* watched, QEvent* event) {
  const QEvent::Type t = event->type();
  if ((t != QEvent::KeyPress && t != QEvent::ShortcutOverride) || static_cast<QKeyEvent*>(event)->key() != Qt::Key_Escape)
    return QObject::eventFilter(watched, event);
  if (!QApplication::activeModalWidget()) return false;  // the main window's shortcut does it
  // A key editor would take Esc as a key (its ShortcutOverride, then its key press): not here.
  const bool editor = qobject_cast<QKeySequenceEdit*>(watched) != nullptr;
  if (t == QEvent::ShortcutOverride) return editor;
  // One E-STOP per press: at its first widget (the focus widget, or the window without one); the
  // event may pass the window handle and the focus widget's parents too.
  const QWidget* focus = QApplication::focusWidget();
  if (!static_cast<QKeyEvent*>(event)->isAutoRepeat() && watched->isWidgetType() && (watched == focus || !focus)) m_estop();
  return editor;
}

}  // namespace cdhm::console
