#include "widgets/steering_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QEvent>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QKeySequenceEdit>
#include <QSettings>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "core/io/path_file.h"
#include "core/planning/path_check.h"
#include "widgets/bounded_spin_box.h"
#include "widgets/gamepad_input.h"
#include "widgets/steering_keys.h"
#include "widgets/number_text.h"

namespace cdhm::widgets {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
// The held input is sent again this often (the control thread releases after 0.3 s without it).
constexpr int kResendMs = 50;
// The 3D view's leader at most this often.
constexpr double kOverlayPeriodS = 0.2;

}  // namespace

SteeringPanel::SteeringPanel(const model::ArmModel& model, QWidget* parent)
    : QWidget(parent), m_arm(model), m_keys(new SteeringKeys(this)), m_pad(new GamepadInput(this)), m_resend(new QTimer(this)) {
  auto* layout = new QVBoxLayout(this);
  m_state = new QLabel;
  m_state->setObjectName("steerState");
  m_state->setWordWrap(true);
  m_state->setStyleSheet("QLabel { font-weight: bold; }");
  layout->addWidget(m_state);
  // Follow the leader, tip pointing or Cartesian jog: chosen at rest.
  auto* mode_row = new QHBoxLayout;
  m_mode_label = new QLabel;
  m_mode = new QComboBox;
  m_mode->setObjectName("steerMode");
  m_mode->addItems({QString(), QString(), QString()});
  mode_row->addWidget(m_mode_label);
  mode_row->addWidget(m_mode, 1);
  layout->addLayout(mode_row);
  auto* buttons = new QHBoxLayout;
  m_begin = new QPushButton;
  m_begin->setObjectName("steerBegin");
  m_end = new QPushButton;
  m_end->setObjectName("steerEnd");
  buttons->addWidget(m_begin);
  buttons->addWidget(m_end);
  layout->addLayout(buttons);
  m_keyboard = new QCheckBox;
  m_keyboard->setObjectName("steerKeyboard");
  m_keyboard->setChecked(true);
  m_keys_button = new QPushButton;
  m_keys_button->setObjectName("steerKeys");
  auto* keyboard_row = new QHBoxLayout;
  keyboard_row->addWidget(m_keyboard, 1);
  keyboard_row->addWidget(m_keys_button);
  layout->addLayout(keyboard_row);
  loadKeys();

  // What the keys ask for: a feed speed and a curvature, within the arm's limits.
  auto* form = new QFormLayout;
  m_speed = new BoundedSpinBox;
  m_speed->setObjectName("steerSpeed");
  m_speed->setRange(1.0, 1000.0 * model.feed.max_speed_m_s);
  m_speed->setDecimals(1);
  m_speed->setValue(std::min(20.0, m_speed->maximum()));
  m_speed->setSuffix(" mm/s");
  m_curv = new BoundedSpinBox;
  m_curv->setObjectName("steerCurvature");
  const double limit_deg = 0.999 * planning::planarCurvatureLimit(model.geometry.linkPitch(), model.controller.soft_limit_rad) * kRadToDeg;
  m_curv->setRange(1.0, std::floor(limit_deg));
  m_curv->setDecimals(0);
  m_curv->setValue(std::min(90.0, m_curv->maximum()));
  m_curv->setSuffix(" °/m");
  m_rate = new BoundedSpinBox;
  m_rate->setObjectName("steerTurnRate");
  m_rate->setRange(1.0, std::floor(planning::TipMotion::kMaxTurnRate_rad_s * kRadToDeg));
  m_rate->setDecimals(0);
  m_rate->setValue(10.0);
  m_rate->setSuffix(" °/s");
  m_speed_label = new QLabel;
  m_curv_label = new QLabel;
  m_rate_label = new QLabel;
  form->addRow(m_speed_label, m_speed);
  form->addRow(m_curv_label, m_curv);
  form->addRow(m_rate_label, m_rate);
  layout->addLayout(form);

  buildReadouts(layout);
  // Teach and repeat.
  auto* teach = new QHBoxLayout;
  m_save = new QPushButton;
  m_save->setObjectName("steerSave");
  m_repeat = new QPushButton;
  m_repeat->setObjectName("steerRepeat");
  teach->addWidget(m_save);
  teach->addWidget(m_repeat);
  layout->addLayout(teach);
  m_help = new QLabel;
  m_help->setObjectName("steerHelp");
  m_help->setWordWrap(true);
  m_help->setStyleSheet("QLabel { color: #555; }");
  layout->addWidget(m_help);
  layout->addStretch(1);
  m_status = new QLabel;
  m_status->setObjectName("steerStatus");

  connectInputs();
  retranslate();
  showMode();
  showSnapshot(runtime::ArmSnapshot(model));
}

