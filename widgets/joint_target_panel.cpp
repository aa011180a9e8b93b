#include "widgets/joint_target_panel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QVBoxLayout>
#include <cmath>
#include <limits>

#include "core/model/units.h"
#include "core/session/session.h"
#include "widgets/bounded_spin_box.h"

namespace cdhm::widgets {
namespace {
// Below this the editor and the commanded target are the same (the editors show 2 decimals).
constexpr double kSameDeg = 0.005;
}  // namespace

JointTargetPanel::JointTargetPanel(const model::ArmModel& model, QWidget* parent)
    : QWidget(parent),
      m_arm(model),
      m_edited(model.angles(), false),
      m_measured(Eigen::VectorXd::Zero(model.angles())),
      m_commanded(Eigen::VectorXd::Zero(model.angles())) {
  QWidget* table = buildTargetTable();

  m_apply = new QPushButton;
  m_apply->setObjectName("applyTargets");
  m_zero = new QPushButton;
  m_zero->setObjectName("zeroTargets");
  m_hold = new QPushButton;
  m_hold->setObjectName("holdCurrent");
  connect(m_apply, &QPushButton::clicked, this, &JointTargetPanel::apply);
  connect(m_zero, &QPushButton::clicked, this, &JointTargetPanel::zeroAll);
  connect(m_hold, &QPushButton::clicked, this, &JointTargetPanel::holdCurrent);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(m_apply);
  buttons->addWidget(m_zero);
  buttons->addWidget(m_hold);

  buildGenerator();
  m_status = new QLabel;
  m_status->setObjectName("targetStatus");
  m_status->setWordWrap(true);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(table, 1);
  layout->addLayout(buttons);
  layout->addWidget(m_gen_box);
  layout->addWidget(m_status);
  retranslate();
}

// A row per joint: its α and β target as a spin box and a slider, both within the soft limits.
QWidget* JointTargetPanel::buildTargetTable() {
  const model::ArmModel& model = m_arm;
  const double lim_deg = model.controller.soft_limit_rad / kDegToRad;
  auto* grid = new QGridLayout;
  for (int c = 0; c < 3; ++c) m_headers.push_back(new QLabel);
  grid->addWidget(m_headers[0], 0, 0);
  grid->addWidget(m_headers[1], 0, 1, 1, 2);
  grid->addWidget(m_headers[2], 0, 3, 1, 2);
  for (int i = 0; i < model.joints(); ++i) {
    m_joint_labels.push_back(new QLabel);
    grid->addWidget(m_joint_labels.back(), i + 1, 0);
    for (int axis = 0; axis < 2; ++axis) {
      const int k = 2 * i + axis;
      auto* spin = new BoundedSpinBox;
      spin->setRange(-lim_deg, lim_deg);
      spin->setDecimals(2);
      spin->setSingleStep(0.5);
      spin->setObjectName(QString("target_%1_%2").arg(i + 1).arg(axis == 0 ? "alpha" : "beta"));
      auto* slider = new QSlider(Qt::Horizontal);
      slider->setRange(int(-lim_deg * 10), int(lim_deg * 10));
      // The operator's changes (the mirror below sets both with their signals blocked).
      connect(slider, &QSlider::valueChanged, spin, [spin](int v) {
        if (std::lround(spin->value() * 10) != v) spin->setValue(v / 10.0);
      });
      connect(spin, &QDoubleSpinBox::valueChanged, this, [this, k, slider](double v) {
        const QSignalBlocker quiet(slider);
        slider->setValue(int(std::lround(v * 10)));
        markEdited(k, std::abs(v - m_commanded[k] / kDegToRad) >= kSameDeg);
      });
      connect(spin, &BoundedSpinBox::entryRefused, this, [this, k, spin](const QString& entry) {
        emit message(setNote([this, k, spin, entry] {
          return tr("%1: %2 refused, the range is %3").arg(axisName(k), entry, spin->rangeText());
        }));
      });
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
  return scroll;
}

// Presets and the generator (a step or a sine on one axis), in m_gen_box.
void JointTargetPanel::buildGenerator() {
  const model::ArmModel& model = m_arm;
  const double lim_deg = model.controller.soft_limit_rad / kDegToRad;
  m_presets = new QComboBox;
  m_presets->setObjectName("presets");
  for (int k = 0; k < presetNames().size(); ++k) m_presets->addItem(QString());
  m_run_preset = new QPushButton;
  m_run_preset->setObjectName("runPreset");
  connect(m_run_preset, &QPushButton::clicked, this, [this] { startPreset(presetNames().at(m_presets->currentIndex())); });
  m_gen_joint = new QComboBox;
  for (int i = 1; i <= model.joints(); ++i) m_gen_joint->addItem(QString(), i);
  m_gen_axis = new QComboBox;
  m_gen_axis->addItems({QString(), QString()});
  m_gen_shape = new QComboBox;
  m_gen_shape->setObjectName("generatorShape");
  m_gen_shape->addItems({QString(), QString()});
  m_gen_amplitude = new BoundedSpinBox;
  m_gen_amplitude->setObjectName("generatorAmplitude");
  m_gen_amplitude->setRange(0, lim_deg);
  m_gen_amplitude->setValue(10);
  m_gen_period = new BoundedSpinBox;
  m_gen_period->setRange(0.5, 120);
  m_gen_period->setValue(8);
  m_gen_start = new QPushButton;
  m_gen_start->setObjectName("startGenerator");
  m_gen_stop = new QPushButton;
  m_gen_stop->setObjectName("stopSequence");
  connect(m_gen_start, &QPushButton::clicked, this, &JointTargetPanel::startGenerator);
  connect(m_gen_stop, &QPushButton::clicked, this, &JointTargetPanel::sequenceStopRequested);
  auto* gen = new QGridLayout;
  gen->addWidget(m_presets, 0, 0, 1, 4);
  gen->addWidget(m_run_preset, 0, 4);
  gen->addWidget(m_gen_joint, 1, 0);
  gen->addWidget(m_gen_axis, 1, 1);
  gen->addWidget(m_gen_shape, 1, 2);
  gen->addWidget(m_gen_amplitude, 1, 3);
  gen->addWidget(m_gen_period, 1, 4);
  gen->addWidget(m_gen_start, 2, 3);
  gen->addWidget(m_gen_stop, 2, 4);
  m_gen_box = new QGroupBox;
  m_gen_box->setLayout(gen);
}

void JointTargetPanel::retranslate() {
  const double lim_deg = m_arm.controller.soft_limit_rad / kDegToRad;
  m_headers[0]->setText(tr("Joint"));
  m_headers[1]->setText(tr("α (deg, ±%1)").arg(lim_deg, 0, 'f', 1));
  m_headers[2]->setText(tr("β (deg, ±%1)").arg(lim_deg, 0, 'f', 1));
  for (size_t i = 0; i < m_joint_labels.size(); ++i) {
    m_joint_labels[i]->setText(tr("J%1").arg(i + 1));
    m_gen_joint->setItemText(int(i), tr("J%1").arg(i + 1));
  }
  for (std::size_t k = 0; k < m_spins.size(); ++k) {
    m_spins[k]->setSuffix(tr(" °"));
    m_spins[k]->setDescription(tr("Target of %1 (soft limit ±%2°)").arg(axisName(int(k))).arg(lim_deg, 0, 'f', 1));
  }
  m_apply->setText(tr("Apply"));
  m_apply->setToolTip(tr("Send the edited targets (marked) to the arm"));
  m_zero->setText(tr("Zero all"));
  m_zero->setToolTip(tr("Fill every editor with 0°; Apply sends them"));
  m_hold->setText(tr("Hold current"));
  m_hold->setToolTip(tr("Make the measured pose the targets, at once"));
  for (int k = 0; k < presetNames().size(); ++k)
    m_presets->setItemText(k, session::Session::sequenceDisplayName(presetNames().at(k).toStdString()));
  m_run_preset->setText(tr("Run preset"));
  m_gen_axis->setItemText(0, tr("α"));
  m_gen_axis->setItemText(1, tr("β"));
  m_gen_shape->setItemText(0, tr("Step"));
  m_gen_shape->setItemText(1, tr("Sine"));
  m_gen_amplitude->setSuffix(tr(" °"));
  m_gen_amplitude->setDescription(tr("Generator amplitude"));
  m_gen_period->setSuffix(tr(" s"));
  m_gen_period->setDescription(tr("Generator period (sine)"));
  m_gen_start->setText(tr("Start generator"));
  m_gen_stop->setText(tr("Stop"));
  m_gen_stop->setToolTip(tr("Stop the running preset or generator; the arm keeps its present targets"));
  if (!m_accepts_targets)
    for (QPushButton* b : {m_apply, m_hold, m_run_preset, m_gen_start}) b->setToolTip(tr("Acknowledge the stop first"));
  else
    for (QPushButton* b : {m_run_preset, m_gen_start}) b->setToolTip(QString());
  m_gen_box->setTitle(tr("Presets and generator"));
  m_status->setText(statusText());
}

void JointTargetPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

QStringList JointTargetPanel::presetNames() { return {"alpha-step", "beta-step", "six-joint", "sine"}; }

QString JointTargetPanel::axisName(int k) const {
  return tr("J%1 %2").arg(k / 2 + 1).arg(k % 2 == 0 ? QStringLiteral("α") : QStringLiteral("β"));
}

BoundedSpinBox* JointTargetPanel::spinBox(int joint, model::Axis axis) const {
  return m_spins[2 * (joint - 1) + static_cast<int>(axis)];
}

Eigen::VectorXd JointTargetPanel::editedTargets() const {
  Eigen::VectorXd t(m_arm.angles());
  for (int k = 0; k < m_arm.angles(); ++k) t[k] = m_spins[k]->value() * kDegToRad;
  return t;
}

bool JointTargetPanel::setEdited(int joint, model::Axis axis, double deg) {
  BoundedSpinBox* spin = spinBox(joint, axis);
  if (!(deg >= spin->minimum() && deg <= spin->maximum())) {
    const int k = 2 * (joint - 1) + int(axis);
    emit message(setNote([this, k, deg, spin] {
      return tr("%1: %2 refused, the range is %3").arg(axisName(k)).arg(deg).arg(spin->rangeText());
    }));
    return false;
  }
  spin->setValue(deg);
  return true;
}

int JointTargetPanel::editedCount() const { return int(std::count(m_edited.begin(), m_edited.end(), true)); }

void JointTargetPanel::markEdited(int k, bool edited) {
  if (m_edited[k] == edited) return;
  m_edited[k] = edited;
  QFont f = m_spins[k]->font();
  f.setBold(edited);
  m_spins[k]->setFont(f);
  m_status->setText(statusText());
}

void JointTargetPanel::apply() {
  const Eigen::VectorXd t = editedTargets();
  // The event log names what changed: joint, axis, from and to.
  struct Change {
    int k;
    double from_deg, to_deg;
  };
  std::vector<Change> changes;
  for (int k = 0; k < m_arm.angles(); ++k)
    if (std::abs(t[k] - m_commanded[k]) / kDegToRad >= kSameDeg) changes.push_back({k, m_commanded[k] / kDegToRad, t[k] / kDegToRad});
  emit targetsRequested(t);
  if (!changes.empty()) emit jointOperated(changes.front().k / 2 + 1);
  emit message(setNote([this, changes] {
    if (changes.empty()) return tr("Targets applied (unchanged)");
    QStringList text;
    for (const Change& c : changes) text << tr("%1 %2° → %3°").arg(axisName(c.k)).arg(c.from_deg, 0, 'f', 2).arg(c.to_deg, 0, 'f', 2);
    return tr("Targets applied: %1").arg(text.join(", "));
  }));
  // The editors now hold what was commanded; the next snapshots confirm it.
  m_commanded = t;
  for (int k = 0; k < m_arm.angles(); ++k) markEdited(k, false);
  m_status->setText(statusText());
}

void JointTargetPanel::zeroAll() {
  for (auto* s : m_spins) s->setValue(0);
  if (editedCount() > 0)
    setNote([] { return tr("Zero filled in: Apply sends it"); });
  else
    setNote({});
}

void JointTargetPanel::holdCurrent() {
  for (int k = 0; k < m_arm.angles(); ++k) {
    const double lim = m_arm.controller.soft_limit_rad;
    m_spins[k]->setValue(std::clamp(m_measured[k], -lim, lim) / kDegToRad);
  }
  apply();
}

void JointTargetPanel::showSnapshot(const runtime::ArmSnapshot& s) {
  using S = runtime::State;
  m_measured = s.angles_rad;
  m_commanded = s.desired_rad;
  // The editors follow the commanded targets, except the ones being edited (and the one with the
  // keyboard focus, whose text may be half typed).
  for (int k = 0; k < m_arm.angles(); ++k) {
    BoundedSpinBox* spin = m_spins[k];
    const double deg = s.desired_rad[k] / kDegToRad;
    if (std::abs(spin->value() - deg) < kSameDeg) {
      markEdited(k, false);
      continue;
    }
    if (m_edited[k] || spin->hasFocus()) continue;
    const QSignalBlocker quiet_spin(spin), quiet_slider(m_sliders[k]);
    spin->setValue(deg);
    m_sliders[k]->setValue(int(std::lround(deg * 10)));
  }
  const bool accepts = s.state != S::kFault && s.state != S::kEStopped;
  if (accepts != m_accepts_targets) {
    // While stopped the control cycle refuses targets: so do the buttons, saying why.
    m_accepts_targets = accepts;
    for (QPushButton* b : {m_apply, m_hold, m_run_preset, m_gen_start}) b->setEnabled(accepts);
    retranslate();
  }
  m_gen_stop->setEnabled(s.targets_sequence.active);
  showSequence(s.targets_sequence);
}

void JointTargetPanel::showSequence(const runtime::ArmSnapshot::SequenceState& q) {
  const bool changed = q.active != m_sequence.active || q.ended != m_sequence.ended ||
                       std::lround(q.elapsed_s * 10) != std::lround(m_sequence.elapsed_s * 10);
  m_sequence = q;
  if (changed) m_status->setText(statusText());
}

QString JointTargetPanel::setNote(std::function<QString()> note) {
  m_note = std::move(note);
  m_status->setText(statusText());
  return m_note ? m_note() : QString();
}

QString JointTargetPanel::statusText() const {
  using End = runtime::ArmSnapshot::SequenceState::End;
  const runtime::ArmSnapshot::SequenceState& q = m_sequence;
  const QString name = session::Session::sequenceDisplayName(q.name.data());
  QString line;
  if (q.active) {
    line = std::isfinite(q.duration_s) ? tr("Running: %1, %2 of %3 s").arg(name).arg(q.elapsed_s, 0, 'f', 1).arg(q.duration_s, 0, 'f', 1)
                                       : tr("Running: %1, %2 s (until stopped)").arg(name).arg(q.elapsed_s, 0, 'f', 1);
  } else if (q.last_end == End::kDone) {
    line = tr("%1 done").arg(name);
  } else if (q.last_end == End::kCancelled) {
    line = tr("%1 stopped at %2 s: %3").arg(name).arg(q.elapsed_s, 0, 'f', 1).arg(session::Session::causeText(q.last_cause.data()));
  } else if (q.last_end == End::kRefused) {
    line = tr("%1 refused: %2").arg(name, session::Session::causeText(q.last_cause.data()));
  }
  QStringList lines;
  if (!line.isEmpty()) lines << line;
  if (const int n = editedCount(); n > 0) lines << tr("%n target(s) edited, not applied (bold)", nullptr, n);
  if (m_note)
    if (QString note = m_note(); !note.isEmpty()) lines << note;
  return lines.join('\n');
}

bool JointTargetPanel::startPreset(const QString& name) {
  planning::TargetSequence seq;
  if (!planning::presetSequence(name.toStdString(), seq)) return false;
  m_note = nullptr;
  emit sequenceRequested(seq, Eigen::VectorXd::Zero(m_arm.angles()), false);
  return true;
}

bool JointTargetPanel::startGenerator() {
  const int k = 2 * (m_gen_joint->currentData().toInt() - 1) + m_gen_axis->currentIndex();
  const double amp = m_gen_amplitude->value() * kDegToRad;
  const planning::TargetSequence seq =
      m_gen_shape->currentIndex() == 0 ? planning::stepSequence("gen-step", k, amp)
                                       : planning::sineSequence("gen-sine", k, amp, m_gen_period->value(), std::numeric_limits<double>::infinity());
  // Checked here against the commanded targets for an answer at once; the control thread checks
  // again against the targets it has when it starts.
  const std::string why = seq.check(m_arm.angles(), m_arm.controller.soft_limit_rad, m_commanded);
  if (!why.empty()) {
    emit message(setNote([why] { return tr("Generator refused: %1").arg(session::Session::causeText(why.c_str())); }));
    return false;
  }
  m_note = nullptr;
  emit sequenceRequested(seq, m_commanded, true);
  emit jointOperated(k / 2 + 1);
  return true;
}

}  // namespace cdhm::widgets
