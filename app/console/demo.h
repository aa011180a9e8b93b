#pragma once
// The simulated-arm demo (--demo): the paper's experiments one after another, each with a caption
// saying what it shows, until the console is closed or stop(). Each stage lasts its seconds of the
// control loop's time (the snapshots'), so a busy GUI thread neither cuts a stage short nor lets
// the next one start before the arm had its time. Each experiment is a target sequence that the
// control thread runs; a stop of the arm (Hold, a fault, E-STOP) or of the sequence ends the demo,
// and what the demo asked before a stop is refused after it (Command::expect_stops).

#include <QObject>

#include "core/session/session.h"

namespace cdhm::console {

class MainWindow;

class Demo : public QObject {
  Q_OBJECT
 public:
  Demo(session::Session& session, MainWindow& window, QObject* parent = nullptr);
  void start();
  /// Stops after the present stage's commands (the caption goes; the arm is left as it is).
  void stop();
  /// Why the demo stopped by itself (the arm stopped, its sequence was stopped); empty otherwise.
  QString stopReason() const { return m_stop_reason; }

 signals:
  void message(const QString& text);

 public:
  bool running() const { return m_running; }
  /// The stage shown (0-based), -1 before start().
  int stage() const { return m_stage; }
  static int stageCount();

 private:
  void next();
  void onSnapshot(const runtime::ArmSnapshot& s);
  session::Session& m_session;
  MainWindow& m_window;
  bool m_running = false;
  int m_stage = -1;
  double m_stage_start_s = -1;  // loop time of the stage's first snapshot, -1 until it arrives
  std::uint64_t m_stops = 0;     // the arm's stop count when the demo started
  std::uint32_t m_sequence_ends = 0;  // the sequence ends seen when the stage's sequence was asked
  bool m_stage_has_sequence = false;
  QString m_stop_reason;
};

}  // namespace cdhm::console
