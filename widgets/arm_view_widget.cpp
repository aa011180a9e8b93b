#include "widgets/arm_view_widget.h"

#include <Eigen/Geometry>

#include <QEvent>
#include <QGuiApplication>
#include <QLabel>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QWheelEvent>
#include <cmath>

namespace cdhm::widgets {

ArmViewWidget::ArmViewWidget(const model::ArmModel& model, QWidget* parent) : QOpenGLWidget(parent), m_scene(model) {
  setMinimumSize(320, 240);
  setFocusPolicy(Qt::ClickFocus);
  const int n = model.angles(), c = model.cables();
  m_scene.update(Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), 0.0, Eigen::VectorXd::Zero(c), m_band_m, 0);
}

ArmViewWidget::~ArmViewWidget() {
  // ~QOpenGLWidget destroys the context after this destructor has run: the lambda connected to
  // aboutToBeDestroyed would then call releaseGl() on a destroyed object (UBSan found it).
  if (context() != nullptr) disconnect(context(), &QOpenGLContext::aboutToBeDestroyed, this, nullptr);
  makeCurrent();
  releaseGl();
  doneCurrent();
}

QString ArmViewWidget::unavailableReason() {
  const QString platform = QGuiApplication::platformName();
  // Platform notes: the offscreen platform segfaults at the first paint of any QOpenGLWidget.
  if (platform == "offscreen" || platform == "minimal")
    return tr("3D view unavailable: the \"%1\" display platform has no OpenGL (run under a display or xvfb-run).").arg(platform);
  QOpenGLContext probe;
  if (!probe.create()) return tr("3D view unavailable: no OpenGL context could be created.");
  const QSurfaceFormat f = probe.format();
  if (f.majorVersion() * 10 + f.minorVersion() < 33)
    return tr("3D view unavailable: OpenGL %1.%2 found, 3.3 core needed.").arg(f.majorVersion()).arg(f.minorVersion());
  return {};
}

namespace {
// The placeholder says why, in the operator's language.
class GlUnavailableLabel : public QLabel {
 public:
  using QLabel::QLabel;

 protected:
  void changeEvent(QEvent* e) override {
    if (e->type() == QEvent::LanguageChange) setText(ArmViewWidget::unavailableReason());
    QLabel::changeEvent(e);
  }
};
}  // namespace

QWidget* ArmViewWidget::create(const model::ArmModel& model, QWidget* parent, ArmViewWidget** view_out) {
  *view_out = nullptr;
  const QString reason = unavailableReason();
  if (!reason.isEmpty()) {
    auto* label = new GlUnavailableLabel(reason, parent);
    label->setObjectName("armViewPlaceholder");
    label->setAlignment(Qt::AlignCenter);
    label->setWordWrap(true);
    label->setMinimumSize(320, 240);
    return label;
  }
  *view_out = new ArmViewWidget(model, parent);
  return *view_out;
}

void ArmViewWidget::releaseGl() {
  if (!m_gl_ready) return;
  m_vbo.destroy();
  m_vao.destroy();
  delete m_program;
  m_program = nullptr;
  m_gl_ready = false;
}

void ArmViewWidget::initializeGL() {
  initializeOpenGLFunctions();
  // GL resources go with the context, not with the widget's destructor alone.
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
    makeCurrent();
    releaseGl();
    doneCurrent();
  });
  m_program = new QOpenGLShaderProgram;
  m_program->addShaderFromSourceFile(QOpenGLShader::Vertex, ":/shaders/arm.vert");
  m_program->addShaderFromSourceFile(QOpenGLShader::Fragment, ":/shaders/arm.frag");
  m_program->link();
  m_vao.create();
  m_vbo.create();
  m_vbo.setUsagePattern(QOpenGLBuffer::DynamicDraw);
  m_gl_ready = true;
}

void ArmViewWidget::resizeGL(int, int) {}

QMatrix4x4 ArmViewWidget::viewProjection() const {
  QMatrix4x4 proj, view;
  proj.perspective(40.0f, float(width()) / float(std::max(1, height())), 0.02f, 50.0f);
  const float yaw = qDegreesToRadians(m_yaw_deg), pitch = qDegreesToRadians(m_pitch_deg);
  const QVector3D eye = m_target + m_distance * QVector3D(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  view.lookAt(eye, m_target, QVector3D(0, 0, 1));
  return proj * view;
}

void ArmViewWidget::paintGL() {
  glClearColor(0.13f, 0.14f, 0.17f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!m_gl_ready || !m_program->isLinked()) return;
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  const auto& tris = m_scene.triangles();
  const auto& lines = m_scene.lines();
  m_vao.bind();
  m_vbo.bind();
  m_vbo.allocate(static_cast<int>((tris.size() + lines.size()) * sizeof(SceneVertex)));
  m_vbo.write(0, tris.data(), static_cast<int>(tris.size() * sizeof(SceneVertex)));
  m_vbo.write(static_cast<int>(tris.size() * sizeof(SceneVertex)), lines.data(), static_cast<int>(lines.size() * sizeof(SceneVertex)));
  m_program->bind();
  m_program->setUniformValue("mvp", viewProjection());
  m_program->enableAttributeArray(0);
  m_program->enableAttributeArray(1);
  m_program->setAttributeBuffer(0, GL_FLOAT, 0, 3, sizeof(SceneVertex));
  m_program->setAttributeBuffer(1, GL_FLOAT, 3 * sizeof(float), 4, sizeof(SceneVertex));
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(tris.size()));
  glDrawArrays(GL_LINES, static_cast<GLint>(tris.size()), static_cast<GLsizei>(lines.size()));
  m_program->release();
  m_vbo.release();
  m_vao.release();
}

