#include "widgets/arm_view_widget.h"

#include <Eigen/Geometry>

#include <QEvent>
#include <QGuiApplication>
#include <QLabel>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QHBoxLayout>
#include <QPushButton>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <cmath>

#include "widgets/number_text.h"

namespace cdhm::widgets {

void setDefaultGlFormat() {
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  QSurfaceFormat::setDefaultFormat(format);
}

void ArmGlWindow::initializeGL() { m_owner.initializeGL(); }
void ArmGlWindow::paintGL() { m_owner.paintGL(); }
void ArmGlWindow::mousePressEvent(QMouseEvent* e) { m_owner.mousePressEvent(e); }
void ArmGlWindow::mouseMoveEvent(QMouseEvent* e) { m_owner.mouseMoveEvent(e); }
void ArmGlWindow::mouseReleaseEvent(QMouseEvent* e) { m_owner.mouseReleaseEvent(e); }
void ArmGlWindow::wheelEvent(QWheelEvent* e) { m_owner.wheelEvent(e); }

ArmViewWidget::ArmViewWidget(const model::ArmModel& model, QWidget* parent) : QWidget(parent), m_scene(model) {
  setMinimumSize(320, 240);
  setFocusPolicy(Qt::ClickFocus);
  m_window = new ArmGlWindow(*this);
  QWidget* container = m_container = QWidget::createWindowContainer(m_window, this);
  container->setFocusPolicy(Qt::ClickFocus);
  // Camera buttons in a bar of their own (widgets over a native GL window would be hidden by it).
  m_camera_bar = new QWidget(this);
  auto* bar = new QHBoxLayout(m_camera_bar);
  bar->setContentsMargins(4, 2, 4, 2);
  auto button = [this, bar](const char* name, auto slot) {
    auto* b = new QPushButton(m_camera_bar);
    b->setObjectName(name);
    connect(b, &QPushButton::clicked, this, slot);
    bar->addWidget(b);
    return b;
  };
  button("cameraFit", [this] { fit(); });
  button("cameraIso", [this] { setPreset(Preset::kIso); });
  button("cameraTop", [this] { setPreset(Preset::kTop); });
  button("cameraSide", [this] { setPreset(Preset::kSide); });
  QPushButton* follow = button("cameraFollow", [this](bool on) { setFollowFeed(on); });
  follow->setCheckable(true);
  bar->addStretch(1);
  // The clearance on a line of its own under the buttons (the whole view's width: the text with
  // "held by the virtual fixture" does not fit beside them).
  m_clearance_label = new QLabel(this);
  m_clearance_label->setObjectName("clearanceLabel");
  m_clearance_label->setContentsMargins(6, 0, 6, 2);
  m_clearance_label->hide();
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  layout->addWidget(m_camera_bar);
  layout->addWidget(m_clearance_label);
  layout->addWidget(container, 1);
  retranslate();
  m_frame_timer = new QTimer(this);
  m_frame_timer->setSingleShot(true);
  connect(m_frame_timer, &QTimer::timeout, this, &ArmViewWidget::rebuildScene);
  const int n = model.angles(), c = model.cables();
  m_scene.update(Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), 0.0, Eigen::VectorXd::Zero(c), m_band_m, 0);
}

ArmViewWidget::~ArmViewWidget() {
  // The window (and its context) is destroyed after this destructor has run: the lambda connected
  // to aboutToBeDestroyed would then call releaseGl() on a destroyed object (UBSan found it).
  if (QOpenGLContext* ctx = m_window->context()) {
    disconnect(ctx, &QOpenGLContext::aboutToBeDestroyed, this, nullptr);
    m_window->makeCurrent();
    releaseGl();
    m_window->doneCurrent();
  }
}

void ArmViewWidget::requestFrame() { m_window->update(); }

void ArmViewWidget::retranslate() {
  const std::pair<const char*, QString> texts[] = {{"cameraFit", tr("Fit")},   {"cameraIso", tr("Isometric")}, {"cameraTop", tr("Top")},
                                                   {"cameraSide", tr("Side")}, {"cameraFollow", tr("Follow feed")}};
  for (const auto& [name, text] : texts)
    if (auto* b = m_camera_bar->findChild<QPushButton*>(name)) b->setText(text);
  m_camera_bar->findChild<QPushButton*>("cameraFit")->setToolTip(tr("Frame the whole arm (and the path)"));
  m_camera_bar->findChild<QPushButton*>("cameraFollow")->setToolTip(tr("Keep the camera on the arm as the feed moves it"));
}

void ArmViewWidget::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

