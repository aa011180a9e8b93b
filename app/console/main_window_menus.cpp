// The console's menus: File, View, Arm, Help (built once; their texts in retranslateMenus()).

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QDockWidget>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>

#include "app/doctor/system_check.h"
#include "arm_connection.h"
#include "core/io/build_version.h"
#include "main_window.h"
#include "replay_mode.h"
#include "widgets/arm_view_widget.h"

namespace cdhm::console {

void MainWindow::buildMenus() {
  m_file_menu = menuBar()->addMenu(QString());
  m_record = m_file_menu->addAction(QString());
  m_record->setObjectName("record");
  m_record->setCheckable(true);
  m_record->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  connect(m_record, &QAction::toggled, this, &MainWindow::toggleRecording);
  m_open_recording = m_file_menu->addAction(QString(), QKeySequence::Open, this, [this] { m_replay->chooseAndOpen(this); });
  m_open_recording->setObjectName("openRecording");
  m_open_mcap = m_file_menu->addAction(QString(), this, [this] { m_replay->chooseAndOpen(this, true); });
  m_open_mcap->setObjectName("openMcap");
  m_quit = m_file_menu->addAction(QString(), QKeySequence::Quit, this, &QWidget::close);
  m_view_menu = menuBar()->addMenu(QString());
  m_view_menu->setObjectName("viewMenu");
  for (QDockWidget* d : findChildren<QDockWidget*>()) m_view_menu->addAction(d->toggleViewAction());
  m_view_menu->addSeparator();
  if (m_view) {
    m_iso = m_view_menu->addAction(QString(), this, [this] { m_view->setPreset(widgets::ArmViewWidget::Preset::kIso); });
    m_top = m_view_menu->addAction(QString(), this, [this] { m_view->setPreset(widgets::ArmViewWidget::Preset::kTop); });
    m_side = m_view_menu->addAction(QString(), this, [this] { m_view->setPreset(widgets::ArmViewWidget::Preset::kSide); });
    m_view_menu->addSeparator();
  }
  m_restore = m_view_menu->addAction(QString(), this, &MainWindow::restoreDefaultLayout);
  m_restore->setObjectName("restoreDefaultLayout");
  // Languages are named in their own language, so that anyone can find theirs.
  m_language_menu = m_view_menu->addMenu(QString());
  auto* languages = new QActionGroup(this);
  for (const auto& [name, code] : {std::pair{QStringLiteral("English"), QStringLiteral("en")}, std::pair{QStringLiteral("中文 (简体)"), QStringLiteral("zh_CN")}}) {
    QAction* a = m_language_menu->addAction(name, this, [this, code = code] { emit languageRequested(code); });
    a->setCheckable(true);
    a->setData(code);
    a->setObjectName("language_" + code);
    languages->addAction(a);
  }
  if (m_connection) {
    m_arm_menu = menuBar()->addMenu(QString());
    m_arm_menu->setObjectName("armMenu");
    m_connect_can = m_arm_menu->addAction(QString(), this, &MainWindow::showConnectionDialog);
    m_connect_can->setObjectName("connectCan");
    m_connect_can->setEnabled(m_connection->canAvailable());
    m_use_simulated = m_arm_menu->addAction(QString(), this, &MainWindow::useSimulatedArm);
    m_use_simulated->setObjectName("useSimulatedArm");
    m_arm_menu->addSeparator();
    m_calibrate = m_arm_menu->addAction(QString(), this, &MainWindow::showCalibrationWizard);
    m_calibrate->setObjectName("calibrateSensors");
  }
  buildHelpMenu();  // last, as menu bars have it
}

void MainWindow::buildHelpMenu() {
  m_help_menu = menuBar()->addMenu(QString());
  m_help_menu->setObjectName("helpMenu");
  m_system_check = m_help_menu->addAction(QString(), this, [this] {
    QMessageBox box(QMessageBox::Information, m_system_check->text(), tr("What running this console needs on this machine:"),
                    QMessageBox::Close, this);
    box.setInformativeText("<pre>" + QString::fromStdString(systemCheckText()).toHtmlEscaped() + "</pre>");  // lines unwrapped
    box.exec();
  });
  m_system_check->setObjectName("systemCheck");
  m_about = m_help_menu->addAction(QString(), this, [this] { QMessageBox::about(this, m_about->text(), aboutText()); });
  m_about->setObjectName("about");
}

std::string MainWindow::systemCheckText() const {
  // `cdhm doctor`'s findings for the arm file this console runs and, on a CAN arm, its spec.
  const doctor::Request request{m_session.model().source, m_connection && m_connection->onCan() ? m_connection->spec().toStdString() : ""};
  doctor::Findings findings = doctor::checkSystem(request);
  // OpenGL, which only a process with a display can see: the 3D view's own.
  const QString why = widgets::ArmViewWidget::unavailableReason();
  if (!why.isEmpty()) findings.missing("OpenGL", why.toStdString(), false);
  else if (m_view && !m_view->glInfo().isEmpty()) findings.ok("OpenGL", m_view->glInfo().toStdString());
  else findings.ok("OpenGL", "3.3 core available (the 3D view has not drawn yet)");
  return doctor::findingsText(request, findings);
}

QString MainWindow::aboutText() const {
  return tr("<p><b>cdhm-console %1</b></p><p>Operator console for the cable-driven snake arm.</p>"
            "<p>Arm: %2 (%3)<br>Qt %4</p>")
      .arg(QString::fromUtf8(io::buildVersion()), QString::fromStdString(m_session.model().name).toHtmlEscaped(),
           QString::fromStdString(m_session.model().source).toHtmlEscaped(), QString::fromUtf8(qVersion()));
}

void MainWindow::retranslateMenus() {
  m_file_menu->setTitle(tr("&File"));
  m_quit->setText(tr("&Quit"));
  m_record->setText(tr("&Record"));
  m_open_recording->setText(tr("&Open recording…"));
  m_open_mcap->setText(tr("Open &MCAP recording…"));
  m_view_menu->setTitle(tr("&View"));
  if (m_iso) {
    m_iso->setText(tr("Isometric view"));
    m_top->setText(tr("Top view"));
    m_side->setText(tr("Side view"));
  }
  m_restore->setText(tr("Restore default layout"));
  m_language_menu->setTitle(tr("Language"));
  if (m_arm_menu) {
    m_arm_menu->setTitle(tr("&Arm"));
    m_connect_can->setText(tr("Connect to CAN arm…"));
    m_connect_can->setToolTip(m_connection->canAvailable() ? QString() : tr("The arm file has no can section: this arm runs simulated only."));
    m_use_simulated->setText(tr("Simulated arm"));
    m_calibrate->setText(tr("Calibrate sensors…"));
  }
  m_help_menu->setTitle(tr("&Help"));
  m_about->setText(tr("About cdhm-console"));
  m_system_check->setText(tr("System check…"));
  m_status_state->setToolTip(tr("cdhm-console %1").arg(QString::fromUtf8(io::buildVersion())));
}

}  // namespace cdhm::console
