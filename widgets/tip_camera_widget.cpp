#include "widgets/tip_camera_widget.h"

#include <QCheckBox>
#include <QDir>
#include <QFileInfo>
#include <QEvent>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QThreadPool>
#include <QVBoxLayout>
#include <QBuffer>
#include <QtConcurrent>
#include <algorithm>
#include <cmath>

#include "widgets/arm_view_widget.h"
#include "widgets/camera_feed.h"
#include "widgets/number_text.h"
#include "widgets/tip_camera_renderer.h"

namespace cdhm::widgets {
namespace {

constexpr QSize kRenderSize(640, 480);  // the camera's 4:3 image
constexpr int kMinRenderMs = 100;       // at most 10 renders a second
constexpr int kSnapshotMs = 1000;       // at most one snapshot a second

// The screen: the camera image scaled into the widget, its aspect kept, the overlay over it.
class CameraScreen : public QWidget {
 public:
  explicit CameraScreen(TipCameraWidget& owner) : QWidget(&owner), m_owner(owner) {
    setMinimumSize(240, 180);
    setAttribute(Qt::WA_OpaquePaintEvent);
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    p.fillRect(rect(), Qt::black);
    const QImage& img = m_owner.cameraImage();
    const QSize fit = (img.isNull() ? QSize(4, 3) : img.size()).scaled(size(), Qt::KeepAspectRatio);
    const QRect target(QPoint((width() - fit.width()) / 2, (height() - fit.height()) / 2), fit);
    p.setRenderHint(QPainter::SmoothPixmapTransform);
    if (!img.isNull()) p.drawImage(target, img);
    m_owner.paintOverlay(p, target, font());
  }

