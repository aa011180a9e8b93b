#include "main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QEvent>
#include <QGuiApplication>
#include <QMenu>
#include <QLabel>
#include <QMenuBar>
#include <QPainter>
#include <QSettings>
#include <QShortcut>
#include <QStatusBar>
#include <QVBoxLayout>

#include "arm_connection.h"
#include "estop_key.h"
#include "core/calibration/sim_collection.h"
#include "core/sim/simulated_arm_factory.h"
#include "replay_mode.h"
#include "widgets/arm_view_widget.h"
#include "widgets/cable_gauge_widget.h"
#include "widgets/calibration_wizard.h"
#include "widgets/connection_dialog.h"
#include "widgets/controller_panel.h"
#include "widgets/event_log_widget.h"
#include "widgets/observer_indicator.h"
#include "widgets/joint_target_panel.h"
#include "widgets/live_chart_widget.h"
#include "widgets/operation_panel.h"
#include "widgets/replay_bar.h"
#include "widgets/sensor_consistency_widget.h"
#include "widgets/steering_panel.h"
#include "widgets/step_readout_widget.h"
#include "widgets/tip_camera_widget.h"
#include "widgets/camera_feed.h"
#include "widgets/trajectory_panel.h"

namespace cdhm::console {
namespace {
// The calibration wizard's collector: each joint swept on a fresh simulated arm.
calibration::SimCollection collectOnTheSimulator(const model::ArmModel& arm, const calibration::SimCollectionOptions& o,
                                                 const std::function<void(int joint)>& progress) {
  return calibration::collectJointByJoint(arm, sim::simulatedArmFactory(), o, progress);
}
}  // namespace

MainWindow::MainWindow(session::Session& session, ArmConnection* connection, QWidget* parent)
    : QMainWindow(parent), m_session(session), m_connection(connection) {
  const model::ArmModel& arm = session.model();
  buildCentral();
  m_gauges = new widgets::CableGaugeWidget(arm);
  m_chart = new widgets::LiveChartWidget(arm);
  m_targets = new widgets::JointTargetPanel(arm);
  m_controller = new widgets::ControllerPanel(arm);
  m_operation = new widgets::OperationPanel;
  m_log = new widgets::EventLogWidget;
  m_steps = new widgets::StepReadoutWidget(arm);
  m_sensors = new widgets::SensorConsistencyWidget(arm);
  m_trajectory = new widgets::TrajectoryPanel(arm);
  m_trajectory->setEnvironment(session.environment());
  connect(&session, &session::Session::environmentChanged, m_trajectory, [this, &session] { m_trajectory->setEnvironment(session.environment()); });
  m_steering = new widgets::SteeringPanel(arm);
  m_camera = new widgets::TipCameraWidget(arm);
  if (m_connection) m_connection_dialog = new widgets::ConnectionDialog(m_connection->busNames(), m_connection->plugins(), this);
  buildDocks();
  buildMenus();

  m_status_state = new QLabel;
  m_status_loop = new QLabel;
  m_status_bus = new QLabel;
  m_status_rec = new QLabel;
  auto* observer = new widgets::ObserverIndicator;  // what the observer sees, and what it held the arm for
  connect(&session, &session::Session::snapshotUpdated, observer, &widgets::ObserverIndicator::showSnapshot);
  connect(&session, &session::Session::observerEvent, observer, &widgets::ObserverIndicator::showObserverEvent);
  for (QLabel* l : {m_status_state, static_cast<QLabel*>(observer), m_steering->statusLabel(), m_status_loop, m_status_bus, m_status_rec})
    statusBar()->addPermanentWidget(l);

  connectSnapshots();
  m_replay->setPanels(m_view, m_gauges, m_chart);
  m_replay->setCamera(m_camera);
  connect(m_replay, &ReplayMode::message, m_log, &widgets::EventLogWidget::addEvent);
  connect(m_replay, &ReplayMode::activeChanged, this, &MainWindow::showReplayMode);
  connectRequests();
  // Another arm: the panels back to the startup state first, then what the console runs on now.
  if (m_connection) {
    connect(m_connection, &ArmConnection::aboutToSwitch, this, &MainWindow::prepareArmSwitch);
    connect(m_connection, &ArmConnection::switched, this, &MainWindow::showArm);
    connect(m_connection, &ArmConnection::message, m_log, &widgets::EventLogWidget::addEvent);
    connect(m_connection_dialog, &widgets::ConnectionDialog::connectRequested, this, &MainWindow::connectCan);
    connect(m_connection_dialog, &widgets::ConnectionDialog::simulatedArmRequested, this, &MainWindow::useSimulatedArm);
  }

  retranslate();
  showArm();
  restoreSettings();
  showCameraWhenUseful();
}

void MainWindow::setCameraFeed(std::unique_ptr<widgets::CameraFeed> feed) {
  m_camera->setFeed(std::move(feed));
  showCameraWhenUseful();
}

// The tip camera's dock shows when it has something to show: a real camera, or an environment for
// the simulated one to see (the View menu opens it otherwise).
void MainWindow::showCameraWhenUseful() {
  if (auto* d = findChild<QDockWidget*>("dockCamera")) d->setVisible(m_camera->feed() || m_session.environment());
}

// Central: the 3D view (or the reason it cannot be shown) under a caption line.
void MainWindow::buildCentral() {
  session::Session& session = m_session;
  const model::ArmModel& arm = session.model();
  auto* central = new QWidget;
  auto* layout = new QVBoxLayout(central);
  layout->setContentsMargins(0, 0, 0, 0);
  m_caption = new QLabel;
  m_caption->setObjectName("caption");
  m_caption->setWordWrap(true);
  m_caption->setStyleSheet("QLabel { background: #1d2a3a; color: #e8eef5; padding: 6px; font-size: 14px; }");
  m_caption->hide();
  layout->addWidget(m_caption);
  m_replay_banner = new QLabel;
  m_replay_banner->setObjectName("replayBanner");
  m_replay_banner->setWordWrap(true);
  m_replay_banner->setStyleSheet("QLabel { background: #b26a00; color: white; padding: 6px; font-size: 14px; font-weight: bold; }");
  m_replay_banner->hide();
  layout->addWidget(m_replay_banner);
  layout->addWidget(widgets::ArmViewWidget::create(arm, central, &m_view), 1);
  m_replay = new ReplayMode(session, this);  // its bar under the 3D view, shown while replaying
  layout->addWidget(m_replay->bar());
  setCentralWidget(central);
}

// Snapshots flow to every panel (in this order) and to the status bar.
void MainWindow::connectSnapshots() {
  session::Session& session = m_session;
  using session::Session;
  connect(&session, &Session::snapshotUpdated, m_gauges, &widgets::CableGaugeWidget::showSnapshot);
  connect(&session, &Session::snapshotUpdated, m_chart, &widgets::LiveChartWidget::addSnapshot);
  connect(&session, &Session::snapshotUpdated, m_targets, &widgets::JointTargetPanel::showSnapshot);
  connect(&session, &Session::snapshotUpdated, m_operation, &widgets::OperationPanel::showSnapshot);
  connect(&session, &Session::snapshotUpdated, m_steps, &widgets::StepReadoutWidget::addSnapshot);
  connect(&session, &Session::snapshotUpdated, m_sensors, &widgets::SensorConsistencyWidget::showSnapshot);
  connect(&session, &Session::snapshotUpdated, m_trajectory, &widgets::TrajectoryPanel::showSnapshot);
  connect(&session, &Session::snapshotUpdated, m_steering, &widgets::SteeringPanel::showSnapshot);
  connect(&session, &Session::snapshotUpdated, this, &MainWindow::showStatus);
  connect(&session, &Session::eventLogged, m_log, &widgets::EventLogWidget::addEvent);
  // The tip camera: the pose, the environment and the path it draws; snapshots into recordings.
  connect(&session, &Session::snapshotUpdated, m_camera, &widgets::TipCameraWidget::showSnapshot);
  m_camera->setEnvironment(session.environment());
  connect(&session, &Session::environmentChanged, m_camera, [this, &session] {
    m_camera->setEnvironment(session.environment());
    showCameraWhenUseful();
  });
  connect(m_trajectory, &widgets::TrajectoryPanel::overlayChanged, m_camera, &widgets::TipCameraWidget::setPathOverlay);
  connect(m_steering, &widgets::SteeringPanel::overlayChanged, m_camera, &widgets::TipCameraWidget::setPathOverlay);
  connect(m_camera, &widgets::TipCameraWidget::message, m_log, &widgets::EventLogWidget::addEvent);
  m_camera->setSnapshotSink([&session](double t_s, const QByteArray& jpeg) { session.recordImage(t_s, jpeg.toStdString()); });
  // File → Record shows whether the session records, however it started (--record, the menu).
  connect(&session, &Session::recordingChanged, this, [this](const QString& dir) {
    if (!m_record) return;
    const QSignalBlocker block(m_record);
    m_record->setChecked(!dir.isEmpty());
  });
  connect(&session, &Session::recordingChanged, m_camera, [this](const QString& dir) {
    if (dir.isEmpty()) {
      const int n = m_camera->snapshotsWritten();
      m_camera->stopSnapshots();
      if (n > 0) m_log->addEvent(tr("Tip camera: %1 snapshots in the recording").arg(n));
      return;
    }
    if (QString error; !m_camera->startSnapshots(dir, error)) m_log->addEvent(tr("Tip camera snapshots not recorded: %1").arg(error));
  });
  if (m_view) {
    connect(&session, &Session::snapshotUpdated, m_view, &widgets::ArmViewWidget::showSnapshot);
    m_view->setEnvironment(session.environment());
    connect(&session, &Session::environmentChanged, m_view, [this, &session] { m_view->setEnvironment(session.environment()); });
    connect(m_view, &widgets::ArmViewWidget::jointSelected, m_chart, &widgets::LiveChartWidget::selectJoint);
  }
}

// Requests flow back to the session as commands; E-STOP from the keyboard.
void MainWindow::connectRequests() {
  using session::Session;
  session::Session& session = m_session;
  connect(m_targets, &widgets::JointTargetPanel::targetsRequested, &session, [&session](const Eigen::VectorXd& t) { session.setTargets(t); });
  connect(m_targets, &widgets::JointTargetPanel::message, m_log, &widgets::EventLogWidget::addEvent);
  // Presets and the generator run in the control thread (a stop ends them there).
  connect(m_targets, &widgets::JointTargetPanel::sequenceRequested, &session,
          [&session](const planning::TargetSequence& seq, const Eigen::VectorXd& base, bool base_is_desired) {
            session.startSequence(seq, base, base_is_desired);
          });
  connect(m_targets, &widgets::JointTargetPanel::sequenceStopRequested, &session, &Session::stopSequence);
  // The chart (and the 3D view's highlight) follow the joint the operator moves.
  connect(m_targets, &widgets::JointTargetPanel::jointOperated, m_chart, &widgets::LiveChartWidget::selectJoint);
  if (m_view) connect(m_targets, &widgets::JointTargetPanel::jointOperated, m_view, &widgets::ArmViewWidget::selectJoint);
  connect(m_gauges, &widgets::CableGaugeWidget::bandChanged, m_log, &widgets::EventLogWidget::addEvent);
  connect(m_controller, &widgets::ControllerPanel::paramsRequested, &session, [&session](const model::ControllerParams& p) {
    runtime::Command c = runtime::Command::of(runtime::Command::Kind::kSetParams);
    c.params = p;
    session.post(c);
  });
  connect(m_controller, &widgets::ControllerPanel::message, m_log, &widgets::EventLogWidget::addEvent);
  connect(m_operation, &widgets::OperationPanel::commandRequested, &session,
          [&session](runtime::Command::Kind k) { session.post(runtime::Command::of(k)); });
  connect(m_operation, &widgets::OperationPanel::emergencyStopRequested, &session, &Session::emergencyStop);
  // A checked path goes to the control thread; the path commands follow it.
  connect(m_trajectory, &widgets::TrajectoryPanel::pathPrepared, &session, [this] { m_session.setPath(m_trajectory->takePrepared()); });
  const std::pair<void (widgets::TrajectoryPanel::*)(), runtime::Command::Kind> path_commands[] = {
      {&widgets::TrajectoryPanel::startRequested, runtime::Command::Kind::kPathStart},
      {&widgets::TrajectoryPanel::pauseRequested, runtime::Command::Kind::kPathPause},
      {&widgets::TrajectoryPanel::resumeRequested, runtime::Command::Kind::kPathResume},
      {&widgets::TrajectoryPanel::reverseRequested, runtime::Command::Kind::kPathReverse},
      {&widgets::TrajectoryPanel::stopRequested, runtime::Command::Kind::kPathStop}};
  for (const auto& [signal, kind] : path_commands)
    connect(m_trajectory, signal, &session, [&session, kind = kind] { session.post(runtime::Command::of(kind)); });
  connect(m_trajectory, &widgets::TrajectoryPanel::moveToStartRequested, &session,
          [&session](const Eigen::VectorXd& t) { session.setTargets(t); });
  if (m_view) connect(m_trajectory, &widgets::TrajectoryPanel::overlayChanged, m_view, &widgets::ArmViewWidget::setPathOverlay);
  // Steering live: its begin, the operator's input (keys) and its end go to the control thread.
  connect(m_steering, &widgets::SteeringPanel::beginRequested, &session,
          [&session](int mode) { session.beginSteering(static_cast<runtime::ArmSnapshot::SteerState::Mode>(mode)); });
  connect(m_steering, &widgets::SteeringPanel::tipChanged, &session, &Session::moveTip);
  // Repeat: the steered path into the Trajectory panel, which checks and traces it.
  connect(m_steering, &widgets::SteeringPanel::repeatRequested, this, [this](const planning::PathSpec& path) {
    m_trajectory->loadSpec(path);
    showTrajectoryPanel();
  });
  connect(m_steering, &widgets::SteeringPanel::endRequested, &session, &Session::endSteering);
  connect(m_steering, &widgets::SteeringPanel::inputChanged, &session, &Session::steer);
  connect(m_steering, &widgets::SteeringPanel::message, m_log, &widgets::EventLogWidget::addEvent);
  if (m_view) connect(m_steering, &widgets::SteeringPanel::overlayChanged, m_view, &widgets::ArmViewWidget::setPathOverlay);
  // E-STOP from the keyboard, whatever has the focus, and behind a modal dialog too.
  auto* estop = new QShortcut(QKeySequence(Qt::Key_Escape), this);
  estop->setContext(Qt::ApplicationShortcut);
  connect(estop, &QShortcut::activated, &session, &Session::emergencyStop);
  new EStopKey(this, [&session] { session.emergencyStop(); });

}

// The window's layout, the chart's window and mode and the gauges' band as last left.
void MainWindow::restoreSettings() {
  m_default_state = saveState();
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
  m_chart->setWindowSeconds(settings.value("chart/window_s", 30).toInt());
  m_chart->setMode(static_cast<widgets::LiveChartWidget::Mode>(settings.value("chart/mode", 0).toInt()));
  const double band = settings.value("gauges/safe_band_mm", 2.0).toDouble() / 1000.0;
  m_gauges->setSafeBand(band);
  m_gauges->setShow(settings.value("gauges/show_tension", false).toBool() ? widgets::CableGaugeWidget::Show::kTension : widgets::CableGaugeWidget::Show::kElongation);
  if (m_view) m_view->setSafeBand(band);
  m_camera->setUpright(settings.value("camera/upright", m_session.model().camera.upright).toBool());
}

MainWindow::~MainWindow() = default;

void MainWindow::buildDocks() {
  auto dock = [this](QWidget* w, const QString& title, const char* name, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    d->setWidget(w);
    addDockWidget(area, d);
    return d;
  };
  dock(m_operation, QString(), "dockOperation", Qt::LeftDockWidgetArea);
  auto* targets = dock(m_targets, QString(), "dockTargets", Qt::LeftDockWidgetArea);
  auto* controller = dock(m_controller, QString(), "dockController", Qt::LeftDockWidgetArea);
  tabifyDockWidget(targets, controller);
  auto* trajectory = dock(m_trajectory, QString(), "dockTrajectory", Qt::LeftDockWidgetArea);
  tabifyDockWidget(controller, trajectory);
  tabifyDockWidget(trajectory, dock(m_steering, QString(), "dockSteering", Qt::LeftDockWidgetArea));
  targets->raise();
  dock(m_gauges, QString(), "dockGauges", Qt::BottomDockWidgetArea);
  auto* camera = dock(m_camera, QString(), "dockCamera", Qt::RightDockWidgetArea);
  auto* chart = dock(m_chart, QString(), "dockCharts", Qt::RightDockWidgetArea);
  splitDockWidget(camera, chart, Qt::Vertical);
  auto* steps = dock(m_steps, QString(), "dockSteps", Qt::RightDockWidgetArea);
  splitDockWidget(chart, steps, Qt::Vertical);
  tabifyDockWidget(steps, dock(m_sensors, QString(), "dockSensors", Qt::RightDockWidgetArea));
  steps->raise();
  // The charts get most of the column: the step readout and the sensor table scroll.
  resizeDocks({camera, chart, steps}, {3, 3, 2}, Qt::Vertical);
  auto* log = dock(m_log, QString(), "dockLog", Qt::BottomDockWidgetArea);
  tabifyDockWidget(findChild<QDockWidget*>("dockGauges"), log);
  findChild<QDockWidget*>("dockGauges")->raise();
}

void MainWindow::retranslate() {
  setWindowTitle(tr("CDHM operator console — %1").arg(QString::fromStdString(m_session.model().name)));
  const std::pair<const char*, QString> titles[] = {
      {"dockOperation", tr("Operation")},     {"dockTargets", tr("Joint targets")}, {"dockController", tr("Controller")}, {"dockTrajectory", tr("Trajectory")}, {"dockSteering", tr("Steering")},
      {"dockGauges", tr("Cables")}, {"dockCharts", tr("Live charts")},  {"dockSteps", tr("Step response")}, {"dockSensors", tr("Sensors")}, {"dockCamera", tr("Tip camera")},
      {"dockLog", tr("Event log")}};
  // While replaying: the panels the recording feeds say so; the others that the live arm is held.
  const bool replay = m_replay && m_replay->active();
  const QStringList fed = {"dockGauges", "dockCharts"};
  for (const auto& [name, title] : titles)
    if (auto* d = findChild<QDockWidget*>(name))
      d->setWindowTitle(!replay ? title : fed.contains(name) ? tr("%1 — REPLAY").arg(title) : tr("%1 — live arm held (replay)").arg(title));
  m_replay_banner->setVisible(replay);
  if (replay)
    m_replay_banner->setText(tr("REPLAY of %1 — the 3D view, gauges and charts show the recording (recording time); the live arm is held. "
                                "Back to live arm, in the bar below, to operate.")
                                 .arg(m_replay->recordingName()));
  retranslateMenus();
  if (m_connection && !m_connection->connected()) {
    m_status_bus->setText(tr("No arm connected"));
    m_status_bus->setToolTip(m_connection->failure());
    m_status_state->setText(tr("State: %1").arg(session::Session::stateDisplayName(runtime::State::kDisconnected)));
  } else if (m_connection && m_connection->onCan()) {
    m_status_bus->setText(tr("CAN arm — bus load %1").arg(m_connection->busLoadSummary()));
    m_status_bus->setToolTip(tr("%1\nBus load: %2").arg(m_connection->spec(), m_connection->busLoadReport()));
  } else {
    m_status_bus->setText(tr("Bus load: n/a (simulated arm)"));
    m_status_bus->setToolTip(QString());
  }
  m_status_rec->setText(tr("Not recording"));
}

void MainWindow::setCurrentLanguage(const QString& language) {
  for (QAction* a : m_language_menu->actions()) a->setChecked(a->data().toString() == language);
}

void MainWindow::showTrajectoryPanel() {
  if (auto* d = findChild<QDockWidget*>("dockTrajectory")) {
    d->show();
    d->raise();
  }
}

void MainWindow::showConnectionDialog() {
  if (!m_connection_dialog) return;
  m_connection_dialog->show();
  m_connection_dialog->raise();
  m_connection_dialog->activateWindow();
}

void MainWindow::showCalibrationWizard() {
  if (!m_calibration_wizard) {
    const can::BusMap* bus = m_connection ? m_connection->busMap() : nullptr;
    m_calibration_wizard = new widgets::CalibrationWizard(
        m_session.model(), m_session.capabilities().ground_truth, collectOnTheSimulator,
        bus ? calibration::wiringOf(*bus, m_session.model().angles()) : std::vector<calibration::SensorWiring>{}, this);
  }
  m_calibration_wizard->setSimulatedAvailable(m_session.capabilities().ground_truth);
  m_calibration_wizard->show();
  m_calibration_wizard->raise();
  m_calibration_wizard->activateWindow();
}

void MainWindow::prepareArmSwitch() {
  // Nothing of the old arm's run goes on to the next: no edited targets, the controller as the arm
  // file sets it (the new control cycle starts from it; a running preset ends with the old loop).
  // The editors only: the old arm gets no new target in its last cycles.
  {
    const QSignalBlocker quiet(m_targets);
    m_targets->zeroAll();
  }
  m_controller->setParams(m_session.model().controller);
}

void MainWindow::showArm() {
  const bool on_can = m_connection && m_connection->onCan();
  const bool no_arm = m_connection && !m_connection->connected();
  m_operation->setPretensionAvailable(m_session.capabilities().measures_tension);  // else it would pull blind
  m_gauges->setTensionSource(m_session.capabilities());
  if (m_connection_dialog) m_connection_dialog->setArm(on_can ? m_connection->spec() : QString());
  if (m_use_simulated) m_use_simulated->setEnabled(on_can || no_arm);
  if (m_calibration_wizard) m_calibration_wizard->setSimulatedAvailable(m_session.capabilities().ground_truth);
  retranslate();
  // On no arm the status bar says so until an arm runs.
  const QString no_arm_message = tr("No arm: the CAN arm did not connect (the Connect dialog says why)");
  if (no_arm) {
    statusBar()->showMessage(no_arm_message);
    showNoArm();
  } else if (statusBar()->currentMessage() == no_arm_message) {
    statusBar()->clearMessage();
  }
}

void MainWindow::showNoArm() {
  // On no arm (a CAN arm did not connect at launch): the Connect dialog open on what was asked
  // for, with the reason.
  m_connection_dialog->setNoArm();
  if (const CanTarget* t = m_connection->failedTarget()) {
    m_connection_dialog->setSpec(QString::fromStdString(t->spec));
    m_connection_dialog->setConnectTimeout(t->connect_timeout_s);
    m_connection_dialog->setCanLog(QString::fromStdString(t->log_path));
    m_connection_dialog->setHomeFeed(t->home_feed);
  }
  showConnectFailure(m_connection->failure());
  showConnectionDialog();
}

void MainWindow::showConnectFailure(const QString& reason) {
  // A feed that needs homing: "Home the feed" ticked, and said, so that Connect gets it connected.
  QString text = reason;
  if (ArmConnection::needsFeedHoming(reason)) {
    m_connection_dialog->setHomeFeed(true);
    text += "\n" + tr("\"Home the feed\" is ticked: Connect homes it (the feed retracts to its stop).");
  }
  m_connection_dialog->showResult(false, text);
}

void MainWindow::connectCan(const QString& spec, double connect_timeout_s, const QString& can_log, bool home_feed) {
  QGuiApplication::setOverrideCursor(Qt::WaitCursor);
  QString error;
  const bool ok = m_connection->connectCan(spec, connect_timeout_s, error, can_log, home_feed);
  QGuiApplication::restoreOverrideCursor();
  if (ok) {
    m_connection_dialog->showResult(true, tr("Connected to the CAN arm on %1. Bus load: %2")
                                              .arg(m_connection->spec(), m_connection->busLoadReport()));
  } else {
    showConnectFailure(error);
    statusBar()->showMessage(tr("Not connected to the CAN arm: see the connection dialog"), 10000);
  }
}

void MainWindow::useSimulatedArm() {
  if (!m_connection) return;
  QString error;
  const bool ok = m_connection->useSimulatedArm(error);
  if (m_connection_dialog) m_connection_dialog->showResult(ok, ok ? tr("On the simulated arm.") : error);
  if (!ok) statusBar()->showMessage(error, 10000);
}

void MainWindow::showReplayMode(bool active) {
  // The live arm is held: nothing moves behind a replay the operator is watching.
  if (active && m_session.snapshot().state == runtime::State::kRunning) {
    m_session.post(runtime::Command::of(runtime::Command::Kind::kHold));
    m_log->addEvent(tr("The live arm is held while the recording replays"));
  }
  for (QWidget* w : std::initializer_list<QWidget*>{m_targets, m_controller, m_trajectory}) w->setEnabled(!active);
  m_operation->setReplay(active);
  // Every dock says what it shows, tinted while replaying.
  const QString tint = "QDockWidget::title { background: #b26a00; color: white; padding: 3px; }";
  for (QDockWidget* d : findChildren<QDockWidget*>()) d->setStyleSheet(active ? tint : QString());
  retranslate();
}

void MainWindow::toggleRecording(bool on) {
  if (!on) {
    m_session.stopRecording();
    return;
  }
  // Each recording in a directory of its own, named by its start time.
  const QString dir = QSettings().value("recording/directory", QDir::homePath() + "/cdhm-recordings").toString() + "/" +
                      QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss");
  std::string error;
  if (!m_session.startRecording(dir.toStdString(), error)) {
    const QSignalBlocker block(m_record);
    m_record->setChecked(false);
    statusBar()->showMessage(tr("Recording not started: %1").arg(QString::fromStdString(error)), 10000);
  }
}

void MainWindow::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) retranslate();
  QMainWindow::changeEvent(event);
}

