#include "widgets/replay_bar.h"

#include <QComboBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <cmath>

namespace cdhm::widgets {

ReplayBar::ReplayBar(QWidget* parent) : QWidget(parent) {
  setObjectName("replayBar");
  m_title = new QLabel(this);
  m_title->setObjectName("replayTitle");
  m_play = new QPushButton(this);
  m_play->setObjectName("replayPlay");
  m_slider = new QSlider(Qt::Horizontal, this);
  m_slider->setObjectName("replaySlider");
  m_slider->setRange(0, 0);
  m_speed = new QComboBox(this);
  m_speed->setObjectName("replaySpeed");
  m_time = new QLabel(this);
  m_time->setObjectName("replayTime");
  m_time->setMinimumWidth(220);
  m_live = new QPushButton(this);
  m_live->setObjectName("replayLive");
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(6, 2, 6, 2);
  layout->addWidget(m_title);
  layout->addWidget(m_play);
  layout->addWidget(m_slider, 1);
  layout->addWidget(m_time);
  layout->addWidget(m_speed);
  layout->addWidget(m_live);
  setStyleSheet(
      "QWidget#replayBar { background: #2b2340; } QWidget#replayBar QLabel { color: #ece6ff; }");
  setAttribute(Qt::WA_StyledBackground);
  // Dragging the slider scrubs; a click on its groove jumps there too.
  connect(m_slider, &QSlider::valueChanged, this, [this](int v) {
    if (!m_moving) emit seekRequested(double(v) / kSliderStepsPerS);
  });
  connect(m_play, &QPushButton::clicked, this, [this] { emit playRequested(!m_playing); });
  connect(m_speed, &QComboBox::currentIndexChanged, this, [this](int k) {
    if (k >= 0) emit speedRequested(m_speed->itemData(k).toDouble());
  });
  connect(m_live, &QPushButton::clicked, this, &ReplayBar::liveRequested);
  retranslate();
}

void ReplayBar::setRecording(const QString& name, double duration_s) {
  m_name = name;
  m_duration_s = duration_s;
  m_moving = true;
  m_slider->setRange(0, static_cast<int>(std::lround(duration_s * kSliderStepsPerS)));
  m_moving = false;
  retranslate();
}

void ReplayBar::setPosition(double t_s, runtime::State state) {
  m_t_s = t_s;
  m_state = state;
  // Follows the playback without asking for a seek (only the operator's moves do).
  if (!m_slider->isSliderDown()) {
    m_moving = true;
    m_slider->setValue(static_cast<int>(std::lround(t_s * kSliderStepsPerS)));
    m_moving = false;
  }
  m_time->setText(timeText());
}

void ReplayBar::setPlaying(bool playing) {
  m_playing = playing;
  retranslate();
}

void ReplayBar::setSpeeds(const std::vector<double>& speeds, double selected) {
  const QSignalBlocker quiet(m_speed);
  m_speed->clear();
  for (double s : speeds) {
    m_speed->addItem(tr("%1×").arg(s), s);
    if (s == selected) m_speed->setCurrentIndex(m_speed->count() - 1);
  }
}

QString ReplayBar::timeText() const {
  return tr("%1 s / %2 s — %3")
      .arg(m_t_s, 0, 'f', 2)
      .arg(m_duration_s, 0, 'f', 2)
      .arg(QString::fromUtf8(runtime::stateName(m_state)));
}

void ReplayBar::retranslate() {
  m_title->setText(tr("Replay: %1").arg(m_name));
  m_title->setToolTip(
      tr("The 3D view, the cable gauges and the charts show the recording; the other panels still "
         "act on the live arm."));
  m_play->setText(m_playing ? tr("Pause") : tr("Play"));
  m_slider->setToolTip(tr("Drag to scrub through the recording"));
  m_speed->setToolTip(tr("Playback speed"));
  for (int k = 0; k < m_speed->count(); ++k)
    m_speed->setItemText(k, tr("%1×").arg(m_speed->itemData(k).toDouble()));
  m_live->setText(tr("Back to live arm"));
  m_time->setText(timeText());
}

void ReplayBar::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

}  // namespace cdhm::widgets