 private:
  TipCameraWidget& m_owner;
};

}  // namespace

TipCameraWidget::TipCameraWidget(const model::ArmModel& model, QWidget* parent)
    : QWidget(parent), m_arm(model), m_upright(model.camera.upright) {
  m_pose.resize(model.joints());
  m_source = new QLabel(this);
  m_source->setObjectName("cameraSource");
  m_upright_box = new QCheckBox(this);
  m_upright_box->setObjectName("cameraUpright");
  m_upright_box->setChecked(m_upright);
  connect(m_upright_box, &QCheckBox::toggled, this, &TipCameraWidget::setUpright);
  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(4, 2, 4, 2);
  bar->addWidget(m_source, 1);
  bar->addWidget(m_upright_box);
  m_screen = new CameraScreen(*this);
  m_screen->setObjectName("cameraScreen");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  layout->addLayout(bar);
  layout->addWidget(m_screen, 1);
  m_render_timer = new QTimer(this);
  m_render_timer->setSingleShot(true);
  connect(m_render_timer, &QTimer::timeout, this, &TipCameraWidget::render);
  m_overlay_timer = new QTimer(this);
  m_overlay_timer->setSingleShot(true);
  m_overlay_timer->setInterval(250);
  connect(m_overlay_timer, &QTimer::timeout, this, [this] {
    if (overlayLines() != m_painted_lines) m_screen->update();
  });
  m_snapshot_timer = new QTimer(this);
  m_snapshot_timer->setInterval(kSnapshotMs);
  connect(m_snapshot_timer, &QTimer::timeout, this, &TipCameraWidget::takeSnapshot);
  m_renderer = std::make_unique<TipCameraRenderer>();
  m_writer.setMaxThreadCount(1);  // the snapshots in their order
  retranslate();
}

TipCameraWidget::~TipCameraWidget() { stopSnapshots(); }

void TipCameraWidget::retranslate() {
  m_upright_box->setText(tr("Keep upright"));
  m_upright_box->setToolTip(tr("Undo the tip's roll so that up in the image is up in the world"));
  m_source->setText(!m_recorded.empty() ? tr("REPLAY: the recording's %n snapshot(s)", nullptr, int(m_recorded.size()))
                    : m_feed            ? m_feed->description()
                                        : tr("Simulated camera (rendered from the tip)"));
  m_screen->update();
}

void TipCameraWidget::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

void TipCameraWidget::setFeed(std::unique_ptr<CameraFeed> feed) {
  m_feed = std::move(feed);
  if (m_feed) {
    connect(m_feed.get(), &CameraFeed::frame, this, &TipCameraWidget::showFrame);
    connect(m_feed.get(), &CameraFeed::failed, this, &TipCameraWidget::message);
  }
  m_image = {};
  m_dirty = true;
  retranslate();
}

void TipCameraWidget::setEnvironment(std::shared_ptr<const env::Environment> environment) {
  m_env = environment;
  m_renderer->setEnvironment(std::move(environment));
  m_dirty = true;
  if (m_have_pose) render();
}

void TipCameraWidget::setPathOverlay(const ArmScene::PathOverlay& overlay) {
  // The panels send their overlay again for the scrubber and the swept shapes: only a new path
  // (or a leader that grew) is drawn again.
  const std::vector<Eigen::Vector3d>& path = overlay.polyline.empty() ? overlay.heading : overlay.polyline;
  if (path == m_path) return;
  m_path = path;
  m_renderer->setPath(m_path);
  m_dirty = true;
  if (m_have_pose && !m_render_timer->isActive()) m_render_timer->start(kMinRenderMs);
}

void TipCameraWidget::setUpright(bool on) {
  m_upright = on;
  {
    const QSignalBlocker quiet(m_upright_box);
    m_upright_box->setChecked(on);
  }
  if (m_have_pose) m_view = tipCameraView(m_pose, m_arm.camera, m_upright);  // the pose is set by the first snapshot
  m_dirty = true;
  if (m_have_pose && !m_feed) render();
  m_screen->update();
}

void TipCameraWidget::showSnapshot(const runtime::ArmSnapshot& s) {
  m_t_s = s.t_s;
  if (!m_recorded.empty()) showRecordedAt(s.t_s);
  m_clearance = s.clearance;
  m_feed_m = s.feed_m;
  // The overlay's figures at most 4 times a second, when they changed (the clearance's last digit
  // moves with the sensors' noise every snapshot).
  if (!m_overlay_timer->isActive()) m_overlay_timer->start();
  // A visible change, by the 3D view's measure: 0.15° of any joint or 0.5 mm of feed. The sensors'
  // noise on an arm holding still moves the angles by up to 0.1° (docs/performance.md); summed over
  // 24 angles it would turn the line of sight by more than a pixel (0.15° here) every snapshot,
  // which re-rendered 10 frames a second holding still (13 % of a core).
  constexpr double kAngleRad = 0.15 * 3.14159265358979323846 / 180.0, kFeedM = 5e-4;
  const bool moved = !m_have_pose || m_shown_angles.size() != s.angles_rad.size() ||
                     (s.angles_rad - m_shown_angles).cwiseAbs().maxCoeff() > kAngleRad || std::abs(s.feed_m - m_shown_feed) > kFeedM;
  m_have_pose = true;
  if (moved) {
    m_shown_angles = s.angles_rad;
    m_shown_feed = s.feed_m;
    model::forwardKinematics(m_arm, m_shown_angles, m_shown_feed, m_pose);
    m_view = tipCameraView(m_pose, m_arm.camera, m_upright);
    m_dirty = true;
  }
  if (m_dirty && !m_feed) {
    if (!m_since_render.isValid() || m_since_render.elapsed() >= kMinRenderMs) render();
    else if (!m_render_timer->isActive()) m_render_timer->start(int(kMinRenderMs - m_since_render.elapsed()));
  }
}

void TipCameraWidget::render() {
  if (m_feed || !m_have_pose || !m_recorded.empty()) return;
  if (!m_env) {  // nothing to see: the overlay says so
    m_image = {};
    m_screen->update();
    return;
  }
  // Nothing to see: a dock that is hidden or behind another tab renders nothing.
  if (!isVisible() || m_screen->visibleRegion().isEmpty()) return;
  if (!m_renderer->ready() && m_unavailable.isEmpty() && !m_renderer->initialize(m_unavailable)) {
    m_screen->update();
    return;
  }
  if (!m_renderer->ready()) return;
  m_render_timer->stop();
  m_since_render.start();
  m_image = m_renderer->render(m_view, m_arm.camera, kRenderSize);
  m_image_is_frame = false;
  m_dirty = false;
  ++m_rendered;
  ++m_image_serial;
  m_screen->update();
}

void TipCameraWidget::showFrame(const QImage& frame) {
  if (frame.isNull() || !m_recorded.empty()) return;
  if (!m_upright || !m_have_pose || m_view.roll_rad == 0.0) {
    m_image = frame;
  } else {
    // The camera rolls with the tip: its image is turned back by the roll about its centre (the
    // corners it leaves are black).
    QImage upright(frame.size(), QImage::Format_RGB32);
    upright.fill(Qt::black);
    QPainter p(&upright);
    p.setRenderHint(QPainter::SmoothPixmapTransform);
    p.translate(frame.width() / 2.0, frame.height() / 2.0);
    p.rotate(m_view.roll_rad * 180.0 / 3.14159265358979323846);
    p.drawImage(QPointF(-frame.width() / 2.0, -frame.height() / 2.0), frame);
    p.end();
    m_image = upright;
  }
  m_image_is_frame = true;
  ++m_image_serial;
  m_screen->update();
}

QStringList TipCameraWidget::overlayLines() const {
  QStringList lines;
  lines << tr("Feed %1 mm").arg(m_feed_m * 1e3, 0, 'f', 0);
  const QString clearance = ArmViewWidget::clearanceCaption(m_clearance, m_env.get(), m_arm.joints());
  if (!clearance.isEmpty()) lines << clearance;
  if (!m_have_pose) return lines;
  const model::Heading h = model::headingOf(m_view.forward);
  lines << tr("Heading %1° yaw, %2° pitch").arg(oneDecimal(h.yaw_deg), oneDecimal(h.pitch_deg));
  const QString roll = oneDecimal(m_view.roll_rad * 180.0 / 3.14159265358979323846);
  if (m_view.rolled_back) lines << tr("Roll %1° undone").arg(roll);
  else if (m_upright) lines << tr("Looking vertically: the roll cannot be undone");
  else lines << tr("Roll %1° (the image rolls with the tip)").arg(roll);
  return lines;
}

void TipCameraWidget::paintOverlay(QPainter& p, const QRect& area, const QFont& font) const {
  p.save();
  p.setRenderHint(QPainter::Antialiasing);
  p.setFont(font);
  const int h = area.height(), w = area.width();
  if (m_image.isNull()) {
    p.setPen(QColor(220, 220, 220));
    const QString why = !m_recorded.empty()      ? tr("No snapshot yet at this time of the recording")
                        : m_feed                   ? tr("Waiting for %1…").arg(m_feed->description())
                        : !m_unavailable.isEmpty() ? m_unavailable
                        : !m_env                   ? tr("No environment: the simulated camera has nothing to see (cdhm-console --environment FILE, or --camera SOURCE for a real one)")
                                                   : tr("No image yet");
    p.drawText(area.adjusted(w / 10, 0, -w / 10, -h / 3), Qt::AlignCenter | Qt::TextWordWrap, why);
  }
  // A cross at the centre: where the tip points.
  p.setPen(QPen(QColor(255, 255, 255, 150), 1.5));
  const QPointF c = QRectF(area).center();
  const double r = h / 30.0;
  p.drawLine(c + QPointF(-2 * r, 0), c + QPointF(-r / 2, 0));
  p.drawLine(c + QPointF(r / 2, 0), c + QPointF(2 * r, 0));
  p.drawLine(c + QPointF(0, -2 * r), c + QPointF(0, -r / 2));
  p.drawLine(c + QPointF(0, r / 2), c + QPointF(0, 2 * r));
  // The figures on a dark strip at the bottom, the clearance in its colour.
  const QStringList lines = overlayLines();
  m_painted_lines = lines;
  const int line_h = QFontMetrics(font).height(), n = int(lines.size());
  const QRect strip(area.left(), area.bottom() + 1 - line_h * n - 8, w, line_h * n + 8);
  p.fillRect(strip, QColor(0, 0, 0, 150));
  const QString clearance = ArmViewWidget::clearanceCaption(m_clearance, m_env.get(), m_arm.joints());
  for (int k = 0; k < n; ++k) {
    const bool clearance_line = !clearance.isEmpty() && lines[k] == clearance;
    p.setPen(clearance_line ? clearanceColor(m_clearance.now.distance_m, m_clearance.margin_m, QColor(235, 235, 235)) : QColor(235, 235, 235));
    p.drawText(QRect(area.left() + 8, strip.top() + 4 + k * line_h, w - 16, line_h), Qt::AlignLeft | Qt::AlignVCenter, lines[k]);
  }
  p.restore();
}

bool TipCameraWidget::startSnapshots(const QString& dir, QString& error) {
  stopSnapshots();
  if (!QDir().mkpath(dir + "/camera")) {
    error = tr("%1/camera: cannot be created").arg(dir);
    return false;
  }
  m_csv.setFileName(dir + "/camera.csv");
  if (!m_csv.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) {
    error = tr("%1: %2").arg(m_csv.fileName(), m_csv.errorString());
    return false;
  }
  m_csv_out.setDevice(&m_csv);
  m_csv_out << "t_s,file,source,feed_mm,clearance_mm,roll_deg,upright\n";
  m_csv_out.flush();
  m_snapshot_dir = dir;
  m_snapshots = 0;
  m_saved_serial = 0;
  m_snapshot_timer->start();
  takeSnapshot();
  return true;
}

void TipCameraWidget::stopSnapshots() {
  if (m_snapshot_dir.isEmpty()) return;
  m_snapshot_timer->stop();
  m_writer.waitForDone();  // the last images are on the disk
  m_csv_out.flush();
  m_csv_out.setDevice(nullptr);
  m_csv.close();
  m_snapshot_dir.clear();
}

void TipCameraWidget::takeSnapshot() {
  // Only a new image (a camera holding still adds nothing); the JPEG is written off the GUI thread.
  if (m_snapshot_dir.isEmpty() || m_image.isNull() || m_image_serial == m_saved_serial) return;
  m_saved_serial = m_image_serial;
  const QString name = QString("camera/%1.jpg").arg(++m_snapshots, 6, 10, QChar('0'));
  (void)QtConcurrent::run(&m_writer, [image = m_image, path = m_snapshot_dir + "/" + name, t = m_t_s, sink = m_sink] {
    QByteArray jpeg;
    QBuffer buffer(&jpeg);
    buffer.open(QIODevice::WriteOnly);
    if (!image.save(&buffer, "JPEG", 85)) return;
    QFile file(path);
    if (file.open(QIODevice::WriteOnly)) file.write(jpeg);
    if (sink) sink(t, jpeg);
  });
  const QString clearance = m_clearance.valid ? QString::number(m_clearance.now.distance_m * 1e3, 'f', 1) : QString();
  m_csv_out << QString::number(m_t_s, 'f', 3) << ',' << name << ',' << (m_image_is_frame ? "camera" : "simulated") << ','
            << QString::number(m_feed_m * 1e3, 'f', 1) << ',' << clearance << ','
            << QString::number(m_view.roll_rad * 180.0 / 3.14159265358979323846, 'f', 1) << ',' << (m_upright ? 1 : 0) << '\n';
  m_csv_out.flush();
}

bool TipCameraWidget::showRecorded(const QString& dir) {
  QFile csv(dir + "/camera.csv");
  if (!csv.open(QIODevice::ReadOnly | QIODevice::Text)) return false;
  std::vector<Recorded> rows;
  // t_s,file,…: written by startSnapshots in time order; a line cut by a kill is skipped.
  const QStringList lines = QString::fromUtf8(csv.readAll()).split('\n', Qt::SkipEmptyParts);
  for (qsizetype k = 1; k < lines.size(); ++k) {
    const QStringList f = lines[k].split(',');
    bool ok = false;
    const double t = f.value(0).toDouble(&ok);
    if (f.size() < 2 || !ok || f[1].isEmpty() || !QFileInfo::exists(dir + "/" + f[1])) continue;
    rows.push_back({t, dir + "/" + f[1]});
  }
  if (rows.empty()) return false;
  m_recorded = std::move(rows);
  m_recorded_shown = -1;
  m_image = {};
  retranslate();
  return true;
}

void TipCameraWidget::clearRecorded() {
  if (m_recorded.empty()) return;
  m_recorded.clear();
  m_recorded_shown = -1;
  m_image = {};
  m_dirty = true;
  retranslate();
  if (m_have_pose) render();
}

void TipCameraWidget::showRecordedAt(double t_s) {
  // The last snapshot at or before t (a JPEG read only when another one is due).
  const auto after = std::upper_bound(m_recorded.begin(), m_recorded.end(), t_s, [](double t, const Recorded& r) { return t < r.t_s; });
  const int k = int(after - m_recorded.begin()) - 1;
  if (k == m_recorded_shown) return;
  m_recorded_shown = k;
  m_image = k >= 0 ? QImage(m_recorded[std::size_t(k)].file) : QImage();
  ++m_image_serial;
  m_screen->update();
}

}  // namespace cdhm::widgets
