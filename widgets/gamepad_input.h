#pragma once
// A gamepad as a steering input (issue 15), through SDL2's game-controller API (Debian's libsdl2):
// any controller SDL knows (Xbox, PlayStation, Switch Pro, … and SDL's virtual joystick, which the
// tests use) has the same named sticks, triggers and buttons. Polled on the GUI thread at 100 Hz;
// hot-plug: the first controller attached is used, another is taken when it goes away. A gamepad
// that disconnects lets everything go at once (the feed brakes to a stop and holds).
//
//   RB (right shoulder, hold)  dead-man
//   right trigger / left trigger  feed in / feed back, proportional, up to the panel's feed speed
//   left stick x / y           yaw (left: toward the tip's +y) / pitch (up: toward its +z),
//                              proportional, up to the panel's curvature
//   D-pad up / down            speed scale up / down by 10 %
// Sticks have a radial dead zone of 8 % and triggers one of 5 %, so a pad at rest asks for nothing.

#include <QObject>
#include <QString>
#include <QTimer>

#include "core/planning/live_steering.h"

struct _SDL_GameController;

namespace cdhm::widgets {

class GamepadInput : public QObject {
  Q_OBJECT
 public:
  static constexpr double kStickDeadZone = 0.08;
  static constexpr double kTriggerDeadZone = 0.05;

  /// Starts SDL's game-controller subsystem (reference counted) and polls it. Without it (SDL
  /// cannot start: no such subsystem here) available() is false and nothing else happens.
  explicit GamepadInput(QObject* parent = nullptr);
  ~GamepadInput() override;

  bool available() const { return m_sdl; }
  /// Whether a controller is attached and open, and its name.
  bool connected() const { return m_pad != nullptr; }
  QString name() const { return m_name; }
  bool deadMan() const { return m_dead_man; }
  /// What the pad asks for at most `feed_m_s` and `curvature_rad_per_m`: zero without the dead-man.
  planning::SteerCommand command(double feed_m_s, double curvature_rad_per_m) const;
  /// Reads SDL's events and the pad now (the timer does it every 10 ms while steering, every 0.5 s
  /// otherwise, for hot-plug: setSteering).
  void poll();
  void setSteering(bool steering);

 signals:
  /// The pad's command changed, or its dead-man, or it was attached or went away.
  void changed();
  void connectionChanged(bool connected);
  /// D-pad up (+1) or down (−1).
  void scaleStep(int direction);

 private:
  void openFirst();
  void close();
  bool m_sdl = false;
  _SDL_GameController* m_pad = nullptr;
  int m_pad_instance = -1;
  QString m_name;
  bool m_dead_man = false;
  double m_feed = 0, m_yaw = 0, m_pitch = 0;  // −1..1 after the dead zones
  QTimer m_timer;
};

}  // namespace cdhm::widgets