void ArmViewWidget::showSnapshot(const runtime::ArmSnapshot& s) {
  m_scene.update(s.angles_rad, s.desired_rad, s.feed_m, s.eps_m, m_band_m, m_selected);
  update();
}

void ArmViewWidget::setPathOverlay(const ArmScene::PathOverlay& overlay) {
  // A new path: frame the feed rail and the whole path.
  if (!overlay.polyline.empty() && overlay.polyline != m_scene.pathOverlay().polyline) {
    Eigen::AlignedBox3d box(Eigen::Vector3d(-0.3, 0, 0));
    for (const Eigen::Vector3d& p : overlay.polyline) box.extend(p);
    const Eigen::Vector3d c = box.center();
    m_target = QVector3D(float(c.x()), float(c.y()), float(c.z()));
    m_distance = std::clamp(float(box.diagonal().norm() * 1.25), 2.6f, 20.0f);
  }
  m_scene.setPathOverlay(overlay);
  update();
}

void ArmViewWidget::selectJoint(int joint) {
  m_selected = joint;
  update();
}

void ArmViewWidget::setPreset(Preset preset) {
  switch (preset) {
    case Preset::kIso: m_yaw_deg = -55; m_pitch_deg = 25; break;
    case Preset::kTop: m_yaw_deg = -90; m_pitch_deg = 89; break;
    case Preset::kSide: m_yaw_deg = -90; m_pitch_deg = 0; break;
  }
  m_distance = 2.6f;
  m_target = {1.2f, 0.0f, 0.0f};
  update();
}

void ArmViewWidget::mousePressEvent(QMouseEvent* e) {
  m_last_mouse = m_press_pos = e->position().toPoint();
  m_drag = e->button();
}

void ArmViewWidget::mouseMoveEvent(QMouseEvent* e) {
  const QPoint p = e->position().toPoint(), d = p - m_last_mouse;
  m_last_mouse = p;
  if (m_drag == Qt::LeftButton) {
    m_yaw_deg -= 0.4f * d.x();
    m_pitch_deg = std::clamp(m_pitch_deg + 0.4f * d.y(), -89.0f, 89.0f);
  } else if (m_drag == Qt::RightButton || m_drag == Qt::MiddleButton) {
    const float yaw = qDegreesToRadians(m_yaw_deg);
    const QVector3D right(-std::sin(yaw), std::cos(yaw), 0);
    m_target += (-d.x() * right + d.y() * QVector3D(0, 0, 1)) * (0.0015f * m_distance);
  }
  update();
}

void ArmViewWidget::mouseReleaseEvent(QMouseEvent* e) {
  // A click (no drag): select the joint whose centre projects nearest, within 20 px.
  if (m_drag == Qt::LeftButton && (e->position().toPoint() - m_press_pos).manhattanLength() < 4) {
    const QMatrix4x4 vp = viewProjection();
    int best = 0;
    double best_d = 20.0;
    const auto& centres = m_scene.jointCenters();
    for (size_t i = 0; i < centres.size(); ++i) {
      const QVector3D ndc = vp.map(QVector3D(float(centres[i].x()), float(centres[i].y()), float(centres[i].z())));
      const QPointF px((ndc.x() + 1) * 0.5 * width(), (1 - ndc.y()) * 0.5 * height());
      const double dist = std::hypot(px.x() - e->position().x(), px.y() - e->position().y());
      if (dist < best_d) {
        best_d = dist;
        best = static_cast<int>(i) + 1;
      }
    }
    if (best > 0) {
      selectJoint(best);
      emit jointSelected(best);
    }
  }
  m_drag = Qt::NoButton;
}

void ArmViewWidget::wheelEvent(QWheelEvent* e) {
  m_distance = std::clamp(m_distance * std::pow(0.999f, float(e->angleDelta().y())), 0.2f, 20.0f);
  update();
}

}  // namespace cdhm::widgets