QImage MainWindow::screenshot() {
  QImage shot = grab().toImage();
  if (m_view && m_view->isVisible()) {
    const QImage frame = m_view->grabFramebuffer();
    const QRect area = m_view->glArea().translated(m_view->mapTo(this, QPoint(0, 0)));
    QPainter p(&shot);
    p.drawImage(area, frame);
  }
  return shot;
}

void MainWindow::setCaption(const QString& text) {
  m_caption->setText(text);
  m_caption->setVisible(!text.isEmpty());
}

void MainWindow::restoreDefaultLayout() {
  restoreState(m_default_state);
  for (QDockWidget* d : findChildren<QDockWidget*>()) d->show();
}

void MainWindow::saveSettings() const {
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  settings.setValue("chart/window_s", m_chart->windowSeconds());
  settings.setValue("chart/mode", static_cast<int>(m_chart->mode()));
  settings.setValue("gauges/safe_band_mm", m_gauges->safeBand() * 1000.0);
  settings.setValue("gauges/show_tension", m_gauges->show() == widgets::CableGaugeWidget::Show::kTension);
  settings.setValue("camera/upright", m_camera->upright());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  saveSettings();
  event->accept();
}

void MainWindow::showStatus(const runtime::ArmSnapshot& s) {
  if (const record::Recorder* r = m_session.recorder()) {
    m_status_rec->setText(tr("Recording to %1: %2 rows, %3 dropped")
                              .arg(QString::fromStdString(r->directory()))
                              .arg(r->rowsWritten())
                              .arg(r->dropped()));
  } else {
    m_status_rec->setText(tr("Not recording"));
    if (m_record->isChecked()) {
      const QSignalBlocker block(m_record);
      m_record->setChecked(false);  // stopped by an error: the event log says why
    }
  }
  m_status_state->setText(tr("State: %1").arg(session::Session::stateDisplayName(s.state)));
  // The bus load figure is the connection's; with the readings stopped it is not what the bus does.
  if (m_connection && m_connection->onCan()) {
    const bool stale = s.stale_since_s >= 0;
    m_status_bus->setText(stale ? tr("CAN arm — no live data for %1 s").arg(s.t_s - s.stale_since_s, 0, 'f', 0)
                                : tr("CAN arm — bus load %1").arg(m_connection->busLoadSummary()));
    m_status_bus->setStyleSheet(stale ? "QLabel { color: #9e9e9e; }" : QString());
  }
  m_status_loop->setText(tr("Loop %1 Hz, jitter p99 %2 µs, overruns %3%4")
                             .arg(s.loop.achieved_rate_hz, 0, 'f', 1)
                             .arg(s.loop.jitter_p99_s * 1e6, 0, 'f', 0)
                             .arg(s.loop.overruns)
                             .arg(s.loop.realtime_priority ? tr(" (real-time priority)") : QString()));
}

}  // namespace cdhm::console
