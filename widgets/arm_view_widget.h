#pragma once
// The 3D arm view: uploads and draws what ArmScene builds (GL 3.3 core). Orbit with the left
// button, pan with the right or middle, zoom with the wheel; preset views; click a joint to select
// it. Where OpenGL cannot work (offscreen or minimal platforms, no context) use
// ArmViewWidget::create(), which returns a placeholder that says why.

#include <QMatrix4x4>
#include <QOpenGLBuffer>
#include <QOpenGLFunctions_3_3_Core>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <QOpenGLWidget>
#include <QPoint>
#include <memory>

#include "core/runtime/arm_snapshot.h"
#include "widgets/arm_scene.h"

namespace cdhm::widgets {

class ArmViewWidget : public QOpenGLWidget, protected QOpenGLFunctions_3_3_Core {
  Q_OBJECT
 public:
  enum class Preset { kIso, kTop, kSide };
  explicit ArmViewWidget(const model::ArmModel& model, QWidget* parent = nullptr);
  ~ArmViewWidget() override;

  /// Why OpenGL cannot be used here, or an empty string when it can (checked without a widget).
  static QString unavailableReason();
  /// The GL view, or a placeholder label naming the reason when GL is unavailable.
  static QWidget* create(const model::ArmModel& model, QWidget* parent, ArmViewWidget** view_out);

  void setPreset(Preset preset);
  void setSafeBand(double band_m) { m_band_m = band_m; }
  int selectedJoint() const { return m_selected; }

 public slots:
  void showSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);
  void selectJoint(int joint);
  /// The path, its markers and the planned shapes to draw with the arm (TrajectoryPanel).
  void setPathOverlay(const cdhm::widgets::ArmScene::PathOverlay& overlay);
  const ArmScene& scene() const { return m_scene; }

 signals:
  void jointSelected(int joint);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  QMatrix4x4 viewProjection() const;
  void releaseGl();
  ArmScene m_scene;
  QOpenGLShaderProgram* m_program = nullptr;
  QOpenGLVertexArrayObject m_vao;
  QOpenGLBuffer m_vbo{QOpenGLBuffer::VertexBuffer};
  bool m_gl_ready = false;
  double m_band_m = 0.002;
  int m_selected = 0;
  // Camera: orbit about a target point.
  float m_yaw_deg = -55, m_pitch_deg = 25, m_distance = 2.6f;
  QVector3D m_target{1.2f, 0.0f, 0.0f};
  QPoint m_last_mouse, m_press_pos;
  Qt::MouseButton m_drag = Qt::NoButton;
};

}  // namespace cdhm::widgets
