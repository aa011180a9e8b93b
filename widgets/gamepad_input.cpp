#include "widgets/gamepad_input.h"

#include <SDL.h>

#include <algorithm>
#include <cmath>

namespace cdhm::widgets {
namespace {

constexpr int kPollMs = 10;       // while steering
constexpr int kIdlePollMs = 500;  // otherwise: hot-plug and the status only

double axis(SDL_GameController* pad, SDL_GameControllerAxis a) {
  return std::clamp(SDL_GameControllerGetAxis(pad, a) / 32767.0, -1.0, 1.0);
}

// A trigger (0..1) beyond its dead zone, rescaled to 0..1.
double trigger(double v) {
  return v <= GamepadInput::kTriggerDeadZone ? 0.0 : (v - GamepadInput::kTriggerDeadZone) / (1.0 - GamepadInput::kTriggerDeadZone);
}

}  // namespace

GamepadInput::GamepadInput(QObject* parent) : QObject(parent) {
  // Events while another window has the focus too: the console is not a game in a window.
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  // SDL would otherwise catch SIGINT and SIGTERM for itself (an SDL_QUIT event nobody reads): the
  // console would no longer end on `kill` or a service stop.
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  m_sdl = SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER) == 0;
  if (!m_sdl) return;
  openFirst();
  m_timer.setInterval(kIdlePollMs);
  connect(&m_timer, &QTimer::timeout, this, &GamepadInput::poll);
  m_timer.start();
}

GamepadInput::~GamepadInput() {
  close();
  if (m_sdl) SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
}

void GamepadInput::setSteering(bool steering) { m_timer.setInterval(steering ? kPollMs : kIdlePollMs); }

void GamepadInput::openFirst() {
  for (int i = 0; i < SDL_NumJoysticks() && !m_pad; ++i) {
    if (!SDL_IsGameController(i)) continue;
    m_pad = SDL_GameControllerOpen(i);
    if (!m_pad) continue;
    m_pad_instance = SDL_JoystickInstanceID(SDL_GameControllerGetJoystick(m_pad));
    m_name = QString::fromUtf8(SDL_GameControllerName(m_pad));
    emit connectionChanged(true);
    emit changed();
  }
}

void GamepadInput::close() {
  if (!m_pad) return;
  SDL_GameControllerClose(m_pad);
  m_pad = nullptr;
  m_pad_instance = -1;
  m_name.clear();
  m_dead_man = false;
  m_feed = m_yaw = m_pitch = 0;
}

planning::SteerCommand GamepadInput::command(double feed_m_s, double curvature_rad_per_m) const {
  planning::SteerCommand c;
  if (!m_dead_man) return c;
  c.feed_m_s = feed_m_s * m_feed;
  c.yaw_rad_per_m = curvature_rad_per_m * m_yaw;
  c.pitch_rad_per_m = curvature_rad_per_m * m_pitch;
  return c;
}

void GamepadInput::poll() {
  SDL_Event e;
  bool lost = false;
  while (SDL_PollEvent(&e)) {
    if (e.type == SDL_CONTROLLERDEVICEREMOVED && e.cdevice.which == m_pad_instance) lost = true;
    if (e.type == SDL_CONTROLLERBUTTONDOWN && e.cbutton.which == m_pad_instance) {
      if (e.cbutton.button == SDL_CONTROLLER_BUTTON_DPAD_UP) emit scaleStep(1);
      if (e.cbutton.button == SDL_CONTROLLER_BUTTON_DPAD_DOWN) emit scaleStep(-1);
    }
  }
  // The pad went away: everything is let go at once; another one attached is taken.
  if (lost || (m_pad && !SDL_GameControllerGetAttached(m_pad))) {
    close();
    emit connectionChanged(false);
    emit changed();
  }
  if (!m_pad) {
    openFirst();
    if (!m_pad) return;
  }
  const bool dead_man = SDL_GameControllerGetButton(m_pad, SDL_CONTROLLER_BUTTON_RIGHTSHOULDER) != 0;
  const double feed = trigger(axis(m_pad, SDL_CONTROLLER_AXIS_TRIGGERRIGHT)) - trigger(axis(m_pad, SDL_CONTROLLER_AXIS_TRIGGERLEFT));
  // The stick: a radial dead zone, then rescaled so that full deflection is 1. SDL's y grows
  // downward; x left is negative, and left is the tip's +y.
  double x = -axis(m_pad, SDL_CONTROLLER_AXIS_LEFTX), y = -axis(m_pad, SDL_CONTROLLER_AXIS_LEFTY);
  const double r = std::hypot(x, y);
  const double scale = r <= kStickDeadZone ? 0.0 : std::min(1.0, (r - kStickDeadZone) / (1.0 - kStickDeadZone)) / r;
  x *= scale;
  y *= scale;
  if (dead_man != m_dead_man || feed != m_feed || x != m_yaw || y != m_pitch) {
    m_dead_man = dead_man;
    m_feed = feed;
    m_yaw = x;
    m_pitch = y;
    emit changed();
  }
}

}  // namespace cdhm::widgets
