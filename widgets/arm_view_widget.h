#pragma once
// The 3D arm view: uploads and draws what ArmScene builds (GL 3.3 core). Orbit with the left
// button, pan with the right or middle, zoom with the wheel; preset views; click a joint to select
// it. Where OpenGL cannot work (offscreen or minimal platforms, no context) use
// ArmViewWidget::create(), which returns a placeholder that says why.
//
// It draws into a QOpenGLWindow of its own, embedded with QWidget::createWindowContainer, not a
// QOpenGLWidget: a QOpenGLWidget makes Qt compose the whole top-level window through OpenGL at
// every repaint of any widget in it (a status label, a chart), which with software GL (Mesa
// llvmpipe) cost 1.5 cores at 1920×1080 holding still (docs/performance.md). In a window of its
// own, GL renders only the view, and only when it changed.

#include <QMatrix4x4>
#include <QOpenGLBuffer>
#include <QOpenGLFunctions_3_3_Core>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <QOpenGLWindow>
#include <QPoint>
#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>
#include <memory>

class QLabel;

#include "core/runtime/arm_snapshot.h"
#include "widgets/arm_scene.h"

namespace cdhm::widgets {

class ArmViewWidget;

/// The view's GL 3.3 core format (with a depth buffer) as every surface's default: called before
/// the QApplication exists (platform-notes.md), by the console and the widget tests.
void setDefaultGlFormat();

/// The view's GL surface: hands initialisation, painting and input to its ArmViewWidget.
class ArmGlWindow : public QOpenGLWindow {
  Q_OBJECT
 public:
  explicit ArmGlWindow(ArmViewWidget& owner) : m_owner(owner) {}

 protected:
  void initializeGL() override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  ArmViewWidget& m_owner;
};

class ArmViewWidget : public QWidget, protected QOpenGLFunctions_3_3_Core {
  Q_OBJECT
 public:
  enum class Preset { kIso, kTop, kSide };
  /// Frames the whole arm (base to tip, with the path when one is shown) in the view as it is now.
  void fit();
  /// While on, the camera's target moves with the feed (the arm stays framed as it goes in).
  void setFollowFeed(bool on);
  bool followFeed() const { return m_follow_feed; }
  /// The camera buttons (Fit, Isometric, Top, Side, Follow feed) above the view.
  QWidget* cameraBar() const { return m_camera_bar; }
  explicit ArmViewWidget(const model::ArmModel& model, QWidget* parent = nullptr);
  ~ArmViewWidget() override;

  /// Why OpenGL cannot be used here, or an empty string when it can (checked without a widget).
  static QString unavailableReason();
  /// The OpenGL the view draws with, "renderer, version" (empty before its first frame).
  QString glInfo() const { return m_gl_info; }
  /// The GL view, or a placeholder label naming the reason when GL is unavailable.
  static QWidget* create(const model::ArmModel& model, QWidget* parent, ArmViewWidget** view_out);

  void setPreset(Preset preset);
  /// The last frame rendered (tests, screenshots).
  QImage grabFramebuffer();
  /// The area the GL window covers, in this widget's coordinates (QWidget::grab leaves it blank:
  /// a screenshot paints grabFramebuffer() there).
  QRect glArea() const;
  /// How many frames have been rendered (a view that holds still renders none).
  std::uint64_t framesRendered() const { return m_frames; }
  void setSafeBand(double band_m);
  /// The environment to draw (and frame with the arm); null: none.
  void setEnvironment(std::shared_ptr<const env::Environment> environment);
  /// "clearance 38.1 mm: link 12 – elbow" above the view (empty without an environment).
  QString clearanceText() const;
  /// "Clearance 38.1 mm: link 12 to elbow (held by the virtual fixture)", translated; empty
  /// without a valid clearance (the view's label and the tip camera's overlay).
  static QString clearanceCaption(const cdhm::runtime::ArmSnapshot::ClearanceState& clearance, const env::Environment* environment,
                                  int joints);
  int selectedJoint() const { return m_selected; }

 public slots:
  void showSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);
  void selectJoint(int joint);
  /// The path, its markers and the planned shapes to draw with the arm (TrajectoryPanel).
  void setPathOverlay(const cdhm::widgets::ArmScene::PathOverlay& overlay);
  const ArmScene& scene() const { return m_scene; }

 signals:
  void jointSelected(int joint);

 private:
  friend class ArmGlWindow;
  void initializeGL();
  void paintGL();
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void requestFrame();
  ArmGlWindow* m_window;
  QWidget* m_camera_bar;
  QWidget* m_container;
  bool m_follow_feed = false, m_fitted = false;
  double m_followed_feed = 0;
  void retranslate();
  void changeEvent(QEvent* e) override;
  QMatrix4x4 viewProjection() const;
  void releaseGl();
  void rebuildScene();
  // What the scene shows (the last snapshot that changed it visibly): a snapshot that moves
  // nothing by a pixel (sensor noise on an arm holding still) is neither rebuilt nor redrawn.
  Eigen::VectorXd m_shown_angles, m_shown_desired, m_shown_eps;
  double m_shown_feed = 0, m_shown_clearance = 0;
  QLabel* m_clearance_label = nullptr;
  void showClearance(const cdhm::runtime::ArmSnapshot& s);
  bool m_shown = false;
  // At most 20 scene rebuilds and frames a second: a snapshot that comes sooner is drawn when
  // the frame time is up (the newest one then).
  static constexpr int kMinFrameMs = 50;  // 20 frames a second
  QElapsedTimer m_since_rebuild;
  QTimer* m_frame_timer;
  ArmScene m_scene;
  QOpenGLShaderProgram* m_program = nullptr;
  QOpenGLVertexArrayObject m_vao;
  QOpenGLBuffer m_vbo{QOpenGLBuffer::VertexBuffer};
  bool m_gl_ready = false;
  QString m_gl_info;  // GL_RENDERER, GL_VERSION once initialised
  std::uint64_t m_frames = 0;
  double m_band_m = 0.002;
  int m_selected = 0;
  // Camera: orbit about a target point.
  float m_yaw_deg = -55, m_pitch_deg = 25, m_distance = 2.6f;
  QVector3D m_target{1.2f, 0.0f, 0.0f};
  QPoint m_last_mouse, m_press_pos;
  Qt::MouseButton m_drag = Qt::NoButton;
};

}  // namespace cdhm::widgets
