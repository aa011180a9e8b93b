#include "widgets/camera_feed.h"

#include <QCamera>
#include <QCameraDevice>
#include <QFileInfo>
#include <QMediaCaptureSession>
#include <QMediaDevices>
#include <QMediaPlayer>
#include <QUrl>
#include <QVideoFrame>
#include <QVideoSink>

namespace cdhm::widgets {

CameraFeed::CameraFeed(QObject* parent) : QObject(parent) {
  m_sink = new QVideoSink(this);
  connect(m_sink, &QVideoSink::videoFrameChanged, this, &CameraFeed::onFrame);
}

CameraFeed::~CameraFeed() {
  if (m_player) m_player->stop();
  if (m_camera) m_camera->stop();
}

std::unique_ptr<CameraFeed> CameraFeed::open(const QString& source, QString& error, QObject* parent) {
  std::unique_ptr<CameraFeed> feed(new CameraFeed(parent));
  const bool is_url = source.contains("://");
  if (QFileInfo(source).isFile() || is_url) {
    feed->m_player = new QMediaPlayer(feed.get());
    feed->m_player->setVideoSink(feed->m_sink);
    feed->m_player->setLoops(QMediaPlayer::Infinite);
    feed->m_player->setSource(is_url ? QUrl(source) : QUrl::fromLocalFile(QFileInfo(source).absoluteFilePath()));
    feed->m_description = tr("file %1").arg(is_url ? source : QFileInfo(source).fileName());
    connect(feed->m_player, &QMediaPlayer::errorOccurred, feed.get(),
            [f = feed.get(), source](QMediaPlayer::Error, const QString& text) { emit f->failed(tr("camera %1: %2").arg(source, text)); });
    feed->m_player->play();
    return feed;
  }
  const QList<QCameraDevice> inputs = QMediaDevices::videoInputs();
  QCameraDevice chosen;
  if (source == "default") chosen = QMediaDevices::defaultVideoInput();
  for (const QCameraDevice& d : inputs)
    if (chosen.isNull() && (QString::fromUtf8(d.id()) == source || d.description() == source)) chosen = d;
  if (chosen.isNull()) {
    QStringList found;
    for (const QCameraDevice& d : inputs) found << QString("%1 (%2)").arg(d.description(), QString::fromUtf8(d.id()));
    error = tr("--camera: \"%1\" is neither a file nor a camera here (cameras found: %2)")
                .arg(source, found.isEmpty() ? tr("none") : found.join(", "));
    return nullptr;
  }
  feed->m_camera = new QCamera(chosen, feed.get());
  feed->m_session = new QMediaCaptureSession(feed.get());
  feed->m_session->setCamera(feed->m_camera);
  feed->m_session->setVideoSink(feed->m_sink);
  feed->m_description = tr("camera %1 (%2)").arg(chosen.description(), QString::fromUtf8(chosen.id()));
  connect(feed->m_camera, &QCamera::errorOccurred, feed.get(),
          [f = feed.get(), source](QCamera::Error, const QString& text) { emit f->failed(tr("camera %1: %2").arg(source, text)); });
  feed->m_camera->start();
  return feed;
}

void CameraFeed::onFrame(const QVideoFrame& video) {
  // Converting a frame costs the GUI thread a copy of the image: at most 15 a second.
  if (!video.isValid() || (m_since_frame.isValid() && m_since_frame.elapsed() < kMinIntervalMs)) return;
  m_since_frame.start();
  const QImage image = video.toImage();
  if (image.isNull()) return;
  ++m_frames;
  emit frame(image);
}

}  // namespace cdhm::widgets
