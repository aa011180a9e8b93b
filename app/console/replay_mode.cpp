#include "replay_mode.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMessageBox>
#include <QSettings>

#include "widgets/arm_view_widget.h"
#include "widgets/tip_camera_widget.h"
#include "widgets/cable_gauge_widget.h"
#include "widgets/live_chart_widget.h"
#include "widgets/replay_bar.h"

namespace cdhm::console {

ReplayMode::ReplayMode(session::Session& session, QObject* parent)
    : QObject(parent),
      m_session(session),
      m_source(session.model()),
      m_bar(new widgets::ReplayBar) {
  m_bar->hide();
  m_bar->setSpeeds(record::ReplaySource::speeds(), m_source.speed());
  // The bar asks, the source plays; the bar shows where the source is.
  connect(m_bar, &widgets::ReplayBar::seekRequested, &m_source, &record::ReplaySource::seek);
  connect(m_bar, &widgets::ReplayBar::playRequested, &m_source, &record::ReplaySource::setPlaying);
  connect(m_bar, &widgets::ReplayBar::speedRequested, &m_source, &record::ReplaySource::setSpeed);
  connect(m_bar, &widgets::ReplayBar::liveRequested, this, &ReplayMode::backToLive);
  connect(&m_source, &record::ReplaySource::positionChanged, m_bar,
          [this](double t) { m_bar->setPosition(t, m_source.snapshot().state); });
  connect(&m_source, &record::ReplaySource::playingChanged, m_bar,
          &widgets::ReplayBar::setPlaying);
}

ReplayMode::~ReplayMode() {
  if (m_bar && !m_bar->parent()) delete m_bar.data();
}

widgets::ReplayBar* ReplayMode::bar() const { return m_bar.data(); }

void ReplayMode::setPanels(widgets::ArmViewWidget* view, widgets::CableGaugeWidget* gauges,
                           widgets::LiveChartWidget* chart) {
  m_view = view;
  m_gauges = gauges;
  m_chart = chart;
}

void ReplayMode::setCamera(widgets::TipCameraWidget* camera) { m_camera = camera; }

void ReplayMode::route(bool replay) {
  using record::ReplaySource;
  using session::Session;
  // The panels that show the arm take their snapshots from one source at a time.
  if (replay) {
    if (m_gauges) {
      disconnect(&m_session, &Session::snapshotUpdated, m_gauges,
                 &widgets::CableGaugeWidget::showSnapshot);
      connect(&m_source, &ReplaySource::snapshotUpdated, m_gauges,
              &widgets::CableGaugeWidget::showSnapshot);
    }
    if (m_view) {
      disconnect(&m_session, &Session::snapshotUpdated, m_view,
                 &widgets::ArmViewWidget::showSnapshot);
      connect(&m_source, &ReplaySource::snapshotUpdated, m_view,
              &widgets::ArmViewWidget::showSnapshot);
    }
    if (m_chart) {
      disconnect(&m_session, &Session::snapshotUpdated, m_chart,
                 &widgets::LiveChartWidget::addSnapshot);
      m_chart->clear();
      m_chart->setRecordingTime(true);
      connect(&m_source, &ReplaySource::restarted, m_chart, &widgets::LiveChartWidget::clear);
      connect(&m_source, &ReplaySource::sampled, m_chart, &widgets::LiveChartWidget::addSnapshot);
    }
    return;
  }
  for (QObject* panel :
       {static_cast<QObject*>(m_gauges.data()), static_cast<QObject*>(m_view.data()),
        static_cast<QObject*>(m_chart.data())})
    if (panel) m_source.disconnect(panel);
  if (m_gauges)
    connect(&m_session, &Session::snapshotUpdated, m_gauges,
            &widgets::CableGaugeWidget::showSnapshot);
  if (m_view)
    connect(&m_session, &Session::snapshotUpdated, m_view, &widgets::ArmViewWidget::showSnapshot);
  if (m_chart) {
    m_chart->clear();
    m_chart->setRecordingTime(false);
    connect(&m_session, &Session::snapshotUpdated, m_chart, &widgets::LiveChartWidget::addSnapshot);
  }
}

bool ReplayMode::open(const QString& dir, QString& error) {
  // A recording that does not load leaves the console as it was (the source keeps what it had).
  std::string why;
  if (!m_source.open(dir, why)) {
    error = tr("Cannot open the recording %1: %2").arg(dir, QString::fromStdString(why));
    return false;
  }
  if (!m_active) route(true);
  m_active = true;
  // The tip camera follows the recording when it has snapshots (camera.csv), else stays live.
  if (m_camera) {
    if (m_camera_replayed) {
      m_source.disconnect(m_camera);
      m_camera->clearRecorded();
      connect(&m_session, &session::Session::snapshotUpdated, m_camera, &widgets::TipCameraWidget::showSnapshot);
    }
    m_camera_replayed = m_camera->showRecorded(QFileInfo(dir).isDir() ? dir : QFileInfo(dir).absolutePath());
    if (m_camera_replayed) {
      disconnect(&m_session, &session::Session::snapshotUpdated, m_camera, &widgets::TipCameraWidget::showSnapshot);
      connect(&m_source, &record::ReplaySource::snapshotUpdated, m_camera, &widgets::TipCameraWidget::showSnapshot);
    }
  }
  m_name = QFileInfo(QDir::cleanPath(dir)).fileName();
  m_bar->setRecording(m_name, m_source.duration());
  m_bar->setPlaying(false);
  m_source.seek(0.0);  // the first cycle, now to the panels
  m_bar->show();
  emit message(
      tr("Replaying the recording %1 (%2 cycles, %3 s); Back to live arm returns to the arm")
          .arg(dir)
          .arg(m_source.recording().rows.size())
          .arg(m_source.duration(), 0, 'f', 1));
  emit activeChanged(true);
  return true;
}

void ReplayMode::chooseAndOpen(QWidget* parent, bool mcap) {
  QSettings settings;
  const QString start =
      settings.value("recording/directory", QDir::homePath() + "/cdhm-recordings").toString();
  const QString dir = mcap ? QFileDialog::getOpenFileName(parent, tr("Open MCAP recording"), start, tr("MCAP recordings (*.mcap)"))
                           : QFileDialog::getExistingDirectory(parent, tr("Open recording"), start);
  if (dir.isEmpty()) return;
  QString error;
  if (!open(dir, error)) {
    emit message(error);
    QMessageBox::warning(parent, tr("Open recording"), error);
  }
}

void ReplayMode::backToLive() {
  if (!m_active) return;
  m_source.pause();
  route(false);
  if (m_camera && m_camera_replayed) {
    m_source.disconnect(m_camera);
    m_camera->clearRecorded();
    connect(&m_session, &session::Session::snapshotUpdated, m_camera, &widgets::TipCameraWidget::showSnapshot);
    m_camera_replayed = false;
  }
  m_source.close();
  m_active = false;
  m_bar->hide();
  emit message(tr("Back to the live arm"));
  emit activeChanged(false);
}

}  // namespace cdhm::console
