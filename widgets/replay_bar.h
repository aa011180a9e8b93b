#pragma once
// The replay controls under the 3D view (File → Open recording…): which recording, play/pause, a
// scrub slider over its length, the speed (0.25×–4×), the time and recorded state shown, and the
// way back to the live arm. Shows what it is told and asks by signals (the console's ReplayMode
// wires it to a record::ReplaySource).

#include <QWidget>

#include "core/runtime/control_cycle.h"

class QComboBox;
class QLabel;
class QPushButton;
class QSlider;

namespace cdhm::widgets {

class ReplayBar : public QWidget {
  Q_OBJECT
 public:
  explicit ReplayBar(QWidget* parent = nullptr);

  /// A recording of `duration_s` seconds named `name` is shown (the slider spans it).
  void setRecording(const QString& name, double duration_s);
  /// The time shown (s from the recording's start) and the state recorded then.
  void setPosition(double t_s, runtime::State state);
  void setPlaying(bool playing);
  /// The speeds offered (factors), and the one selected.
  void setSpeeds(const std::vector<double>& speeds, double selected);

  QSlider* slider() const { return m_slider; }
  QPushButton* playButton() const { return m_play; }
  QComboBox* speedBox() const { return m_speed; }
  QPushButton* liveButton() const { return m_live; }
  /// What the time label says, e.g. "12.34 s / 60.00 s — Running".
  QString timeText() const;

 signals:
  void seekRequested(double t_s);
  void playRequested(bool play);
  void speedRequested(double factor);
  void liveRequested();

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  static constexpr int kSliderStepsPerS = 100;  // slider units: 10 ms
  QString m_name;
  double m_duration_s = 0, m_t_s = 0;
  runtime::State m_state = runtime::State::kDisconnected;
  bool m_playing = false, m_moving = false;
  QLabel *m_title, *m_time;
  QPushButton *m_play, *m_live;
  QSlider* m_slider;
  QComboBox* m_speed;
};

}  // namespace cdhm::widgets
