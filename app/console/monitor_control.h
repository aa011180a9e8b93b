#pragma once
// The console's live monitor (core/monitor, docs/monitor.md): started from the command line
// (--monitor) or from File → Live monitor… (port, every interface or loopback, token file, TLS
// files, remembered in the settings under monitor/); fed the session's snapshots and events; who
// watches in the status bar, what it refuses in the event log.

#include <QAction>
#include <QLabel>
#include <QObject>
#include <memory>

#include "core/monitor/monitor.h"
#include "core/session/session.h"
#include "main_window.h"

namespace cdhm::console {

class MonitorControl : public QObject {
  Q_OBJECT
 public:
  MonitorControl(session::Session& session, MainWindow& window);
  ~MonitorControl() override;

  /// Starts serving with `options` (a running monitor is stopped first); false with `error`.
  bool start(const monitor::MonitorOptions& options, QString& error);
  void stop();
  monitor::Monitor* monitor() const { return m_monitor.get(); }
  /// File → Live monitor…: the dialog, then start or stop.
  void configure();
  /// The settings' monitor, if monitor/enabled: started at launch (false with `error` on failure).
  bool startFromSettings(QString& error);

 protected:
  /// The window's language changed (View → Language): the action and the status text again.
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void retranslate();
  void showWatchers();
  session::Session& m_session;
  MainWindow& m_window;
  std::unique_ptr<monitor::Monitor> m_monitor;
  QAction* m_action = nullptr;
  QLabel* m_label = nullptr;
};

}  // namespace cdhm::console
