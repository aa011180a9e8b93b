#pragma once
// The console's main window: composes the panels as docks around the 3D view, wires them to the
// session's signals and commands, and keeps the layout and panel settings in QSettings. It owns
// no device, thread or data (the session and the arm connection are owned by main()); it owns the
// connection dialog (Arm → Connect to CAN arm…) and wires it to the arm connection.

#include <QMainWindow>
#include <string>

#include "core/session/session.h"

class QLabel;
class QMenu;
class QAction;

namespace cdhm::widgets {
class ArmViewWidget;
class ConnectionDialog;
class CalibrationWizard;
class CableGaugeWidget;
class LiveChartWidget;
class JointTargetPanel;
class ControllerPanel;
class OperationPanel;
class EventLogWidget;
class StepReadoutWidget;
class TrajectoryPanel;
class SteeringPanel;
class TipCameraWidget;
class CameraFeed;
class SensorConsistencyWidget;
}  // namespace cdhm::widgets

namespace cdhm::console {

class ArmConnection;
class ReplayMode;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  /// With `connection`, the Arm menu switches the session between the simulated arm and a CAN arm;
  /// without it (tests of the panels) the console stays on the session's arm.
  explicit MainWindow(session::Session& session, ArmConnection* connection = nullptr, QWidget* parent = nullptr);
  ~MainWindow() override;

  widgets::JointTargetPanel* targets() const { return m_targets; }
  widgets::CableGaugeWidget* gauges() const { return m_gauges; }
  widgets::LiveChartWidget* chart() const { return m_chart; }
  widgets::OperationPanel* operation() const { return m_operation; }
  widgets::EventLogWidget* eventLog() const { return m_log; }
  /// File menu, for what main() composes into it (the live monitor's action).
  QMenu* fileMenu() const { return m_file_menu; }
  /// Help → About's text: the build's version (core/io/build_version.h), the arm, Qt.
  QString aboutText() const;
  /// Help → System check's findings (app/doctor/system_check.h, what `cdhm doctor` prints) for
  /// this console's arm file and, on a CAN arm, its spec.
  std::string systemCheckText() const;
  widgets::StepReadoutWidget* stepReadout() const { return m_steps; }
  widgets::ControllerPanel* controllerPanel() const { return m_controller; }
  widgets::TrajectoryPanel* trajectoryPanel() const { return m_trajectory; }
  widgets::SteeringPanel* steeringPanel() const { return m_steering; }
  widgets::TipCameraWidget* tipCamera() const { return m_camera; }
  /// The tip camera's frames from a real camera (--camera); its dock shows.
  void setCameraFeed(std::unique_ptr<widgets::CameraFeed> feed);
  /// Shows and raises the trajectory dock.
  void showTrajectoryPanel();
  /// Nullptr where OpenGL is unavailable (the placeholder is shown instead).
  widgets::ArmViewWidget* armView() const { return m_view; }
  /// The dialog of Arm → Connect to CAN arm… (nullptr without an arm connection).
  widgets::ConnectionDialog* connectionDialog() const { return m_connection_dialog; }
  /// File → Open recording…: the replay of a recording in the 3D view, gauges and charts.
  ReplayMode* replay() const { return m_replay; }
  /// Arm → Connect to CAN arm…: shows the dialog.
  void showConnectionDialog();
  /// Arm → Calibrate sensors…: shows the calibration wizard (made on first use; collection on the
  /// simulator offered while the console runs the simulated arm).
  void showCalibrationWizard();
  /// A caption over the 3D view (the demo mode's explanation).
  void setCaption(const QString& text);

  /// The whole window as shown, the 3D view's GL frame included (QWidget::grab leaves it blank).
  QImage screenshot();
  void saveSettings() const;
  /// Checks the language in View → Language ("en" or "zh_CN").
  void setCurrentLanguage(const QString& language);
  void restoreDefaultLayout();

 signals:
  /// The operator chose a language in View → Language ("en" or "zh_CN").
  void languageRequested(const QString& language);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void changeEvent(QEvent* event) override;

 private:
  void buildCentral();
  void buildDocks();
  void buildMenus();
  void connectSnapshots();
  void connectRequests();
  void restoreSettings();
  void retranslate();
  void toggleRecording(bool on);
  void showStatus(const runtime::ArmSnapshot& s);
  void prepareArmSwitch();
  void showArm();
  void showNoArm();
  /// The reason a CAN arm did not connect, in the Connect dialog ("Home the feed" ticked where
  /// that is the reason).
  void showConnectFailure(const QString& reason);
  void connectCan(const QString& spec, double connect_timeout_s, const QString& can_log, bool home_feed);
  void useSimulatedArm();
  /// Replay on or off: every panel says which it shows, the live arm is held and cannot be
  /// commanded (but for E-STOP) until Back to live arm.
  void showReplayMode(bool active);
  session::Session& m_session;
  ArmConnection* m_connection;
  widgets::ConnectionDialog* m_connection_dialog = nullptr;
  widgets::ArmViewWidget* m_view = nullptr;
  widgets::CableGaugeWidget* m_gauges;
  widgets::LiveChartWidget* m_chart;
  widgets::JointTargetPanel* m_targets;
  widgets::ControllerPanel* m_controller;
  widgets::OperationPanel* m_operation;
  widgets::EventLogWidget* m_log;
  widgets::StepReadoutWidget* m_steps;
  widgets::SensorConsistencyWidget* m_sensors = nullptr;
  widgets::TrajectoryPanel* m_trajectory = nullptr;
  widgets::SteeringPanel* m_steering = nullptr;
  widgets::TipCameraWidget* m_camera = nullptr;
  void showCameraWhenUseful();
  QLabel *m_caption, *m_replay_banner, *m_status_state, *m_status_loop, *m_status_bus, *m_status_rec;
  QByteArray m_default_state;
  QMenu *m_file_menu = nullptr, *m_view_menu = nullptr, *m_language_menu = nullptr, *m_arm_menu = nullptr;
  QAction *m_connect_can = nullptr, *m_use_simulated = nullptr;
  QAction* m_calibrate = nullptr;
  widgets::CalibrationWizard* m_calibration_wizard = nullptr;
  QAction* m_record = nullptr;
  ReplayMode* m_replay = nullptr;
  QAction* m_open_recording = nullptr;
  QAction* m_open_mcap = nullptr;
  QAction *m_quit = nullptr, *m_iso = nullptr, *m_top = nullptr, *m_side = nullptr, *m_restore = nullptr;
  QMenu* m_help_menu = nullptr;
  QAction *m_about = nullptr, *m_system_check = nullptr;
  // main_window_menus.cpp: the menus, their texts, Help → About (the build's version).
  void buildHelpMenu();
  void retranslateMenus();
};

}  // namespace cdhm::console
