#pragma once
// A real tip camera's frames through Qt Multimedia: a capture device (QCamera, e.g. a USB or
// borescope camera on /dev/video0) or a file or stream (QMediaPlayer: a recorded inspection, an
// RTSP camera, the test video), into a QVideoSink. Frames are converted for painting at most 15 a
// second, on the GUI thread. The console's `--camera SOURCE` (docs/tip-camera.md).

#include <QElapsedTimer>
#include <QImage>
#include <QObject>
#include <QString>
#include <memory>

class QCamera;
class QMediaCaptureSession;
class QMediaPlayer;
class QVideoFrame;
class QVideoSink;

namespace cdhm::widgets {

class CameraFeed : public QObject {
  Q_OBJECT
 public:
  /// `source`: a file path or a URL (file:, rtsp:, http:, …) is played, looping; otherwise a video
  /// input whose id (e.g. /dev/video0) or description is `source`, or "default" for the system's
  /// default one. Null with `error` (naming the source and the cameras found) when nothing matches.
  static std::unique_ptr<CameraFeed> open(const QString& source, QString& error, QObject* parent = nullptr);
  ~CameraFeed() override;

  /// "file pipe.mkv", "camera USB2.0 Camera (/dev/video0)".
  const QString& description() const { return m_description; }
  bool isFile() const { return m_player != nullptr; }
  /// Frames converted so far.
  std::uint64_t framesShown() const { return m_frames; }

 signals:
  void frame(const QImage& image);
  /// The source stopped with an error (a missing codec, a lost camera): the text says which.
  void failed(const QString& error);

 private:
  explicit CameraFeed(QObject* parent);
  void onFrame(const QVideoFrame& video);
  QString m_description;
  QVideoSink* m_sink = nullptr;
  QMediaPlayer* m_player = nullptr;
  QCamera* m_camera = nullptr;
  QMediaCaptureSession* m_session = nullptr;
  QElapsedTimer m_since_frame;
  static constexpr qint64 kMinIntervalMs = 66;  // 15 frames a second
  std::uint64_t m_frames = 0;
};

}  // namespace cdhm::widgets
