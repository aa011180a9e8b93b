#include "widgets/tip_camera_renderer.h"

#include <QMatrix4x4>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions_3_3_Core>
#include <QOpenGLShaderProgram>
#include <QOpenGLVersionFunctionsFactory>

#include "widgets/arm_view_widget.h"

namespace cdhm::widgets {
namespace {
QVector3D q(const Eigen::Vector3d& v) { return QVector3D(float(v.x()), float(v.y()), float(v.z())); }
}  // namespace

TipCameraRenderer::TipCameraRenderer() = default;

TipCameraRenderer::~TipCameraRenderer() { release(); }

void TipCameraRenderer::release() {
  if (!m_context || !m_context->makeCurrent(m_surface.get())) return;
  auto* gl = QOpenGLVersionFunctionsFactory::get<QOpenGLFunctions_3_3_Core>(m_context.get());
  if (gl && m_vbo) gl->glDeleteBuffers(1, &m_vbo);
  if (gl && m_vao) gl->glDeleteVertexArrays(1, &m_vao);
  m_vbo = m_vao = 0;
  m_fbo.reset();
  m_program.reset();
  m_context->doneCurrent();
  m_ready = false;
}

bool TipCameraRenderer::initialize(QString& why) {
  if (m_ready) return true;
  // The same checks as the 3D view (the offscreen platform has no GL; 3.3 core is needed).
  why = ArmViewWidget::unavailableReason();
  if (!why.isEmpty()) return false;
  m_context = std::make_unique<QOpenGLContext>();
  m_context->setFormat(QSurfaceFormat::defaultFormat());
  m_surface = std::make_unique<QOffscreenSurface>();
  m_surface->setFormat(QSurfaceFormat::defaultFormat());
  m_surface->create();
  if (!m_context->create() || !m_surface->isValid() || !m_context->makeCurrent(m_surface.get())) {
    why = QObject::tr("Tip camera unavailable: no offscreen OpenGL context could be made.");
    return false;
  }
  auto* gl = QOpenGLVersionFunctionsFactory::get<QOpenGLFunctions_3_3_Core>(m_context.get());
  if (!gl) {
    why = QObject::tr("Tip camera unavailable: OpenGL 3.3 core is needed.");
    m_context->doneCurrent();
    return false;
  }
  m_program = std::make_unique<QOpenGLShaderProgram>();
  m_program->addShaderFromSourceFile(QOpenGLShader::Vertex, ":/shaders/camera.vert");
  m_program->addShaderFromSourceFile(QOpenGLShader::Fragment, ":/shaders/camera.frag");
  if (!m_program->link()) {
    why = QObject::tr("Tip camera unavailable: its shaders did not build (%1).").arg(m_program->log());
    m_context->doneCurrent();
    return false;
  }
  gl->glGenVertexArrays(1, &m_vao);
  gl->glGenBuffers(1, &m_vbo);
  m_context->doneCurrent();
  m_ready = true;
  return true;
}

void TipCameraRenderer::setEnvironment(std::shared_ptr<const env::Environment> environment) {
  m_triangles = environment ? environmentTriangles(*environment, EnvironmentLook::kOpaque) : std::vector<SceneVertex>{};
  m_dirty = true;
}

void TipCameraRenderer::setPath(std::vector<Eigen::Vector3d> polyline) {
  m_lines.clear();
  for (std::size_t k = 1; k < polyline.size(); ++k) {
    m_lines.push_back(vertex(polyline[k - 1], QColor(230, 80, 200)));
    m_lines.push_back(vertex(polyline[k], QColor(230, 80, 200)));
  }
  m_dirty = true;
}

QImage TipCameraRenderer::render(const model::CameraView& view, const model::TipCamera& camera, QSize size) {
  if (!m_ready || size.isEmpty() || !m_context->makeCurrent(m_surface.get())) return {};
  auto* gl = QOpenGLVersionFunctionsFactory::get<QOpenGLFunctions_3_3_Core>(m_context.get());
  if (!m_fbo || m_fbo->size() != size) {
    m_fbo = std::make_unique<QOpenGLFramebufferObject>(size, QOpenGLFramebufferObject::Depth);
  }
  m_fbo->bind();
  gl->glViewport(0, 0, size.width(), size.height());
  const QColor bg = background();
  gl->glClearColor(float(bg.redF()), float(bg.greenF()), float(bg.blueF()), 1.0f);
  gl->glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl->glEnable(GL_DEPTH_TEST);
  gl->glDisable(GL_BLEND);
  gl->glBindVertexArray(m_vao);
  gl->glBindBuffer(GL_ARRAY_BUFFER, m_vbo);
  const std::size_t tris = m_triangles.size(), lines = m_lines.size();
  if (m_dirty) {
    // Uploaded once per environment or path, not per frame.
    gl->glBufferData(GL_ARRAY_BUFFER, GLsizeiptr((tris + lines) * sizeof(SceneVertex)), nullptr, GL_STATIC_DRAW);
    gl->glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(tris * sizeof(SceneVertex)), m_triangles.data());
    gl->glBufferSubData(GL_ARRAY_BUFFER, GLintptr(tris * sizeof(SceneVertex)), GLsizeiptr(lines * sizeof(SceneVertex)), m_lines.data());
    m_dirty = false;
  }
  QMatrix4x4 proj, look;
  proj.perspective(float(camera.fov_deg), float(size.width()) / float(size.height()), float(camera.near_m), 50.0f);
  look.lookAt(q(view.eye), q(view.eye + view.forward), q(view.up));
  m_program->bind();
  m_program->setUniformValue("mvp", proj * look);
  m_program->setUniformValue("eye", q(view.eye));
  m_program->enableAttributeArray(0);
  m_program->enableAttributeArray(1);
  m_program->setAttributeBuffer(0, GL_FLOAT, 0, 3, sizeof(SceneVertex));
  m_program->setAttributeBuffer(1, GL_FLOAT, 3 * sizeof(float), 4, sizeof(SceneVertex));
  m_program->setUniformValue("lit", true);
  gl->glDrawArrays(GL_TRIANGLES, 0, GLsizei(tris));
  m_program->setUniformValue("lit", false);
  gl->glDrawArrays(GL_LINES, GLint(tris), GLsizei(lines));
  m_program->release();
  gl->glBindVertexArray(0);
  QImage image = m_fbo->toImage();
  m_fbo->release();
  m_context->doneCurrent();
  return image;
}

}  // namespace cdhm::widgets