// What the control thread makes of it: the feed, the curvature or the tip, the counts, the bars.
void SteeringPanel::buildReadouts(QVBoxLayout* layout) {
  const model::ArmModel& model = m_arm;
  m_feed = new QLabel;
  m_feed->setObjectName("steerFeed");
  m_curvature = new QLabel;
  m_curvature->setObjectName("steerCurvatureNow");
  m_clamps = new QLabel;
  m_leader = new QLabel;
  for (QLabel* l : {m_feed, m_curvature, m_clamps, m_leader}) layout->addWidget(l);
  m_feed_bar_label = new QLabel;
  m_feed_bar = new QProgressBar;
  m_feed_bar->setObjectName("steerFeedBar");
  m_feed_bar->setRange(static_cast<int>(std::lround(1000 * model.feed.travel_min_m)),
                       static_cast<int>(std::lround(1000 * model.feed.travel_max_m)));
  m_cable_bar_label = new QLabel;
  m_cable_bar = new QProgressBar;
  m_cable_bar->setObjectName("steerCableBar");
  m_cable_bar->setRange(0, 100);
  for (QWidget* w : std::initializer_list<QWidget*>{m_feed_bar_label, m_feed_bar, m_cable_bar_label, m_cable_bar})
    layout->addWidget(w);
  m_stop = new QLabel;
  m_stop->setObjectName("steerStop");
  m_stop->setWordWrap(true);
  m_stop->setStyleSheet("QLabel { color: #b00020; }");
  layout->addWidget(m_stop);
}

// The buttons, the keyboard, the gamepad and the boxes.
void SteeringPanel::connectInputs() {
  connect(m_begin, &QPushButton::clicked, this, [this] { emit beginRequested(chosenMode()); });
  connect(m_save, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getSaveFileName(this, tr("Save the steered path"), "steered-path.json", tr("Path files (*.json)"));
    if (!file.isEmpty()) saveSteeredPath(file);
  });
  connect(m_repeat, &QPushButton::clicked, this, [this] { emit repeatRequested(steeredPath()); });
  connect(m_keys_button, &QPushButton::clicked, this, &SteeringPanel::editKeys);
  // Another mode while steering: asked for at once (the control thread takes it at rest only).
  connect(m_mode, &QComboBox::currentIndexChanged, this, [this] {
    showMode();
    if (m_active) {
      m_keys->releaseAll();
      emit beginRequested(chosenMode());
    }
  });
  connect(m_end, &QPushButton::clicked, this, [this] {
    m_keys->releaseAll();
    emit endRequested();
  });
  connect(m_keys, &SteeringKeys::changed, this, [this] {
    sendInput();
    updateStatus();
  });
  const auto scale = [this](int dir) { m_speed->setValue(m_speed->value() * (dir > 0 ? 1.1 : 1.0 / 1.1)); };
  connect(m_keys, &SteeringKeys::scaleStep, this, scale);
  connect(m_pad, &GamepadInput::scaleStep, this, scale);
  connect(m_pad, &GamepadInput::changed, this, [this] {
    if (m_active) sendInput();
    updateStatus();
  });
  connect(m_pad, &GamepadInput::connectionChanged, this, [this](bool on) {
    emit message(on ? tr("Gamepad connected: %1").arg(m_pad->name())
                    : tr("Gamepad disconnected%1").arg(m_active ? tr(": steering released, the feed stops") : QString()));
  });
  connect(m_keyboard, &QCheckBox::toggled, this, [this](bool on) {
    m_keys->setArmed(on && m_active);
    updateStatus();
  });
  // A new speed or curvature applies to the held keys at once.
  connect(m_speed, &QDoubleSpinBox::valueChanged, this, [this] { if (m_keys->deadMan()) sendInput(); });
  connect(m_curv, &QDoubleSpinBox::valueChanged, this, [this] { if (m_keys->deadMan()) sendInput(); });
  connect(m_rate, &QDoubleSpinBox::valueChanged, this, [this] { if (m_keys->deadMan()) sendInput(); });
  // An entry beyond the range is refused (the box keeps its value) and said in the event log.
  connect(m_speed, &BoundedSpinBox::entryRefused, this, [this](const QString& entry) {
    emit message(tr("Steering feed speed: %1 refused, the range is %2").arg(entry, m_speed->rangeText()));
  });
  connect(m_curv, &BoundedSpinBox::entryRefused, this, [this](const QString& entry) {
    emit message(tr("Steering curvature: %1 refused, the range is %2 (what the joints can follow)").arg(entry, m_curv->rangeText()));
  });
  m_resend->setInterval(kResendMs);
  connect(m_resend, &QTimer::timeout, this, &SteeringPanel::sendInput);
}