void ArmViewWidget::fit() {
  // The arm from the actuation box to the tip, and the path when one is drawn: the camera looks
  // at the box's centre from far enough that it fits both ways at the 40° vertical field of view.
  Eigen::AlignedBox3d box(m_scene.jointCenters().front());
  for (const Eigen::Vector3d& c : m_scene.jointCenters()) box.extend(c);
  box.extend(m_scene.tip());
  box.extend(Eigen::Vector3d(m_shown_feed - 0.3, 0, 0));
  for (const Eigen::Vector3d& p : m_scene.pathOverlay().polyline) box.extend(p);
  if (!m_scene.environmentBounds().isEmpty()) box.extend(m_scene.environmentBounds());
  const Eigen::Vector3d c = box.center();
  m_target = QVector3D(float(c.x()), float(c.y()), float(c.z()));
  const double radius = 0.5 * box.diagonal().norm() + 0.05;
  const double aspect = double(std::max(1, m_window->width())) / std::max(1, m_window->height());
  const double half_v = qDegreesToRadians(20.0), half_h = std::atan(std::tan(half_v) * aspect);
  m_distance = float(std::clamp(radius / std::sin(std::min(half_v, half_h)), 0.5, 20.0));
  m_followed_feed = m_shown_feed;
  requestFrame();
}

void ArmViewWidget::setFollowFeed(bool on) {
  m_follow_feed = on;
  m_followed_feed = m_shown_feed;
  if (auto* b = m_camera_bar->findChild<QPushButton*>("cameraFollow")) {
    const QSignalBlocker quiet(b);
    b->setChecked(on);
  }
}

QImage ArmViewWidget::grabFramebuffer() { return m_window->grabFramebuffer(); }

QRect ArmViewWidget::glArea() const { return m_container->geometry(); }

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
  connect(m_window->context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
    m_window->makeCurrent();
    releaseGl();
    m_window->doneCurrent();
  });
  m_program = new QOpenGLShaderProgram;
  m_program->addShaderFromSourceFile(QOpenGLShader::Vertex, ":/shaders/arm.vert");
  m_program->addShaderFromSourceFile(QOpenGLShader::Fragment, ":/shaders/arm.frag");
  m_program->link();
  m_vao.create();
  m_vbo.create();
  m_vbo.setUsagePattern(QOpenGLBuffer::DynamicDraw);
  m_gl_info = QString("%1, %2").arg(reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
                                    reinterpret_cast<const char*>(glGetString(GL_VERSION)));
  m_gl_ready = true;
}

QMatrix4x4 ArmViewWidget::viewProjection() const {
  QMatrix4x4 proj, view;
  proj.perspective(40.0f, float(m_window->width()) / float(std::max(1, m_window->height())), 0.02f, 50.0f);
  const float yaw = qDegreesToRadians(m_yaw_deg), pitch = qDegreesToRadians(m_pitch_deg);
  const QVector3D eye = m_target + m_distance * QVector3D(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  view.lookAt(eye, m_target, QVector3D(0, 0, 1));
  return proj * view;
}

void ArmViewWidget::paintGL() {
  ++m_frames;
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
  // Thresholds of a visible change. At the default framing a pixel is about 2 mm; 0.15° of a
  // joint moves the tip of the 1 m arm 2.6 mm. Holding still, the sensors' noise moves the shown
  // angles by up to 0.1° and the elongations by up to 0.16 mm from one snapshot to the next
  // (measured: docs/performance.md), which is no information; 0.2 mm is 5 % of the cables' colour
  // ramp over the ±2 mm band. 0.5 mm of feed.
  constexpr double kAngleRad = 0.15 * 3.14159265358979323846 / 180.0, kEpsM = 2e-4, kFeedM = 5e-4;
  auto moved = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tol) {
    return a.size() != b.size() || (a - b).cwiseAbs().maxCoeff() > tol;
  };
  showClearance(s);
  // The observer's contact (an arrow onto the link): a new link or kind, 0.5 N or 3° more is a change.
  ArmScene::ContactMark contact;
  if (s.observer.valid && s.observer.contact_link > 0)
    contact = {s.observer.contact_link, s.observer.contact_point_m, s.observer.contact_direction, s.observer.contact_force_N,
               s.observer.contact_expected};
  const ArmScene::ContactMark& shown = m_scene.contact();
  const bool contact_changed = contact.link != shown.link || contact.expected != shown.expected ||
                               std::abs(contact.force_N - shown.force_N) > 0.5 ||
                               contact.direction.dot(shown.direction) < std::cos(3.0 * 3.14159265358979323846 / 180.0);
  if (contact_changed) m_scene.setContact(contact);
  // 2.5 mm of clearance is 5 % of the links' colour ramp; the sensors' noise moves the measured
  // clearance by ±1.5 mm at 1.3 m from joint 1, which is no information.
  const bool clearance_moved = s.clearance.valid && std::abs(s.clearance.now.distance_m - m_shown_clearance) > 2.5e-3;
  if (m_shown && !moved(s.angles_rad, m_shown_angles, kAngleRad) && !moved(s.desired_rad, m_shown_desired, kAngleRad) &&
      !moved(s.eps_m, m_shown_eps, kEpsM) && std::abs(s.feed_m - m_shown_feed) <= kFeedM && !clearance_moved && !contact_changed)
    return;
  if (s.clearance.valid) {
    m_shown_clearance = s.clearance.now.distance_m;
    m_scene.setClearance(s.clearance.now, s.clearance.margin_m);
  }
  m_shown_angles = s.angles_rad;
  m_shown_desired = s.desired_rad;
  m_shown_eps = s.eps_m;
  m_shown_feed = s.feed_m;
  m_shown = true;
  if (m_since_rebuild.isValid() && m_since_rebuild.elapsed() < kMinFrameMs) {
    if (!m_frame_timer->isActive()) m_frame_timer->start(int(kMinFrameMs - m_since_rebuild.elapsed()));
    return;
  }
  rebuildScene();
}

