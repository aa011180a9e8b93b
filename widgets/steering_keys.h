#pragma once
// The keyboard as a steering input (issue 15): while armed, an application-wide event filter takes
// the steering keys, whatever has the focus; Esc is left alone (it is E-STOP everywhere). Steering
// happens only while the dead-man key is held; letting it go, or the application losing the focus
// (a key release would never arrive), releases everything at once. Auto-repeated presses are
// ignored: a key is held from its press to its release.
//
//   Space (hold)        dead-man
//   W or Up / S or Down feed in / feed back
//   A or Left / D or Right  yaw: turn the tip toward its +y (left) / −y (right)
//   R / F               pitch: turn the tip toward its +z (up) / −z (down)
//   ] / [               speed scale up / down by 10 %
// The first key of each action can be changed (setKey; the console keeps them in its settings,
// "steering/keys/<action>"); the arrows stay as second keys. Esc cannot be taken, nor one key for
// two actions.

#include <QObject>
#include <QString>
#include <cstdint>

#include "core/planning/live_steering.h"

namespace cdhm::widgets {

class SteeringKeys : public QObject {
  Q_OBJECT
 public:
  enum Key : std::uint8_t { kDeadMan = 1, kIn = 2, kBack = 4, kLeft = 8, kRight = 16, kUp = 32, kDown = 64 };

  /// The actions whose key can be changed, in this order.
  enum Action : std::uint8_t { kActDeadMan, kActIn, kActBack, kActLeft, kActRight, kActUp, kActDown, kActFaster, kActSlower, kActions };
  /// The settings key of an action ("deadman", "in", …) and its default key.
  static const char* actionName(Action a);
  static int defaultKey(Action a);

  explicit SteeringKeys(QObject* parent = nullptr);
  /// The key of `a` (a Qt::Key). False (nothing changed) for Esc, no key, a modifier, or a key
  /// another action has; `why` says which.
  bool setKey(Action a, int key, QString* why = nullptr);
  int key(Action a) const { return m_keys[a]; }
  /// "Space", "W", … as shown to the operator.
  QString keyText(Action a) const;
  ~SteeringKeys() override;

  /// Takes the steering keys from now on (an event filter on the application), or gives them back;
  /// keys still held then are swallowed until they are let go.
  void setArmed(bool armed);
  bool armed() const { return m_armed; }
  bool deadMan() const { return (m_held & kDeadMan) != 0; }
  /// The keys held (Key bits).
  std::uint8_t held() const { return m_held; }
  /// What the held keys ask for at feed speed `feed_m_s` and curvature `curvature_rad_per_m`: zero
  /// without the dead-man.
  planning::SteerCommand command(double feed_m_s, double curvature_rad_per_m) const;
  /// Lets every key go (changed() if any was held).
  void releaseAll();

 signals:
  /// A steering key went down or up, or all were let go.
  void changed();
  /// ] (+1) or [ (−1).
  void scaleStep(int direction);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  std::uint8_t keyBit(int key) const;
  int m_keys[kActions];
  bool m_armed = false;
  std::uint8_t m_held = 0;
  std::uint8_t m_draining = 0;  // keys held when disarmed, swallowed until released (Key bits)
};

}  // namespace cdhm::widgets
