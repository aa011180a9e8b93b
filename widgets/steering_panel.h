#pragma once
// The Steering panel (issue 15): begin and end steering live (follow the leader), the keyboard and a
// gamepad as its inputs (steering_keys.h: hold Space, W/S feed, A/D yaw, R/F pitch; gamepad_input.h:
// hold RB, triggers feed, left stick turns; the gamepad's dead-man wins when held), the feed speed and the
// curvature the keys ask for, and what the control thread makes of it: the feed and its speed, the
// applied curvature (and whether it is clamped), the feed left in the stroke and the cable nearest
// its travel limit as bars, the clamps and the last stop with its reason. It sends the input on
// every change and at 20 Hz while the dead-man is held (the control thread releases the steering
// when it stops coming); the 3D view gets the leader and where the tip is heading.

#include <QWidget>

#include <array>
#include <vector>

#include "core/model/arm_model.h"
#include "core/planning/path_spec.h"
#include "core/runtime/arm_snapshot.h"
#include "widgets/arm_scene.h"
#include "widgets/steering_keys.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTimer;
class QVBoxLayout;

namespace cdhm::widgets {

class BoundedSpinBox;
class GamepadInput;

class SteeringPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SteeringPanel(const model::ArmModel& model, QWidget* parent = nullptr);
  void retranslate();
  /// For the status bar: the input device and the dead-man's state.
  QLabel* statusLabel() const { return m_status; }
  SteeringKeys* keys() const { return m_keys; }
  GamepadInput* gamepad() const { return m_pad; }

  // For tests and scripting.
  QString stateText() const;
  QString stopText() const;
  /// The command the panel asks for now (what it last sent).
  planning::SteerCommand input() const { return m_sent; }
  /// The mode chosen (ArmSnapshot::SteerState::Mode) and the one steering is in.
  int chosenMode() const;
  /// Teach and repeat: the last leader steered (the snapshot's 320 points, exact points of it) as a
  /// path, base frame; empty waypoints before any. Saved as a path file (core/io/path_file.h).
  planning::PathSpec steeredPath() const;
  bool saveSteeredPath(const QString& file);
  /// New keys for the actions of SteeringKeys (in its Action order), checked together (no Esc, no key
  /// twice), applied and kept in the settings; false (nothing changed, said in the log) otherwise.
  /// The Keys… dialog calls it.
  bool setKeys(const std::array<int, SteeringKeys::kActions>& keys);

 public slots:
  void showSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);

 signals:
  /// Begin (or switch to, at rest) a mode: runtime::ArmSnapshot::SteerState::Mode.
  void beginRequested(int mode);
  void endRequested();
  void inputChanged(const cdhm::planning::SteerCommand& command);
  /// Pointing ((0, yaw, pitch) rad/s) and jog (m/s in the base frame): the tip's command.
  void tipChanged(const Eigen::Vector3d& command);
  /// For the event log (an entry refused, a path saved).
  void message(const QString& text);
  /// Repeat: trace the steered path again as a planned path (the Trajectory panel's execution).
  void repeatRequested(const cdhm::planning::PathSpec& path);
  /// The leader and the heading for the 3D view (at most 5 Hz, only while steering or just after).
  void overlayChanged(const cdhm::widgets::ArmScene::PathOverlay& overlay);

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void buildReadouts(QVBoxLayout* layout);
  void connectInputs();
  void loadKeys();
  void editKeys();
  void showMode();
  void sendInput();
  void updateStatus();
  const model::ArmModel& m_arm;
  SteeringKeys* m_keys;
  GamepadInput* m_pad;
  QTimer* m_resend;
  planning::SteerCommand m_sent;
  bool m_active = false;
  runtime::ArmSnapshot::SteerState::Mode m_running_mode = runtime::ArmSnapshot::SteerState::Mode::kFollow;
  double m_last_overlay_t = -1;
  std::uint32_t m_seen_stops = 0;
  QLabel *m_state, *m_feed, *m_curvature, *m_clamps, *m_leader, *m_stop, *m_help, *m_status;
  QLabel *m_speed_label, *m_curv_label, *m_rate_label, *m_feed_bar_label, *m_cable_bar_label, *m_mode_label;
  QPushButton *m_begin, *m_end, *m_save, *m_repeat, *m_keys_button;
  std::vector<Eigen::Vector3d> m_steered;  // the last leader, for teach and repeat
  QCheckBox* m_keyboard;
  BoundedSpinBox *m_speed, *m_curv, *m_rate;
  QComboBox* m_mode;
  QProgressBar *m_feed_bar, *m_cable_bar;
};

}  // namespace cdhm::widgets