void SteeringPanel::loadKeys() {
  QSettings settings;
  for (int a = 0; a < SteeringKeys::kActions; ++a) {
    const auto action = static_cast<SteeringKeys::Action>(a);
    const QVariant v = settings.value(QString("steering/keys/%1").arg(SteeringKeys::actionName(action)));
    if (v.isValid()) m_keys->setKey(action, v.toInt());  // a bad one keeps the default
  }
}

bool SteeringPanel::setKeys(const std::array<int, SteeringKeys::kActions>& keys) {
  // All or nothing: each key checked against the others as they will be.
  SteeringKeys trial;
  for (int a = 0; a < SteeringKeys::kActions; ++a) trial.setKey(static_cast<SteeringKeys::Action>(a), Qt::Key_F35 - a);
  for (int a = 0; a < SteeringKeys::kActions; ++a) {
    QString why;
    if (!trial.setKey(static_cast<SteeringKeys::Action>(a), keys[static_cast<std::size_t>(a)], &why)) {
      emit message(tr("Steering keys not changed: %1").arg(why));
      return false;
    }
  }
  QSettings settings;
  for (int a = 0; a < SteeringKeys::kActions; ++a) m_keys->setKey(static_cast<SteeringKeys::Action>(a), Qt::Key_F35 - a);
  for (int a = 0; a < SteeringKeys::kActions; ++a) {
    const auto action = static_cast<SteeringKeys::Action>(a);
    m_keys->setKey(action, keys[static_cast<std::size_t>(a)]);
    settings.setValue(QString("steering/keys/%1").arg(SteeringKeys::actionName(action)), keys[static_cast<std::size_t>(a)]);
  }
  retranslate();
  emit message(tr("Steering keys: dead-man %1, feed %2/%3, turn %4/%5, up/down %6/%7")
                   .arg(m_keys->keyText(SteeringKeys::kActDeadMan), m_keys->keyText(SteeringKeys::kActIn),
                        m_keys->keyText(SteeringKeys::kActBack), m_keys->keyText(SteeringKeys::kActLeft),
                        m_keys->keyText(SteeringKeys::kActRight), m_keys->keyText(SteeringKeys::kActUp),
                        m_keys->keyText(SteeringKeys::kActDown)));
  return true;
}

