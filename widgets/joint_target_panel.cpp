#include "widgets/joint_target_panel.h"

#include <QComboBox>
#include <QEvent>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <numbers>

namespace cdhm::widgets {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

JointTargetPanel::JointTargetPanel(const model::ArmModel& model, QWidget* parent)
    : QWidget(parent), m_arm(model), m_measured(Eigen::VectorXd::Zero(model.angles())), m_base(Eigen::VectorXd::Zero(model.angles())) {
  const double lim_deg = model.controller.soft_limit_rad / kDeg;
  auto* grid = new QGridLayout;
  for (int c = 0; c < 3; ++c) m_headers.push_back(new QLabel);
  grid->addWidget(m_headers[0], 0, 0);
  grid->addWidget(m_headers[1], 0, 1, 1, 2);
  grid->addWidget(m_headers[2], 0, 3, 1, 2);
  for (int i = 0; i < model.joints(); ++i) {
    m_joint_labels.push_back(new QLabel);
    grid->addWidget(m_joint_labels.back(), i + 1, 0);
    for (int axis = 0; axis < 2; ++axis) {
      auto* spin = new QDoubleSpinBox;
      spin->setRange(-lim_deg, lim_deg);
      spin->setDecimals(2);
      spin->setSingleStep(0.5);
      spin->setObjectName(QString("target_%1_%2").arg(i + 1).arg(axis == 0 ? "alpha" : "beta"));
      auto* slider = new QSlider(Qt::Horizontal);
      slider->setRange(int(-lim_deg * 10), int(lim_deg * 10));
      connect(slider, &QSlider::valueChanged, spin, [spin](int v) {
        if (std::lround(spin->value() * 10) != v) spin->setValue(v / 10.0);
      });
      connect(spin, &QDoubleSpinBox::valueChanged, slider, [slider](double v) { slider->setValue(int(std::lround(v * 10))); });
      grid->addWidget(spin, i + 1, 1 + 2 * axis);
      grid->addWidget(slider, i + 1, 2 + 2 * axis);
      m_spins.push_back(spin);
      m_sliders.push_back(slider);
    }
  }
  auto* table = new QWidget;
  table->setLayout(grid);
  auto* scroll = new QScrollArea;
  scroll->setWidget(table);
  scroll->setWidgetResizable(true);

  auto* apply_btn = m_apply = new QPushButton;
  apply_btn->setObjectName("applyTargets");
  auto* zero_btn = m_zero = new QPushButton;
  auto* hold_btn = m_hold = new QPushButton;
  connect(apply_btn, &QPushButton::clicked, this, &JointTargetPanel::apply);
  connect(zero_btn, &QPushButton::clicked, this, &JointTargetPanel::zeroAll);
  connect(hold_btn, &QPushButton::clicked, this, &JointTargetPanel::holdCurrent);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(apply_btn);
  buttons->addWidget(zero_btn);
  buttons->addWidget(hold_btn);

  // Presets and the generator.
  auto* presets = m_presets = new QComboBox;
  for (int k = 0; k < 4; ++k) presets->addItem(QString());
  auto* run_preset = m_run_preset = new QPushButton;
  connect(run_preset, &QPushButton::clicked, this, [this, presets] { startPreset(presetNames().at(presets->currentIndex())); });
  m_gen_joint = new QComboBox;
  for (int i = 1; i <= model.joints(); ++i) m_gen_joint->addItem(QString(), i);
  m_gen_axis = new QComboBox;
  m_gen_axis->addItems({QString(), QString()});
  m_gen_shape = new QComboBox;
  m_gen_shape->addItems({QString(), QString()});
  m_gen_amplitude = new QDoubleSpinBox;
  m_gen_amplitude->setRange(0, lim_deg);
  m_gen_amplitude->setValue(10);

  m_gen_period = new QDoubleSpinBox;
  m_gen_period->setRange(0.5, 120);
  m_gen_period->setValue(8);

  auto* gen_start = m_gen_start = new QPushButton;
  auto* gen_stop = m_gen_stop = new QPushButton;
  connect(gen_start, &QPushButton::clicked, this, [this] {
    const QString shape = m_gen_shape->currentIndex() == 0 ? "gen-step" : "gen-sine";
    startPreset(shape);
  });
  connect(gen_stop, &QPushButton::clicked, this, [this] {
    m_running.clear();
    m_timer->stop();
    m_status->setText(tr("Generator stopped"));
  });
  auto* gen = new QGridLayout;
  gen->addWidget(presets, 0, 0, 1, 4);
  gen->addWidget(run_preset, 0, 4);
  gen->addWidget(m_gen_joint, 1, 0);
  gen->addWidget(m_gen_axis, 1, 1);
  gen->addWidget(m_gen_shape, 1, 2);
  gen->addWidget(m_gen_amplitude, 1, 3);
  gen->addWidget(m_gen_period, 1, 4);
  gen->addWidget(gen_start, 2, 3);
  gen->addWidget(gen_stop, 2, 4);
  auto* gen_box = m_gen_box = new QGroupBox;
  gen_box->setLayout(gen);
  m_status = new QLabel;
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(scroll, 1);
  layout->addLayout(buttons);
  layout->addWidget(gen_box);
  layout->addWidget(m_status);
  m_timer = new QTimer(this);
  m_timer->setInterval(20);  // 50 Hz updates of a running sequence
  connect(m_timer, &QTimer::timeout, this, &JointTargetPanel::generatorTick);
  retranslate();
}

void JointTargetPanel::retranslate() {
  const double lim_deg = m_arm.controller.soft_limit_rad / kDeg;
  m_headers[0]->setText(tr("Joint"));
  m_headers[1]->setText(tr("α (deg)"));
  m_headers[2]->setText(tr("β (deg)"));
  for (size_t i = 0; i < m_joint_labels.size(); ++i) {
    m_joint_labels[i]->setText(tr("J%1").arg(i + 1));
    m_gen_joint->setItemText(int(i), tr("J%1").arg(i + 1));
  }
  for (QDoubleSpinBox* spin : m_spins) {
    spin->setSuffix(tr(" °"));
    spin->setToolTip(tr("Soft limit ±%1°").arg(lim_deg, 0, 'f', 1));
  }
  m_apply->setText(tr("Apply"));
  m_zero->setText(tr("Zero all"));
  m_hold->setText(tr("Hold current"));
  m_presets->setItemText(0, tr("Single-joint step (α1 0→10°)"));
  m_presets->setItemText(1, tr("Single-joint step (β1 0→10°)"));
  m_presets->setItemText(2, tr("Six-joint sequence (each 0→10°, 2 s apart)"));
  m_presets->setItemText(3, tr("Single-joint sine (α1 ±10°, 8 s)"));
  m_run_preset->setText(tr("Run preset"));
  m_gen_axis->setItemText(0, tr("α"));
  m_gen_axis->setItemText(1, tr("β"));
  m_gen_shape->setItemText(0, tr("Step"));
  m_gen_shape->setItemText(1, tr("Sine"));
  m_gen_amplitude->setSuffix(tr(" °"));
  m_gen_period->setSuffix(tr(" s"));
  m_gen_start->setText(tr("Start generator"));
  m_gen_stop->setText(tr("Stop"));
  m_gen_box->setTitle(tr("Presets and generator"));
}

void JointTargetPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

QStringList JointTargetPanel::presetNames() { return {"alpha-step", "beta-step", "six-joint", "sine"}; }

QDoubleSpinBox* JointTargetPanel::spinBox(int joint, model::Axis axis) const {
  return m_spins[2 * (joint - 1) + static_cast<int>(axis)];
}

Eigen::VectorXd JointTargetPanel::editedTargets() const {
  Eigen::VectorXd t(m_arm.angles());
  for (int k = 0; k < m_arm.angles(); ++k) t[k] = m_spins[k]->value() * kDeg;
  return t;
}

void JointTargetPanel::setEdited(int joint, model::Axis axis, double deg) { spinBox(joint, axis)->setValue(deg); }

void JointTargetPanel::apply() {
  emit targetsRequested(editedTargets());
  emit message(tr("Targets applied"));
}

void JointTargetPanel::zeroAll() {
  m_running.clear();
  m_timer->stop();
  for (auto* s : m_spins) s->setValue(0);
  apply();
}

void JointTargetPanel::holdCurrent() {
  m_running.clear();
  m_timer->stop();
  for (int k = 0; k < m_arm.angles(); ++k) m_spins[k]->setValue(m_measured[k] / kDeg);
  apply();
}

void JointTargetPanel::showSnapshot(const runtime::ArmSnapshot& s) { m_measured = s.angles_rad; }

bool JointTargetPanel::startPreset(const QString& name) {
  if (!presetNames().contains(name) && name != "gen-step" && name != "gen-sine") return false;
  m_running = name;
  m_elapsed = 0;
  m_base = editedTargets();
  if (name == "alpha-step" || name == "beta-step" || name == "six-joint" || name == "sine") m_base.setZero();
  m_timer->start();
  m_status->setText(tr("Running: %1").arg(name));
  generatorTick();
  return true;
}

void JointTargetPanel::generatorTick() {
  if (m_running.isEmpty()) return;
  m_elapsed += m_timer->interval() / 1000.0;
  Eigen::VectorXd t = m_base;
  const double t_s = m_elapsed;
  bool done = false;
  if (m_running == "alpha-step") {
    t[0] = 10 * kDeg;
    done = true;
  } else if (m_running == "beta-step") {
    t[1] = 10 * kDeg;
    done = true;
  } else if (m_running == "six-joint") {
    for (int i = 0; i < 6; ++i)
      if (t_s >= 2.0 * i) t[2 * i] = 10 * kDeg;
    done = t_s >= 10.0;
  } else if (m_running == "sine") {
    t[0] = 10 * kDeg * std::sin(2 * std::numbers::pi * t_s / 8.0);
    done = t_s >= 24.0;
  } else {
    const int k = 2 * (m_gen_joint->currentData().toInt() - 1) + m_gen_axis->currentIndex();
    const double amp = m_gen_amplitude->value() * kDeg;
    if (m_running == "gen-step") {
      t[k] = m_base[k] + amp;
      done = true;
    } else {
      t[k] = m_base[k] + amp * std::sin(2 * std::numbers::pi * t_s / m_gen_period->value());
    }
  }
  for (int k = 0; k < m_arm.angles(); ++k) {
    const QSignalBlocker block(m_spins[k]);
    m_spins[k]->setValue(t[k] / kDeg);
    m_sliders[k]->setValue(int(std::lround(t[k] / kDeg * 10)));
  }
  emit targetsRequested(t);
  if (done) {
    m_timer->stop();
    m_status->setText(tr("%1 done").arg(m_running));
    m_running.clear();
  }
}

}  // namespace cdhm::widgets
