#pragma once
// The status bar's observer indicator (design/observer.md): what the observer sees now (nothing
// unexplained, a contact on link k with its force, expected or not) and, while the arm is held
// for it, what it decided and when; its tooltip the cables' estimated tensions and the last event.

#include <QLabel>

#include "core/observer/observer.h"
#include "core/runtime/arm_snapshot.h"

namespace cdhm::widgets {

class ObserverIndicator : public QLabel {
  Q_OBJECT
 public:
  /// The look of the indicator: grey (not yet latched), plain, amber (an expected contact), red
  /// (an unexpected contact, or what held the arm while it is held).
  enum class Level { kWaiting, kQuiet, kExpected, kAlarm };
  explicit ObserverIndicator(QWidget* parent = nullptr);
  Level level() const { return m_level; }

 public slots:
  void showSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);
  /// An event the observer decided (Session::observerEvent).
  void showObserverEvent(const cdhm::observer::ObserverEvent& event);

 private:
  void setLook(Level level, const QString& text);
  Level m_level = Level::kWaiting;
  bool m_styled = false;
  // The last event that held the arm, shown while it is held (Holding or Fault) after it.
  bool m_held = false;
  double m_held_t_s = 0;
  QString m_held_text, m_last_text;
};

}  // namespace cdhm::widgets
