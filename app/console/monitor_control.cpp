#include "monitor_control.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QEvent>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <cstdio>

#include "widgets/event_log_widget.h"

namespace cdhm::console {

MonitorControl::MonitorControl(session::Session& session, MainWindow& window)
    : QObject(&window), m_session(session), m_window(window) {
  m_action = new QAction(this);
  m_action->setObjectName("liveMonitor");
  connect(m_action, &QAction::triggered, this, &MonitorControl::configure);
  if (QMenu* file = window.fileMenu()) {
    const QList<QAction*> actions = file->actions();
    file->insertAction(actions.isEmpty() ? nullptr : actions.back(), m_action);  // before Quit
  }
  m_label = new QLabel(&window);
  m_label->setObjectName("monitorWatchers");
  window.statusBar()->addPermanentWidget(m_label);
  m_label->hide();
  retranslate();
  window.installEventFilter(this);
}

void MonitorControl::retranslate() {
  m_action->setText(tr("Live &monitor…"));
  showWatchers();
}

bool MonitorControl::eventFilter(QObject* watched, QEvent* event) {
  if (watched == &m_window && event->type() == QEvent::LanguageChange) retranslate();
  return QObject::eventFilter(watched, event);
}

MonitorControl::~MonitorControl() = default;

bool MonitorControl::start(const monitor::MonitorOptions& options, QString& error) {
  stop();
  auto m = std::make_unique<monitor::Monitor>(m_session.model(), options);
  if (!m->start(error)) return false;
  m_monitor = std::move(m);
  monitor::Monitor* mon = m_monitor.get();
  connect(&m_session, &session::Session::snapshotUpdated, mon, &monitor::Monitor::offer);
  connect(&m_session, &session::Session::eventLogged, mon,
          [mon](const QString& text) { mon->offerEvent(text); });
  connect(mon, &monitor::Monitor::message, m_window.eventLog(), &widgets::EventLogWidget::addEvent);
  connect(mon, &monitor::Monitor::clientsChanged, this, &MonitorControl::showWatchers);
  m_window.eventLog()->addEvent(tr("Monitor: serving the arm read-only on %1").arg(mon->url()));
  std::fprintf(stderr, "cdhm-console: monitor on %s\n", qPrintable(mon->url()));
  std::fflush(stderr);
  showWatchers();
  return true;
}

void MonitorControl::stop() {
  if (!m_monitor) return;
  m_monitor.reset();
  m_window.eventLog()->addEvent(tr("Monitor: stopped"));
  showWatchers();
}

void MonitorControl::showWatchers() {
  m_label->setVisible(m_monitor != nullptr);
  if (!m_monitor) return;
  QStringList peers;
  for (const monitor::ClientInfo& c : m_monitor->clients()) peers << c.peer;
  const int n = static_cast<int>(peers.size());
  if (n == 0)
    m_label->setText(tr("Monitor %1: nobody watching").arg(m_monitor->url()));
  else
    m_label->setText(tr("Monitor: %n watching", nullptr, n));
  m_label->setToolTip(peers.join("\n"));
}

namespace {
// The settings' options (monitor/port, monitor/everywhere, monitor/token_file, monitor/cert_file,
// monitor/key_file); false with `error` when the token file cannot be used.
bool optionsFromSettings(monitor::MonitorOptions& o, QString& error) {
  QSettings s;
  o.port = static_cast<quint16>(s.value("monitor/port", 8765).toInt());
  o.address = s.value("monitor/everywhere", false).toBool() ? QHostAddress(QHostAddress::AnyIPv4)
                                                            : QHostAddress(QHostAddress::LocalHost);
  o.cert_file = s.value("monitor/cert_file").toString();
  o.key_file = s.value("monitor/key_file").toString();
  return monitor::readTokenFile(s.value("monitor/token_file").toString(), o.token, error);
}
}  // namespace

bool MonitorControl::startFromSettings(QString& error) {
  if (!QSettings().value("monitor/enabled", false).toBool()) return true;
  monitor::MonitorOptions o;
  return optionsFromSettings(o, error) && start(o, error);
}

void MonitorControl::configure() {
  QSettings s;
  QDialog dialog(&m_window);
  dialog.setObjectName("monitorDialog");
  dialog.setWindowTitle(tr("Live monitor"));
  auto* form = new QFormLayout(&dialog);
  auto* serve = new QCheckBox(tr("Serve the arm read-only (Foxglove WebSocket)"), &dialog);
  serve->setObjectName("serve");
  serve->setChecked(m_monitor != nullptr);
  auto* port = new QSpinBox(&dialog);
  port->setObjectName("port");
  port->setRange(0, 65535);
  port->setValue(s.value("monitor/port", 8765).toInt());
  auto* where = new QComboBox(&dialog);
  where->setObjectName("where");
  where->addItems({tr("This computer only (loopback)"), tr("Every network interface")});
  where->setCurrentIndex(s.value("monitor/everywhere", false).toBool() ? 1 : 0);
  auto* token = new QLineEdit(s.value("monitor/token_file").toString(), &dialog);
  token->setObjectName("tokenFile");
  auto* cert = new QLineEdit(s.value("monitor/cert_file").toString(), &dialog);
  cert->setObjectName("certFile");
  auto* key = new QLineEdit(s.value("monitor/key_file").toString(), &dialog);
  key->setObjectName("keyFile");
  auto* at_launch = new QCheckBox(tr("Start at launch"), &dialog);
  at_launch->setObjectName("atLaunch");
  at_launch->setChecked(s.value("monitor/enabled", false).toBool());
  // A file field with its Browse… button.
  auto withBrowse = [&dialog](QLineEdit* field, const QString& title) {
    auto* row = new QWidget(&dialog);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    h->addWidget(field, 1);
    auto* browse = new QPushButton(tr("Browse…"), row);
    h->addWidget(browse);
    connect(browse, &QPushButton::clicked, field, [field, title, &dialog] {
      const QString f = QFileDialog::getOpenFileName(&dialog, title, field->text());
      if (!f.isEmpty()) field->setText(f);
    });
    return row;
  };
  form->addRow(serve);
  form->addRow(tr("Port"), port);
  form->addRow(tr("Listen on"), where);
  form->addRow(tr("Token file"), withBrowse(token, tr("Token file")));
  form->addRow(tr("TLS certificate (PEM, optional)"),
               withBrowse(cert, tr("TLS certificate (PEM, optional)")));
  form->addRow(tr("TLS key (PEM, optional)"), withBrowse(key, tr("TLS key (PEM, optional)")));
  form->addRow(at_launch);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return;
  s.setValue("monitor/port", port->value());
  s.setValue("monitor/everywhere", where->currentIndex() == 1);
  s.setValue("monitor/token_file", token->text());
  s.setValue("monitor/cert_file", cert->text());
  s.setValue("monitor/key_file", key->text());
  s.setValue("monitor/enabled", at_launch->isChecked());
  if (!serve->isChecked()) {
    stop();
    return;
  }
  monitor::MonitorOptions o;
  QString error;
  if (!optionsFromSettings(o, error) || !start(o, error)) {
    m_window.eventLog()->addEvent(tr("Monitor not started: %1").arg(error));
    QMessageBox::warning(&m_window, tr("Live monitor"), error);
  }
}

}  // namespace cdhm::console
