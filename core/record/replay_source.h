#pragma once
// A recording played back for the panels (the console's File → Open recording…): the recorded
// cycles as ArmSnapshots, by the same signals a Session's panels take, with seeking, play/pause and
// a speed of 0.25× to 4×. QtCore only; the GUI thread drives it (a timer paces the playback).

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <vector>

#include "core/model/arm_model.h"
#include "core/runtime/arm_snapshot.h"
#include "core/record/recording.h"

namespace cdhm::record {

class ReplaySource : public QObject {
  Q_OBJECT
 public:
  /// For recordings of `arm` (the console's: its panels are built for it). Keeps a reference.
  explicit ReplaySource(const model::ArmModel& arm, QObject* parent = nullptr);

  /// Loads the recording in `dir` and shows its first cycle (seek(0)), paused. False with `error`
  /// (the file, the line and the reason) when it cannot be read or was made with another arm; the
  /// recording open before, if any, stays.
  bool open(const QString& dir, std::string& error);
  /// Forgets the recording (pauses first).
  void close();
  bool isOpen() const { return !m_rec.rows.empty(); }
  const Recording& recording() const { return m_rec; }

  /// Length of the recording (s): from its first cycle to its last.
  double duration() const;
  /// Time of the cycle shown, from the first cycle (s).
  double position() const;
  /// Index of the cycle shown in recording().rows.
  std::size_t row() const { return m_row; }
  bool playing() const { return m_timer.isActive(); }
  double speed() const { return m_speed; }
  /// The speeds offered: 0.25, 0.5, 1, 2, 4.
  static const std::vector<double>& speeds();
  /// The snapshot of the cycle shown.
  const runtime::ArmSnapshot& snapshot() const { return m_snapshot; }

  /// At most this many history samples go to sampled() after a seek (the chart's 120 s window).
  static constexpr std::size_t kMaxHistorySamples = 2400;
  static constexpr double kHistoryS = 120.0;

 public slots:
  /// Shows the last cycle at or before `t_s` from the first cycle (clamped to the recording):
  /// restarted(), the history before it through sampled(), then snapshotUpdated().
  void seek(double t_s);
  /// Plays from the cycle shown at speed() (from the start again when at the end).
  void play();
  void pause();
  void setPlaying(bool playing) { playing ? play() : pause(); }
  /// Speed factor, clamped to [0.25, 4].
  void setSpeed(double factor);

 signals:
  /// The cycle shown now (after a seek; each tick while playing): the 3D view, the gauges.
  void snapshotUpdated(const cdhm::runtime::ArmSnapshot& snapshot);
  /// Every cycle passed, in time order (decimated after a seek): panels with a history (charts).
  void sampled(const cdhm::runtime::ArmSnapshot& snapshot);
  /// A seek: panels with a history clear it (sampled() refills it).
  void restarted();
  void positionChanged(double t_s);
  void playingChanged(bool playing);

 private:
  void tick();
  void show(std::size_t row);
  const model::ArmModel& m_arm;
  Recording m_rec;
  runtime::ArmSnapshot m_snapshot, m_scratch;
  std::size_t m_row = 0;
  double m_speed = 1.0;
  QTimer m_timer;
  QElapsedTimer m_clock;
  double m_play_from_s = 0;  // recording time (from the first cycle) when play() began
};

}  // namespace cdhm::record
