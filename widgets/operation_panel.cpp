#include "widgets/operation_panel.h"

#include "core/session/session.h"

#include <QEvent>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace cdhm::widgets {

OperationPanel::OperationPanel(QWidget* parent) : QWidget(parent) {
  using K = runtime::Command::Kind;
  auto make = [this](const QString& text, const char* name) {
    auto* b = new QPushButton(text, this);
    b->setObjectName(name);
    b->setMinimumHeight(30);
    return b;
  };
  m_pretension = make(QString(), "pretension");
  m_enable = make(QString(), "enable");
  m_start = make(QString(), "start");
  m_hold = make(QString(), "hold");
  m_ack = make(QString(), "acknowledge");
  m_estop = make(QString(), "estop");
  m_estop->setMinimumHeight(56);
  m_estop->setStyleSheet("QPushButton { background: #c0392b; color: white; font-weight: bold; font-size: 16px; }");
  connect(m_pretension, &QPushButton::clicked, this, [this] { emit commandRequested(K::kPretension); });
  connect(m_enable, &QPushButton::clicked, this, [this] { emit commandRequested(K::kLatch); });
  connect(m_start, &QPushButton::clicked, this, [this] { emit commandRequested(K::kStart); });
  connect(m_hold, &QPushButton::clicked, this, [this] { emit commandRequested(K::kHold); });
  connect(m_ack, &QPushButton::clicked, this, [this] { emit commandRequested(K::kAcknowledge); });
  connect(m_estop, &QPushButton::clicked, this, &OperationPanel::emergencyStopRequested);
  m_state = new QLabel(this);
  m_state->setObjectName("stateLabel");
  m_banner = new QLabel(this);
  m_banner->setObjectName("faultBanner");
  m_banner->setWordWrap(true);
  m_banner->setStyleSheet("QLabel { background: #7b1f1f; color: white; padding: 6px; font-weight: bold; }");
  m_banner->hide();
  auto* grid = new QGridLayout;
  grid->addWidget(m_pretension, 0, 0);
  grid->addWidget(m_enable, 0, 1);
  grid->addWidget(m_start, 1, 0);
  grid->addWidget(m_hold, 1, 1);
  grid->addWidget(m_ack, 2, 0, 1, 2);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(m_estop);
  layout->addWidget(m_state);
  layout->addWidget(m_banner);
  layout->addLayout(grid);
  layout->addStretch(1);
  retranslate();
}

void OperationPanel::retranslate() {
  m_pretension->setText(tr("Pretension"));
  m_enable->setText(tr("Enable without pretension"));
  m_start->setText(tr("Start"));
  m_hold->setText(tr("Hold"));
  m_ack->setText(tr("Acknowledge"));
  m_estop->setText(tr("E-STOP  (Esc)"));
  m_pretension->setToolTip(m_pretension_available ? QString()
                                                  : tr("This arm reports no cable tension (its arm file has no motors.current, so the drives' "
                                                       "currents say nothing of the cables): pretension it beforehand, then use Enable "
                                                       "without pretension."));
  showSnapshot(m_last);
}

void OperationPanel::setPretensionAvailable(bool available) {
  m_pretension_available = available;
  retranslate();
}

void OperationPanel::setReplay(bool replay) {
  m_replay = replay;
  showSnapshot(m_last);
}

void OperationPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

QPushButton* OperationPanel::button(const QString& object_name) const { return findChild<QPushButton*>(object_name); }

QString OperationPanel::bannerText() const { return m_banner->isVisible() || !m_banner->isHidden() ? m_banner->text() : QString(); }

void OperationPanel::showSnapshot(const runtime::ArmSnapshot& s) {
  using S = runtime::State;
  m_last.state = s.state;
  m_last.fault = s.fault;
  m_state->setText(tr("State: %1").arg(session::Session::stateDisplayName(s.state)));
  m_last.stale_since_s = s.stale_since_s;
  m_pretension->setEnabled(m_pretension_available && (s.state == S::kConnected || s.state == S::kReady));
  m_enable->setEnabled(s.state == S::kConnected);
  m_start->setEnabled(s.state == S::kReady || s.state == S::kHolding);
  m_hold->setEnabled(s.state == S::kRunning);
  // A fault that needs a reconnect cannot be acknowledged (it would fault again at once).
  const bool reconnect = s.state == S::kFault && s.fault.reconnect;
  m_ack->setEnabled((s.state == S::kFault && !reconnect) || s.state == S::kEStopped);
  m_ack->setToolTip(reconnect ? tr("This fault needs the arm connected anew: Arm → Connect to CAN arm…") : QString());
  if (m_replay)
    for (QPushButton* b : {m_pretension, m_enable, m_start, m_hold, m_ack}) b->setEnabled(false);
  if (s.state == S::kFault) {
    QString where;
    if (s.fault.node >= 0) where += tr("node %1 ").arg(s.fault.node);
    if (s.fault.bus >= 0) where += tr("on bus %1 ").arg(s.fault.bus);
    const QString text = QString::fromUtf8(s.fault.text.data());
    m_banner->setText(reconnect ? tr("FAULT %1— %2. Every motor is held. Reconnect the arm to continue (Arm → Connect to CAN arm…): "
                                     "acknowledging cannot clear this fault.")
                                      .arg(where, text)
                                : tr("FAULT %1— %2. Every motor is held; acknowledge to continue.").arg(where, text));
    m_banner->show();
  } else if (s.state == S::kEStopped) {
    m_banner->setText(tr("E-STOP — every motor is held; acknowledge to continue."));
    m_banner->show();
  } else {
    m_banner->hide();
    m_banner->clear();
  }
}

}  // namespace cdhm::widgets
