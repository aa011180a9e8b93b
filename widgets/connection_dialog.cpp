#include "widgets/connection_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QEvent>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QVBoxLayout>

#include "widgets/bounded_spin_box.h"

namespace cdhm::widgets {
namespace {

QStringList orderedPlugins(QStringList plugins) {
  QStringList ordered;
  for (const char* first : {"socketcan", "virtualcan"})
    if (plugins.contains(first)) ordered << first;
  for (const QString& p : plugins)
    if (!ordered.contains(p)) ordered << p;
  return ordered;
}

}  // namespace

ConnectionDialog::ConnectionDialog(const QStringList& bus_names, const QStringList& plugins,
                                   QWidget* parent)
    : QDialog(parent), m_bus_names(bus_names) {
  setObjectName("connectionDialog");
  m_plugin = new QComboBox;
  m_plugin->setObjectName("plugin");
  for (const QString& p : orderedPlugins(plugins)) m_plugin->addItem(p, p);
  m_interfaces = new QLineEdit;
  m_interfaces->setObjectName("interfaces");
  m_timeout = new BoundedSpinBox;  // an entry beyond the range is refused, not changed
  m_timeout->setObjectName("connectTimeout");
  m_timeout->setRange(0.1, 60);
  m_timeout->setDecimals(1);
  m_timeout->setSingleStep(0.5);
  m_timeout->setValue(2.0);
  m_log = new QLineEdit;
  m_log->setObjectName("canLog");
  m_home_feed = new QCheckBox;
  m_home_feed->setObjectName("homeFeed");
  m_hint = new QLabel;
  m_hint->setWordWrap(true);
  m_arm = new QLabel;
  m_arm->setObjectName("currentArm");
  m_arm->setWordWrap(true);
  m_status = new QLabel;
  m_status->setObjectName("connectionStatus");
  m_status->setWordWrap(true);
  m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_form = new QFormLayout;
  // Labels made here (addRow with an empty string makes none, and retranslate() names them).
  for (QWidget* w : std::initializer_list<QWidget*>{m_plugin, m_interfaces, m_timeout, m_log, m_home_feed}) {
    auto* label = new QLabel;
    label->setBuddy(w);
    m_form->addRow(label, w);
  }

  m_connect = new QPushButton;
  m_connect->setObjectName("connect");
  m_connect->setDefault(true);
  m_simulated = new QPushButton;
  m_simulated->setObjectName("simulatedArm");
  m_close = new QPushButton;
  m_close->setObjectName("close");
  connect(m_connect, &QPushButton::clicked, this, &ConnectionDialog::requestConnect);
  connect(m_simulated, &QPushButton::clicked, this, &ConnectionDialog::simulatedArmRequested);
  connect(m_close, &QPushButton::clicked, this, &QDialog::close);
  connect(m_plugin, &QComboBox::activated, this,
          [this](int index) { setPlugin(m_plugin->itemData(index).toString()); });
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(m_connect);
  buttons->addWidget(m_simulated);
  buttons->addStretch(1);
  buttons->addWidget(m_close);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(m_arm);
  layout->addLayout(m_form);
  layout->addWidget(m_hint);
  layout->addWidget(m_status);
  layout->addLayout(buttons);
  setMinimumWidth(520);
  setPlugin(m_plugin->count() ? m_plugin->itemData(0).toString() : QString());
  retranslate();
  setArm(QString());
}

void ConnectionDialog::retranslate() {
  setWindowTitle(tr("Connect to a CAN arm"));
  const QStringList labels = {tr("Plugin"), tr("Interfaces"), tr("Connect timeout"), tr("CAN log"), tr("Feed")};
  m_home_feed->setText(tr("Home the feed if it has not been homed since power-on (it retracts to its stop)"));
  for (int row = 0; row < labels.size(); ++row)
    if (auto* item = m_form->itemAt(row, QFormLayout::LabelRole))
      if (auto* label = qobject_cast<QLabel*>(item->widget())) label->setText(labels[row]);
  for (int i = 0; i < m_plugin->count(); ++i) {
    const QString p = m_plugin->itemData(i).toString();
    QString text = p;
    if (p == "socketcan") text = tr("socketcan (Linux SocketCAN: the real arm)");
    if (p == "virtualcan") text = tr("virtualcan (Qt's virtual bus: cdhm-armsim)");
    m_plugin->setItemText(i, text);
  }
  m_interfaces->setPlaceholderText(tr("e.g. can0,can1,can2,can3"));
  m_timeout->setSuffix(tr(" s"));
  m_log->setPlaceholderText(tr("none (a file here gets every frame, candump format)"));
  m_hint->setText(
      tr("The arm file's buses %1 go on the interfaces in order; a shorter list takes them in "
         "blocks "
         "(can0,can1: buses 1–2 on can0, 3–4 on can1); bus=interface maps each one. "
         "virtualcan has only can0 and can1; start cdhm-armsim on the same interfaces first.")
          .arg(m_bus_names.join(", ")));
  m_connect->setText(tr("Connect"));
  m_simulated->setText(tr("Simulated arm"));
  m_close->setText(tr("Close"));
  if (m_no_arm)
    setNoArm();
  else
    setArm(m_spec);
}

void ConnectionDialog::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QDialog::changeEvent(e);
}

