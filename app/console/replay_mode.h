#pragma once
// The console's replay (File → Open recording…): a record::ReplaySource feeds the panels that show
// the arm (3D view, cable gauges, charts) instead of the live session, under the ReplayBar's
// control (scrub, play/pause, speed), until Back to live arm reconnects them to the session. The
// panels that command the arm (operation, targets, controller, trajectory) stay on the live arm
// throughout, so E-STOP and the rest keep working. MainWindow only composes this.

#include <QObject>
#include <QPointer>
#include <QString>

#include "core/record/replay_source.h"
#include "core/session/session.h"

class QWidget;

namespace cdhm::widgets {
class ArmViewWidget;
class CableGaugeWidget;
class LiveChartWidget;
class ReplayBar;
class TipCameraWidget;
}  // namespace cdhm::widgets

namespace cdhm::console {

class ReplayMode : public QObject {
  Q_OBJECT
 public:
  /// For `session`'s arm; the bar is created hidden (parent it into a layout).
  explicit ReplayMode(session::Session& session, QObject* parent = nullptr);
  ~ReplayMode() override;

  /// The panels the replay feeds while active (`view` may be null: no OpenGL). They must already
  /// be connected to the session's snapshotUpdated as MainWindow connects them.
  void setPanels(widgets::ArmViewWidget* view, widgets::CableGaugeWidget* gauges,
                 widgets::LiveChartWidget* chart);
  /// The tip camera's dock: a recording with camera snapshots shows them in it while replaying.
  void setCamera(widgets::TipCameraWidget* camera);
  widgets::ReplayBar* bar() const;
  record::ReplaySource& source() { return m_source; }
  bool active() const { return m_active; }
  /// The replayed recording's directory name (empty while not replaying).
  QString recordingName() const { return m_active ? m_name : QString(); }

  /// Opens the recording in `dir` (a directory, or an MCAP file) and shows it in the panels (its first cycle, paused). False
  /// with `error` (file, line, reason) when it cannot; the console stays as it was.
  bool open(const QString& dir, QString& error);
  /// Asks for a recording directory (or with `mcap` an MCAP file: docs/mcap.md) under `parent`,
  /// opens it, reports a failure in a message box.
  void chooseAndOpen(QWidget* parent, bool mcap = false);
  /// The panels back on the live arm.
  void backToLive();

 signals:
  /// A line for the event log.
  void message(const QString& text);
  void activeChanged(bool active);

 private:
  void route(bool replay);
  session::Session& m_session;
  record::ReplaySource m_source;
  QPointer<widgets::ReplayBar> m_bar;  // owned by the layout it is put in (deleted with us otherwise)
  QPointer<widgets::ArmViewWidget> m_view;
  QPointer<widgets::CableGaugeWidget> m_gauges;
  QPointer<widgets::LiveChartWidget> m_chart;
  QPointer<widgets::TipCameraWidget> m_camera;
  bool m_camera_replayed = false;  // the camera follows the recording (it has snapshots)
  bool m_active = false;
  QString m_name;
};

}  // namespace cdhm::console