void ArmViewWidget::setEnvironment(std::shared_ptr<const env::Environment> environment) {
  m_clearance_label->setVisible(environment != nullptr);
  m_scene.setEnvironment(std::move(environment));
  m_fitted = false;  // frame the arm and the environment together at the next rebuild
  rebuildScene();
}

QString ArmViewWidget::clearanceText() const { return m_clearance_label->isVisible() ? m_clearance_label->text() : QString(); }

QString ArmViewWidget::clearanceCaption(const runtime::ArmSnapshot::ClearanceState& c, const env::Environment* environment, int joints) {
  if (!c.valid || !environment || c.now.solid < 0 || std::size_t(c.now.solid) >= environment->solids.size()) return {};
  const int part = c.now.part;
  const QString who = part == 0 ? tr("base") : part <= joints ? tr("link %1").arg(part) : tr("end effector");
  const QString solid = QString::fromStdString(environment->solids[std::size_t(c.now.solid)].name);
  QString text = tr("Clearance %1 mm: %2 to %3").arg(fixedText(c.now.distance_m * 1e3, 1)).arg(who, solid);
  if (c.fixture_holding) text += tr(" (held by the virtual fixture)");
  return text;
}

void ArmViewWidget::showClearance(const runtime::ArmSnapshot& s) {
  const runtime::ArmSnapshot::ClearanceState& c = s.clearance;
  const QString text = clearanceCaption(c, m_scene.environment(), int(m_scene.jointCenters().size()));
  if (text.isEmpty() || text == m_clearance_label->text()) return;
  m_clearance_label->setText(text);
  const QColor colour = clearanceColor(c.now.distance_m, c.margin_m, palette().color(QPalette::WindowText));
  m_clearance_label->setStyleSheet(QString("color: %1; font-weight: %2").arg(colour.name(), c.now.distance_m <= c.margin_m + 0.01 ? "bold" : "normal"));
}

void ArmViewWidget::rebuildScene() {
  if (!m_shown) return;
  // The first framing once the view has its size (the default camera would cut the arm off).
  if (!m_fitted && m_window->isExposed()) {
    m_fitted = true;
    m_scene.update(m_shown_angles, m_shown_desired, m_shown_feed, m_shown_eps, m_band_m, m_selected);
    fit();
  }
  if (m_follow_feed) {
    m_target.setX(m_target.x() + float(m_shown_feed - m_followed_feed));
    m_followed_feed = m_shown_feed;
  }
  m_frame_timer->stop();
  m_since_rebuild.start();
  m_scene.update(m_shown_angles, m_shown_desired, m_shown_feed, m_shown_eps, m_band_m, m_selected);
  requestFrame();
}

void ArmViewWidget::setSafeBand(double band_m) {
  m_band_m = band_m;
  rebuildScene();
}

void ArmViewWidget::setPathOverlay(const ArmScene::PathOverlay& overlay) {
  // A new path: frame the arm and the whole path.
  const bool new_path = !overlay.live && !overlay.polyline.empty() && overlay.polyline != m_scene.pathOverlay().polyline;
  m_scene.setPathOverlay(overlay);
  if (new_path) fit();
  requestFrame();
}

void ArmViewWidget::selectJoint(int joint) {
  m_selected = joint;
  rebuildScene();
}

void ArmViewWidget::setPreset(Preset preset) {
  switch (preset) {
    case Preset::kIso: m_yaw_deg = -55; m_pitch_deg = 25; break;
    case Preset::kTop: m_yaw_deg = -90; m_pitch_deg = 89; break;
    case Preset::kSide: m_yaw_deg = -90; m_pitch_deg = 0; break;
  }
  fit();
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
  requestFrame();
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
      const QPointF px((ndc.x() + 1) * 0.5 * m_window->width(), (1 - ndc.y()) * 0.5 * m_window->height());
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
  requestFrame();
}

}  // namespace cdhm::widgets
