#pragma once
// The simulated tip camera: the environment (and the path ahead, when one is drawn) rendered from
// the camera at the tip (core/model/tip_camera.h) into an offscreen framebuffer of its own GL
// context, read back as an image. The image is what the dock paints, with the same overlay as a
// real camera's frames. It renders only when asked (the dock asks when the tip moved visibly).

#include <QColor>
#include <QImage>
#include <QSize>
#include <memory>
#include <vector>

#include "core/env/environment.h"
#include "core/model/arm_model.h"
#include "core/model/tip_camera.h"
#include "widgets/arm_scene.h"

class QOffscreenSurface;
class QOpenGLContext;
class QOpenGLFramebufferObject;
class QOpenGLShaderProgram;

namespace cdhm::widgets {

class TipCameraRenderer {
 public:
  TipCameraRenderer();
  ~TipCameraRenderer();
  TipCameraRenderer(const TipCameraRenderer&) = delete;
  TipCameraRenderer& operator=(const TipCameraRenderer&) = delete;

  /// Makes the GL context (GL 3.3 core, offscreen). False with the reason when there is none: the
  /// display platform has no OpenGL (offscreen tests) or the driver is older.
  bool initialize(QString& why);
  bool ready() const { return m_ready; }

  /// What is drawn: the environment's solids (opaque, lit from the lens) and a polyline (the path,
  /// unlit). Null or empty: none.
  void setEnvironment(std::shared_ptr<const env::Environment> environment);
  void setPath(std::vector<Eigen::Vector3d> polyline);

  /// One frame from `view` at `camera`'s field of view, `size` pixels. A null image when not ready.
  QImage render(const model::CameraView& view, const model::TipCamera& camera, QSize size);
  /// What is behind everything (where nothing is drawn: an open end of a pipe).
  static QColor background() { return QColor(12, 12, 16); }

 private:
  void release();
  std::unique_ptr<QOpenGLContext> m_context;
  std::unique_ptr<QOffscreenSurface> m_surface;
  std::unique_ptr<QOpenGLFramebufferObject> m_fbo;
  std::unique_ptr<QOpenGLShaderProgram> m_program;
  unsigned m_vao = 0, m_vbo = 0;
  bool m_ready = false, m_dirty = true;
  std::vector<SceneVertex> m_triangles, m_lines;
};

}  // namespace cdhm::widgets