QString ConnectionDialog::defaultInterfaces(const QString& plugin, const QStringList& bus_names) {
  if (plugin == "virtualcan") {
    // Two channels in Qt 6.4: the buses squeezed onto them in blocks (the arm file's notes).
    return bus_names.size() <= 1 ? QStringLiteral("can0") : QStringLiteral("can0,can1");
  }
  return bus_names.join(',');
}

QString ConnectionDialog::plugin() const { return m_plugin->currentData().toString(); }

void ConnectionDialog::setPlugin(const QString& plugin) {
  const int index = m_plugin->findData(plugin);
  if (index < 0) return;
  m_plugin->setCurrentIndex(index);
  m_interfaces->setText(defaultInterfaces(plugin, m_bus_names));
}

void ConnectionDialog::setSpec(const QString& spec) {
  setPlugin(spec.section(':', 0, 0));
  // The rest, colons and all (virtualcan's tcp://host:port/can0): the plugin's default if none.
  if (const QString interfaces = spec.section(':', 1); !interfaces.isEmpty()) setInterfaces(interfaces);
}

QString ConnectionDialog::interfaces() const { return m_interfaces->text(); }
void ConnectionDialog::setInterfaces(const QString& interfaces) {
  m_interfaces->setText(interfaces);
}
double ConnectionDialog::connectTimeout() const { return m_timeout->value(); }
void ConnectionDialog::setConnectTimeout(double seconds) { m_timeout->setValue(seconds); }
QString ConnectionDialog::canLog() const { return m_log->text().trimmed(); }
void ConnectionDialog::setCanLog(const QString& path) { m_log->setText(path); }
bool ConnectionDialog::homeFeed() const { return m_home_feed->isChecked(); }
void ConnectionDialog::setHomeFeed(bool on) { m_home_feed->setChecked(on); }

QString ConnectionDialog::spec(QString* error) const {
  auto fail = [error](const QString& why) {
    if (error) *error = why;
    return QString();
  };
  if (plugin().isEmpty()) return fail(tr("No CAN plugin is available in this Qt installation."));
  const QString text = m_interfaces->text().trimmed();
  if (text.isEmpty())
    return fail(tr("Enter the interfaces the arm's buses run on, e.g. %1.")
                    .arg(defaultInterfaces(plugin(), m_bus_names)));
  QStringList items;
  for (const QString& item : text.split(',')) {
    const QString name = item.trimmed();
    if (name.isEmpty())
      return fail(
          tr("An empty interface name in \"%1\": separate the names by single commas.").arg(text));
    if (name.contains(QRegularExpression(QStringLiteral("\\s"))))
      return fail(tr("\"%1\" is not an interface name (it contains a space).").arg(name));
    items << name;
  }
  return plugin() + ':' + items.join(',');
}

QPushButton* ConnectionDialog::button(const QString& object_name) const {
  return findChild<QPushButton*>(object_name);
}
QString ConnectionDialog::statusText() const { return m_status->text(); }
QString ConnectionDialog::armText() const { return m_arm->text(); }

void ConnectionDialog::showStatus(const QString& text, bool error) {
  m_status->setStyleSheet(error ? QStringLiteral("QLabel { color: #c0392b; }") : QString());
  m_status->setText(text);
  // A long message (a connect error names every node) grows the dialog rather than squeezing
  // its fields.
  if (isVisible() && height() < sizeHint().height()) resize(width(), sizeHint().height());
}

void ConnectionDialog::requestConnect() {
  QString error;
  const QString s = spec(&error);
  if (s.isEmpty()) {
    showStatus(error, true);
    return;
  }
  showStatus(
      tr("Connecting to %1 (every node is reset and configured; this takes a few seconds)…").arg(s),
      false);
  m_status->repaint();  // the connection blocks the event loop
  for (QPushButton* b : {m_connect, m_simulated, m_close}) b->setEnabled(false);
  emit connectRequested(s, connectTimeout(), canLog(), homeFeed());
  for (QPushButton* b : {m_connect, m_simulated, m_close}) b->setEnabled(true);
  m_simulated->setEnabled(!m_spec.isEmpty() || m_no_arm);
}

void ConnectionDialog::showResult(bool connected, const QString& text) {
  showStatus(text, !connected);
}

void ConnectionDialog::setNoArm() {
  m_spec.clear();
  m_no_arm = true;
  m_arm->setText(tr("The console runs on no arm: the CAN arm did not connect. Connect again, or "
                    "choose the simulated arm."));
  m_simulated->setEnabled(true);
}

void ConnectionDialog::setArm(const QString& spec) {
  m_spec = spec;
  m_no_arm = false;
  m_arm->setText(spec.isEmpty() ? tr("The console runs on the simulated arm.")
                                : tr("The console runs on the CAN arm on %1.").arg(spec));
  m_simulated->setEnabled(!spec.isEmpty());
}

}  // namespace cdhm::widgets
