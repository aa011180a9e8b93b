#include "widgets/controller_panel.h"

#include <QComboBox>
#include <QEvent>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>

#include "core/io/arm_file.h"
#include "core/model/units.h"
#include "widgets/bounded_spin_box.h"

namespace cdhm::widgets {
namespace {

// Typed entries beyond the range are refused visibly and the box keeps its value, never turned
// into another number (a plain QDoubleSpinBox made "500" mm/s into 5 and "-1" 1/s into 1, and
// Apply sent those).
BoundedSpinBox* spin(double lo, double hi, int decimals, const QString& suffix) {
  auto* s = new BoundedSpinBox;
  s->setRange(lo, hi);
  s->setDecimals(decimals);
  s->setSuffix(suffix);
  return s;
}
}  // namespace

ControllerPanel::ControllerPanel(const model::ArmModel& model, QWidget* parent) : QWidget(parent), m_arm(model) {
  m_type = new QComboBox;
  for (auto t : {model::ControllerType::kPullerFollower, model::ControllerType::kAngleOnly, model::ControllerType::kPullerFollowerFf})
    m_type->addItem(QString::fromStdString(io::controllerTypeName(t)), static_cast<int>(t));
  m_k_theta = spin(0.01, 200, 2, QString());
  m_k_eps = spin(0, 200, 2, QString());
  m_dz_alpha = spin(0, 2, 3, QString());
  m_dz_beta = spin(0, 2, 3, QString());
  m_eps_d = spin(-5, 5, 3, QString());
  m_speed = spin(0.1, model.motors.max_speed_m_s * 1000, 2, QString());
  m_rate = new QLabel;
  m_status = new QLabel;
  m_status->setObjectName("controllerStatus");
  for (BoundedSpinBox* box : boxes())
    connect(box, &BoundedSpinBox::entryRefused, this, [this, box](const QString& entry) {
      m_status->setText(tr("%1: %2 refused, the range is %3").arg(labelOf(box), entry, box->rangeText()));
      emit message(m_status->text());
    });
  m_status->setWordWrap(true);
  auto* apply_btn = m_apply = new QPushButton;
  apply_btn->setObjectName("applyController");
  connect(apply_btn, &QPushButton::clicked, this, &ControllerPanel::apply);
  m_form = new QFormLayout(this);
  // Labels made here (addRow with an empty string makes none, and retranslate() names them).
  for (QWidget* w : std::initializer_list<QWidget*>{m_type, m_k_theta, m_k_eps, m_dz_alpha, m_dz_beta, m_eps_d, m_speed, m_rate}) {
    auto* label = new QLabel;
    label->setBuddy(w);
    m_form->addRow(label, w);
  }
  m_form->addRow(apply_btn);
  m_form->addRow(m_status);
  retranslate();
  setParams(model.controller);
}

void ControllerPanel::retranslate() {
  const QStringList labels = {tr("Controller"), tr("k_θ (angle gain)"), tr("k_ε (elongation gain)"),
                              tr("Dead zone α"), tr("Dead zone β"),
                              tr("ε_d (desired elongation)"), tr("Cable speed limit"), tr("Control rate")};
  for (int row = 0; row < labels.size(); ++row)
    if (auto* item = m_form->itemAt(row, QFormLayout::LabelRole))
      if (auto* label = qobject_cast<QLabel*>(item->widget())) label->setText(labels[row]);
  // The laws by name for the operator (the data is the arm file's identifier).
  const std::pair<model::ControllerType, QString> laws[] = {{model::ControllerType::kPullerFollower, tr("Puller–follower (the paper's law)")},
                                                            {model::ControllerType::kAngleOnly, tr("Angle only (no elongation loop)")},
                                                            {model::ControllerType::kPullerFollowerFf, tr("Puller–follower with feedforward (default)")}};
  for (const auto& [type, text] : laws)
    if (const int k = m_type->findData(static_cast<int>(type)); k >= 0) m_type->setItemText(k, text);
  m_k_theta->setSuffix(tr(" 1/s"));
  m_k_eps->setSuffix(tr(" 1/s"));
  m_dz_alpha->setSuffix(tr(" °"));
  m_dz_beta->setSuffix(tr(" °"));
  m_eps_d->setSuffix(tr(" mm"));
  m_speed->setSuffix(tr(" mm/s"));
  for (BoundedSpinBox* box : boxes()) box->setDescription(labelOf(box));
  m_rate->setText(tr("%1 Hz (set at connection)").arg(m_arm.controller.rate_hz));
  m_apply->setText(tr("Apply"));
}

void ControllerPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

void ControllerPanel::setParams(const model::ControllerParams& p) {
  m_type->setCurrentIndex(m_type->findData(static_cast<int>(p.type)));
  m_k_theta->setValue(p.k_theta_per_s);
  m_k_eps->setValue(p.k_eps_per_s);
  m_dz_alpha->setValue(p.dead_zone_alpha_rad / kDegToRad);
  m_dz_beta->setValue(p.dead_zone_beta_rad / kDegToRad);
  m_eps_d->setValue(p.eps_desired_m * 1000);
  m_speed->setValue(p.max_speed_m_s * 1000);
}

model::ControllerParams ControllerPanel::edited(QString* error) const {
  model::ControllerParams p = m_arm.controller;
  p.type = static_cast<model::ControllerType>(m_type->currentData().toInt());
  p.k_theta_per_s = m_k_theta->value();
  p.k_eps_per_s = m_k_eps->value();
  p.dead_zone_alpha_rad = m_dz_alpha->value() * kDegToRad;
  p.dead_zone_beta_rad = m_dz_beta->value() * kDegToRad;
  p.eps_desired_m = m_eps_d->value() / 1000;
  p.max_speed_m_s = m_speed->value() / 1000;
  if (error) {
    model::ArmModel check = m_arm;
    check.controller = p;
    const auto problems = model::validate(check);
    *error = problems.empty() ? QString()
                              : tr("%1: %2").arg(QString::fromStdString(problems[0].field), QString::fromStdString(problems[0].reason));
  }
  return p;
}

std::array<BoundedSpinBox*, 6> ControllerPanel::boxes() const { return {m_k_theta, m_k_eps, m_dz_alpha, m_dz_beta, m_eps_d, m_speed}; }

QString ControllerPanel::labelOf(QWidget* field) const {
  const auto* label = qobject_cast<QLabel*>(m_form->labelForField(field));
  return label ? label->text() : QString();
}

void ControllerPanel::apply() {
  QString error;
  const model::ControllerParams p = edited(&error);
  if (!error.isEmpty()) {
    m_status->setText(tr("Not applied: %1").arg(error));
    emit message(m_status->text());
    return;
  }
  m_status->setText(tr("Applied: %1").arg(m_type->currentText()));
  emit paramsRequested(p);
  emit message(m_status->text());
}

}  // namespace cdhm::widgets
