#pragma once
// The tip camera dock (docs/tip-camera.md): what the camera at the end effector sees — on the
// simulated arm the environment rendered from the camera's pose (TipCameraRenderer), on a real
// arm a camera through Qt Multimedia (CameraFeed) — kept upright when asked (the tip's roll from
// the kinematics undone), with an overlay of feed, clearance, heading and roll. While recording,
// a snapshot at most once a second (only when the image changed) goes into the recording's camera/
// directory, listed in camera.csv.

#include <QElapsedTimer>
#include <QFile>
#include <QImage>
#include <QTextStream>
#include <QThreadPool>
#include <functional>
#include <QTimer>
#include <QWidget>
#include <memory>

#include "core/model/tip_camera.h"
#include "core/runtime/arm_snapshot.h"
#include "widgets/arm_scene.h"

class QCheckBox;
class QPainter;
class QLabel;

namespace cdhm::widgets {

class CameraFeed;
class TipCameraRenderer;

class TipCameraWidget : public QWidget {
  Q_OBJECT
 public:
  explicit TipCameraWidget(const model::ArmModel& model, QWidget* parent = nullptr);
  ~TipCameraWidget() override;

  /// A real camera's frames from now on (the simulated render stops); null: back to simulated.
  void setFeed(std::unique_ptr<CameraFeed> feed);
  const CameraFeed* feed() const { return m_feed.get(); }
  void setEnvironment(std::shared_ptr<const env::Environment> environment);
  /// The path ahead drawn in the simulated camera's image (the Trajectory panel's, a steered leader).
  void setPathOverlay(const ArmScene::PathOverlay& overlay);
  void setUpright(bool on);
  bool upright() const { return m_upright; }

  /// The camera's image as shown, upright when asked, without the overlay; null before the first.
  const QImage& cameraImage() const { return m_image; }
  /// Paints the overlay (the centre cross, the figures, why there is no image) over `area`.
  void paintOverlay(QPainter& painter, const QRect& area, const QFont& font) const;
  /// The overlay's lines ("Feed 541 mm", "Clearance …", "Heading …", "Roll …").
  QStringList overlayLines() const;
  /// Why there is no simulated image (no OpenGL here), or empty.
  const QString& unavailableReason() const { return m_unavailable; }
  /// Images rendered by the simulated camera (a camera holding still renders none).
  std::uint64_t framesRendered() const { return m_rendered; }
  /// The last view (tests).
  const model::CameraView& view() const { return m_view; }

  /// Snapshots into `dir`/camera (created) and `dir`/camera.csv while set; empty: stop. False with
  /// `error` when the directory or the list cannot be written.
  bool startSnapshots(const QString& dir, QString& error);
  void stopSnapshots();
  int snapshotsWritten() const { return m_snapshots; }
  /// Called with each snapshot's control time and JPEG bytes as it is written (on the writer's
  /// thread): the MCAP recording's /arm/camera (Recorder::image).
  void setSnapshotSink(std::function<void(double t_s, const QByteArray& jpeg)> sink) { m_sink = std::move(sink); }

  /// Replay: the snapshots a recording has (`dir`/camera.csv) are shown from now on, the one taken
  /// last at or before each snapshot's time, instead of the live image; false (and nothing
  /// changed) when it has none. clearRecorded() goes back to the live camera.
  bool showRecorded(const QString& dir);
  void clearRecorded();
  bool showingRecorded() const { return !m_recorded.empty(); }

 public slots:
  void showSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);
  /// A frame of the real camera (CameraFeed, or a test): turned upright by the tip's roll.
  void showFrame(const QImage& frame);

 signals:
  void message(const QString& text);

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  void render();
  void takeSnapshot();
  const model::ArmModel& m_arm;
  model::ArmPose m_pose;
  Eigen::VectorXd m_shown_angles;  // the angles and feed of the view rendered last
  double m_shown_feed = 0;
  std::vector<Eigen::Vector3d> m_path;  // the path drawn
  model::CameraView m_view;
  runtime::ArmSnapshot::ClearanceState m_clearance;
  std::shared_ptr<const env::Environment> m_env;
  double m_feed_m = 0, m_t_s = 0;
  bool m_upright = true, m_have_pose = false, m_dirty = true, m_image_is_frame = false;
  std::unique_ptr<TipCameraRenderer> m_renderer;
  std::unique_ptr<CameraFeed> m_feed;
  QString m_unavailable;
  QImage m_image;
  std::uint64_t m_rendered = 0, m_image_serial = 0, m_saved_serial = 0;
  QWidget* m_screen = nullptr;
  QCheckBox* m_upright_box = nullptr;
  QLabel* m_source = nullptr;
  QTimer* m_render_timer = nullptr;
  QTimer* m_overlay_timer = nullptr;
  mutable QStringList m_painted_lines;  // the overlay as last painted
  QElapsedTimer m_since_render;
  // Snapshots.
  QString m_snapshot_dir;
  QFile m_csv;
  QTextStream m_csv_out;
  QTimer* m_snapshot_timer = nullptr;
  int m_snapshots = 0;
  QThreadPool m_writer;  // writes the JPEGs off the GUI thread
  std::function<void(double, const QByteArray&)> m_sink;
  // Replay: the recording's snapshots (time, file), and the one shown.
  struct Recorded {
    double t_s;
    QString file;
  };
  std::vector<Recorded> m_recorded;
  int m_recorded_shown = -1;
  void showRecordedAt(double t_s);
};

}  // namespace cdhm::widgets