void SteeringPanel::editKeys() {
  QDialog dialog(this);
  dialog.setWindowTitle(tr("Steering keys"));
  auto* form = new QFormLayout(&dialog);
  const QString names[SteeringKeys::kActions] = {tr("Dead-man (hold)"), tr("Feed in"),   tr("Feed back"),
                                                 tr("Turn left"),       tr("Turn right"), tr("Turn up"),
                                                 tr("Turn down"),       tr("Faster"),    tr("Slower")};
  QKeySequenceEdit* edits[SteeringKeys::kActions];
  for (int a = 0; a < SteeringKeys::kActions; ++a) {
    edits[a] = new QKeySequenceEdit(QKeySequence(m_keys->key(static_cast<SteeringKeys::Action>(a))));
    edits[a]->setObjectName(QString("key_%1").arg(SteeringKeys::actionName(static_cast<SteeringKeys::Action>(a))));
    form->addRow(names[a], edits[a]);
  }
  auto* box = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel | QDialogButtonBox::RestoreDefaults);
  form->addRow(box);
  connect(box, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(box, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  connect(box->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, &dialog, [&] {
    for (int a = 0; a < SteeringKeys::kActions; ++a)
      edits[a]->setKeySequence(QKeySequence(SteeringKeys::defaultKey(static_cast<SteeringKeys::Action>(a))));
  });
  // The keyboard steering is off while the keys are edited (they would be taken otherwise).
  const bool armed = m_keys->armed();
  m_keys->setArmed(false);
  if (dialog.exec() == QDialog::Accepted) {
    std::array<int, SteeringKeys::kActions> keys{};
    for (int a = 0; a < SteeringKeys::kActions; ++a) {
      const QKeySequence seq = edits[a]->keySequence();
      keys[static_cast<std::size_t>(a)] = seq.isEmpty() ? 0 : seq[0].key();  // the first key pressed
    }
    setKeys(keys);
  }
  m_keys->setArmed(armed);
}

int SteeringPanel::chosenMode() const { return std::max(0, m_mode->currentIndex()); }

planning::PathSpec SteeringPanel::steeredPath() const {
  planning::PathSpec spec;
  if (m_steered.size() < 2) return spec;
  spec.waypoints_m = m_steered;
  // The leader leaves s = 0 along link 1 and ends along its last piece.
  spec.start_tangent = (m_steered[1] - m_steered[0]).normalized();
  spec.end_tangent = (m_steered.back() - m_steered[m_steered.size() - 2]).normalized();
  return spec;
}

bool SteeringPanel::saveSteeredPath(const QString& file) {
  try {
    io::savePathFile(file.toStdString(), steeredPath());
  } catch (const std::exception& e) {
    emit message(tr("The steered path was not saved: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  emit message(tr("Steered path saved to %1 (%2 waypoints)").arg(file).arg(m_steered.size()));
  return true;
}

void SteeringPanel::showMode() {
  using Mode = runtime::ArmSnapshot::SteerState::Mode;
  const auto mode = static_cast<Mode>(chosenMode());
  m_curv_label->setVisible(mode == Mode::kFollow);
  m_curv->setVisible(mode == Mode::kFollow);
  m_rate_label->setVisible(mode == Mode::kPoint);
  m_rate->setVisible(mode == Mode::kPoint);
  m_speed_label->setVisible(mode != Mode::kPoint);
  m_speed->setVisible(mode != Mode::kPoint);
  m_speed_label->setText(mode == Mode::kJog ? tr("Jog speed") : tr("Feed speed"));
}

void SteeringPanel::sendInput() {
  if (!m_active) return;
  // The gamepad's while its dead-man is held, else the keyboard's: its axes scaled for the mode
  // steering is in (follow: feed speed and curvature; pointing: turn rates; jog: x, y, z speeds).
  using Mode = runtime::ArmSnapshot::SteerState::Mode;
  const double speed = m_speed->value() / 1000.0;
  const double a = m_running_mode == Mode::kPoint ? 0.0 : speed;
  const double b = m_running_mode == Mode::kFollow ? m_curv->value() / kRadToDeg
                   : m_running_mode == Mode::kPoint ? m_rate->value() / kRadToDeg
                                                    : speed;
  m_sent = m_pad->deadMan() ? m_pad->command(a, b) : m_keys->command(a, b);
  if (m_running_mode == Mode::kFollow) emit inputChanged(m_sent);
  else emit tipChanged(Eigen::Vector3d(m_sent.feed_m_s, m_sent.yaw_rad_per_m, m_sent.pitch_rad_per_m));
  // Repeated while a dead-man is held; one zero command when it is let go.
  const bool held = m_pad->deadMan() || m_keys->deadMan();
  if (held && !m_resend->isActive()) m_resend->start();
  if (!held) m_resend->stop();
}

void SteeringPanel::updateStatus() {
  const QString pad = m_pad->connected() ? tr("gamepad %1").arg(m_pad->name()) : QString();
  if (!m_active) {
    m_status->setText(pad.isEmpty() ? tr("Steering: off") : tr("Steering: off (%1)").arg(pad));
  } else if (m_pad->deadMan()) {
    m_status->setText(tr("Steering: %1, dead-man HELD").arg(pad));
  } else if (m_keys->deadMan()) {
    m_status->setText(tr("Steering: keyboard, dead-man HELD"));
  } else if (!m_keys->armed() && pad.isEmpty()) {
    m_status->setText(tr("Steering: no input (keyboard off, no gamepad)"));
  } else {
    const QString inputs = m_keys->armed() ? (pad.isEmpty() ? tr("keyboard") : tr("keyboard or %1").arg(pad)) : pad;
    m_status->setText(tr("Steering: %1, dead-man released (hold Space or RB)").arg(inputs));
  }
  const bool held = m_active && (m_keys->deadMan() || m_pad->deadMan());
  m_status->setStyleSheet(held ? "QLabel { background: #2e7d32; color: white; padding: 0 4px; }" : QString());
}

void SteeringPanel::showSnapshot(const runtime::ArmSnapshot& snapshot) {
  const runtime::ArmSnapshot::SteerState& s = snapshot.steer;
  if (s.active && s.mode != m_running_mode) {
    m_keys->releaseAll();
    m_running_mode = s.mode;
  }
  if (s.active != m_active) {
    m_active = s.active;
    m_keys->setArmed(m_active && m_keyboard->isChecked());
    m_pad->setSteering(m_active);
    if (!m_active) m_resend->stop();
  }
  const bool running = snapshot.state == runtime::State::kRunning;
  using Mode = runtime::ArmSnapshot::SteerState::Mode;
  m_begin->setEnabled(running && !s.active);
  m_end->setEnabled(s.active);
  m_mode->setEnabled(!s.moving);
  m_save->setEnabled(m_steered.size() > 1 && !s.moving);
  m_repeat->setEnabled(m_steered.size() > 1 && !s.active);
  if (!s.active) {
    m_state->setText(running ? tr("Off: Begin to steer from the present shape") : tr("Off: the arm is not running"));
  } else if (s.blocked != 0) {
    m_state->setText(s.mode != Mode::kFollow ? tr("%1: stopped by a limit").arg(m_mode->itemText(static_cast<int>(s.mode)))
                                             : tr("Steering: stopped %1 by a limit").arg(s.blocked > 0 ? tr("feeding in") : tr("feeding back")));
  } else {
    m_state->setText(s.mode == Mode::kFollow ? tr("Steering (follow the leader)") : m_mode->itemText(static_cast<int>(s.mode)));
  }
  m_feed->setText(tr("Feed %1 mm at %2 mm/s").arg(fixedText(1000 * s.feed_ref_m, 1)).arg(fixedText(1000 * s.feed_speed_m_s, 1)));
  if (s.active && s.mode != Mode::kFollow)
    m_curvature->setText(tr("Tip at (%1, %2, %3) mm, pointing %4° left, %5° up")
                             .arg(fixedText(1000 * s.tip_m.x(), 1)).arg(fixedText(1000 * s.tip_m.y(), 1)).arg(fixedText(1000 * s.tip_m.z(), 1))
                             .arg(fixedText(std::atan2(s.tip_direction.y(), s.tip_direction.x()) * kRadToDeg, 1))
                             .arg(fixedText(std::asin(std::clamp(s.tip_direction.z(), -1.0, 1.0)) * kRadToDeg, 1)));
  else
    m_curvature->setText(tr("Curvature: yaw %1 °/m, pitch %2 °/m%3")
                             .arg(fixedText(s.applied.yaw_rad_per_m * kRadToDeg, 1))
                             .arg(fixedText(s.applied.pitch_rad_per_m * kRadToDeg, 1))
                             .arg(s.clamped ? tr(" (clamped to %1 °/m)").arg(s.curvature_limit_per_m * kRadToDeg, 0, 'f', 1) : QString()));
  m_clamps->setText(tr("Clamped %n time(s), stopped %1 time(s)", nullptr, static_cast<int>(s.clamps)).arg(s.stops));
  m_leader->setText(tr("Leader %1 m (grown %2 m)").arg(s.leader_length_m, 0, 'f', 3).arg(s.grown_m, 0, 'f', 3));
  m_leader->setVisible(!s.active || s.mode == Mode::kFollow);  // pointing and jog grow no leader
  m_feed_bar->setValue(static_cast<int>(std::lround(1000 * s.feed_ref_m)));
  m_feed_bar->setFormat(tr("%1 of %2 mm").arg(1000 * s.feed_ref_m, 0, 'f', 0).arg(1000 * m_arm.feed.travel_max_m, 0, 'f', 0));
  const double used = s.cable_limit_m != 0.0 ? std::clamp(s.cable_travel_m / s.cable_limit_m, 0.0, 1.0) : 0.0;
  m_cable_bar->setValue(static_cast<int>(std::lround(100 * used)));
  m_cable_bar->setFormat(s.tightest_cable > 0 ? tr("cable %1: %2 of %3 mm")
                                                     .arg(s.tightest_cable)
                                                     .arg(fixedText(1000 * s.cable_travel_m, 1))
                                                     .arg(1000 * s.cable_limit_m, 0, 'f', 0)
                                               : QString());
  m_cable_bar->setStyleSheet(used > 0.9 ? "QProgressBar::chunk { background: #c62828; }" : QString());
  if (s.stops != m_seen_stops || s.stops == 0) {
    m_seen_stops = s.stops;
    m_stop->setText(s.stops ? tr("Last stop: %1").arg(QString::fromUtf8(s.last_stop.data())) : QString());
  }
  updateStatus();
  // The leader and the heading to the 3D view, a few times a second while it changes.
  // (Once more when steering ends: the leader stays drawn, without the heading.)
  const bool ended = !s.active && m_last_overlay_t >= 0;
  if ((s.leader_points > 1 || s.active) && (ended || (s.active && std::abs(snapshot.t_s - m_last_overlay_t) >= kOverlayPeriodS))) {
    m_last_overlay_t = s.active ? snapshot.t_s : -1;
    ArmScene::PathOverlay o;
    o.live = true;
    o.polyline.assign(s.leader.begin(), s.leader.begin() + s.leader_points);
    if (s.leader_points > 1) m_steered = o.polyline;
    if (s.active) o.heading.assign(s.heading.begin(), s.heading.end());
    emit overlayChanged(o);
  }
}

QString SteeringPanel::stateText() const { return m_state->text(); }
QString SteeringPanel::stopText() const { return m_stop->text(); }

void SteeringPanel::retranslate() {
  m_mode_label->setText(tr("Mode"));
  m_mode->setItemText(0, tr("Follow the leader"));
  m_mode->setItemText(1, tr("Tip pointing"));
  m_mode->setItemText(2, tr("Cartesian jog"));
  m_mode->setToolTip(tr("Follow the leader: the feed pushes the arm in and the body follows the tip's path. "
                        "Tip pointing: the feed held, the distal joints turn the tip. Cartesian jog: the tip moved "
                        "along x, y, z of the base frame by every joint and the feed. Changed at rest only."));
  m_rate_label->setText(tr("Turn rate"));
  m_rate->setDescription(tr("How fast A, D, R and F turn the tip in pointing"));
  m_save->setText(tr("Save steered path…"));
  m_save->setToolTip(tr("The leader steered so far as a path file (base frame), which a path section or the Trajectory panel traces again"));
  m_repeat->setText(tr("Repeat as a path"));
  m_repeat->setToolTip(tr("Trace the steered path again as a planned path in the Trajectory panel (check, move to start, start; Reverse out retraces it)"));
  m_begin->setText(tr("Begin steering"));
  m_begin->setToolTip(tr("Steer live from the arm's present shape: the body follows the tip's path (the leader)"));
  m_end->setText(tr("End"));
  m_end->setToolTip(tr("Release the feed, end steering once it is at rest; the arm holds its shape"));
  m_keyboard->setText(tr("Steer with the keyboard"));
  m_speed_label->setText(tr("Feed speed"));
  m_speed->setDescription(tr("How fast W and S feed the arm in and back"));
  m_curv_label->setText(tr("Curvature"));
  m_curv->setDescription(tr("How sharply A, D, R and F turn the tip, per metre of feed"));
  m_feed_bar_label->setText(tr("Feed in its stroke"));
  m_cable_bar_label->setText(tr("Cable travel (nearest its limit)"));
  using K = SteeringKeys;
  m_help->setText(tr("Hold %1 (dead-man) and: %2/↑ feed in, %3/↓ feed back, %4/← turn left, %5/→ turn right, "
                     "%6 turn up, %7 turn down, %8 and %9 speed ±10 %. Letting the dead-man go brakes the feed to a stop. "
                     "Esc is E-STOP.")
                      .arg(m_keys->keyText(K::kActDeadMan), m_keys->keyText(K::kActIn), m_keys->keyText(K::kActBack),
                           m_keys->keyText(K::kActLeft), m_keys->keyText(K::kActRight), m_keys->keyText(K::kActUp),
                           m_keys->keyText(K::kActDown), m_keys->keyText(K::kActFaster), m_keys->keyText(K::kActSlower)) +
                  "\n" +
                  tr("Gamepad: hold RB (dead-man); right trigger feeds in, left trigger back; the left stick turns the "
                     "tip; D-pad up and down: speed ±10 %. A gamepad that disconnects releases the feed.") +
                  "\n" +
                  tr("Tip pointing: the turn keys (the stick) turn the tip at the turn rate. Cartesian jog: the feed keys "
                     "(the triggers) move the tip along x, left and right along y, up and down along z (the stick) at the "
                     "jog speed."));
  m_keys_button->setText(tr("Keys…"));
  m_keys_button->setToolTip(tr("Change the steering keys (kept in the settings)"));
  updateStatus();
}

void SteeringPanel::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

}  // namespace cdhm::widgets
