// The tip camera dock (widgets/tip_camera_widget.h): the simulated camera's image inside the pipe
// (where its wall and its opening must be) and upright while the tip rolls, rendered by real OpenGL
// under Xvfb (*OnDisplay*); the real camera's path through Qt Multimedia with a file source, its
// roll undone, and the snapshots a recording gets (offscreen).

#include "widgets/tip_camera_widget.h"

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QGuiApplication>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <numbers>

#include "core/env/environment_file.h"
#include "core/io/path_file.h"
#include "core/planning/tip_following_planner.h"
#include "tests/support/test_arm.h"
#include "tests/support/test_video.h"
#include "widgets/arm_view_widget.h"
#include "widgets/camera_feed.h"
#include "widgets/tip_camera_renderer.h"

namespace cdhm::widgets {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Under xvfb-run (ctest's widgets.gl_renders_under_xvfb) GL must work: a skip there is a failure.
#define REQUIRE_GL_OR_SKIP()                                                                               \
  do {                                                                                                     \
    const QString why = ArmViewWidget::unavailableReason();                                                \
    if (!why.isEmpty() && qEnvironmentVariableIsSet("CDHM_REQUIRE_GL")) FAIL() << why.toStdString();      \
    if (!why.isEmpty()) GTEST_SKIP() << why.toStdString();                                                 \
  } while (0)

// Where a point in the base frame lands in the camera's image (the renderer's projection: the
// vertical field of view across the height, square pixels); false behind the lens.
bool project(const model::CameraView& v, double fov_deg, QSize size, const Eigen::Vector3d& p, QPointF& px) {
  const Eigen::Vector3d d = p - v.eye, right = v.forward.cross(v.up);
  const double z = d.dot(v.forward);
  if (z <= 1e-6) return false;
  const double t = std::tan(0.5 * fov_deg * kDeg), aspect = double(size.width()) / size.height();
  px = QPointF(0.5 * size.width() * (1 + d.dot(right) / z / (t * aspect)), 0.5 * size.height() * (1 - d.dot(v.up) / z / t));
  return true;
}

bool isBackground(QColor c) {
  const QColor bg = TipCameraRenderer::background();
  return std::abs(c.red() - bg.red()) <= 3 && std::abs(c.green() - bg.green()) <= 3 && std::abs(c.blue() - bg.blue()) <= 3;
}

// The arm planned along pipe-elbow-path.json at `feed_m` (its joints on the centreline).
runtime::ArmSnapshot plannedSnapshot(const model::ArmModel& arm, const std::string& path_file, double feed_m) {
  const planning::TipFollowingPlanner planner(arm, planning::Path(io::loadPathFile(path_file)));
  planning::TipFollowingPlan plan;
  plan.resize(arm.joints());
  planner.plan(feed_m, plan);
  runtime::ArmSnapshot s(arm);
  s.angles_rad = plan.angles_rad;
  s.desired_rad = plan.angles_rad;
  s.feed_m = feed_m;
  return s;
}

// Shows the dock and waits for its first rendered image.
QImage renderedBy(TipCameraWidget& dock, const runtime::ArmSnapshot& s) {
  const std::uint64_t before = dock.framesRendered();
  dock.showSnapshot(s);
  EXPECT_TRUE(QTest::qWaitFor([&] { return dock.framesRendered() > before; }, 5000)) << dock.unavailableReason().toStdString();
  return dock.cameraImage();
}

TEST(TipCamera, InsideThePipeItSeesTheWallAroundTheOpeningOnDisplay) {
  REQUIRE_GL_OR_SKIP();
  const model::ArmModel& arm = test::defaultArm();
  const auto pipe = std::make_shared<const env::Environment>(env::loadEnvironment(test::resourcePath("environments/pipe-elbow.json")));
  TipCameraWidget dock(arm);
  dock.resize(480, 400);
  dock.show();
  dock.setEnvironment(pipe);
  // Fed 1 m along the centreline: the tip is 0.12 m into the outlet (the elbow behind it), looking
  // out along it; the outlet's far end is 0.48 m ahead.
  const runtime::ArmSnapshot s = plannedSnapshot(arm, test::resourcePath("environments/pipe-elbow-path.json"), 1.0);
  const QImage img = renderedBy(dock, s);
  ASSERT_FALSE(img.isNull());
  if (qEnvironmentVariableIsSet("CDHM_TEST_IMAGES")) img.save(qEnvironmentVariable("CDHM_TEST_IMAGES") + "/tip-camera-pipe.png");
  ASSERT_EQ(img.size(), QSize(640, 480));
  const model::CameraView& v = dock.view();
  EXPECT_GT(v.forward.y(), 0.99) << "looking along the outlet (+y)";
  // The opening: the outlet's far rim (inner radius) projected into the image.
  const env::Solid* outlet = nullptr;
  for (const env::Solid& solid : pipe->solids)
    if (solid.name == "outlet") outlet = &solid;
  ASSERT_NE(outlet, nullptr);
  QPolygonF opening;
  for (int k = 0; k < 180; ++k) {
    const double a = 2 * std::numbers::pi * k / 180;
    QPointF px;
    ASSERT_TRUE(project(v, arm.camera.fov_deg, img.size(), outlet->to_m + outlet->inner_radius_m * Eigen::Vector3d(std::cos(a), 0, std::sin(a)), px));
    opening << px;
  }
  const QRectF box = opening.boundingRect();
  EXPECT_GT(box.width(), 60.0) << "the opening is a disc of about 100 px across, not a dot";
  // Inside the opening, 3 px in from its rim: nothing (the background); outside it by 3 px: the
  // pipe's inner wall, everywhere in the image.
  auto distanceToRim = [&](const QPointF& p) {
    double best = 1e9;
    for (int k = 0; k < opening.size(); ++k) {
      const QPointF a = opening[k], b = opening[(k + 1) % opening.size()];
      const QPointF ab = b - a;
      const double t = std::clamp(QPointF::dotProduct(p - a, ab) / std::max(1e-12, QPointF::dotProduct(ab, ab)), 0.0, 1.0);
      const QPointF d = p - (a + t * ab);
      best = std::min(best, std::hypot(d.x(), d.y()));
    }
    return best;
  };
  int inside = 0, inside_bg = 0, outside = 0, outside_wall = 0;
  for (int y = 0; y < img.height(); y += 4)
    for (int x = 0; x < img.width(); x += 4) {
      const QPointF p(x + 0.5, y + 0.5);
      const bool in = opening.containsPoint(p, Qt::OddEvenFill);
      if (distanceToRim(p) < 3.0) continue;
      const bool bg = isBackground(img.pixelColor(x, y));
      if (in) {
        ++inside;
        inside_bg += bg;
      } else {
        ++outside;
        outside_wall += !bg;
      }
    }
  ASSERT_GT(inside, 200);
  EXPECT_EQ(inside_bg, inside) << "through the opening nothing is drawn";
  EXPECT_EQ(outside_wall, outside) << "everywhere else the pipe's wall";
  // The wall is lit from the lens: nearer is brighter (the image's edge against the wall near the rim).
  const QColor edge = img.pixelColor(8, img.height() / 2), near_rim = img.pixelColor(int(box.left()) - 6, img.height() / 2);
  EXPECT_GT(edge.lightness(), near_rim.lightness()) << "the wall beside the lens is brighter than the far wall";
}

// A ball 0.5 m ahead of the lens and 0.12 m above its line of sight (the world's up made
// perpendicular to it): upright, it is drawn at the top centre of the image.
std::shared_ptr<const env::Environment> ballAbove(const model::CameraView& upright) {
  env::Environment e;
  e.name = "ball";
  env::Solid ball;
  ball.name = "ball";
  ball.shape = env::Solid::Shape::kSphere;
  ball.center_m = upright.eye + 0.5 * upright.forward + 0.12 * upright.up;
  ball.radius_m = 0.03;
  e.solids.push_back(ball);
  return std::make_shared<const env::Environment>(std::move(e));
}

QPointF centroidOfDrawn(const QImage& img) {
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      if (!isBackground(img.pixelColor(x, y)) && img.pixelColor(x, y) != QColor(Qt::black)) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++n;
      }
  return n > 0 ? QPointF(sx / n, sy / n) : QPointF(-1, -1);
}

// Angle of `p` about the image centre from straight up, clockwise on the screen positive.
double clockwiseFromUp(QPointF p, QSize size) {
  const QPointF d = p - QPointF(size.width() / 2.0, size.height() / 2.0);
  return std::atan2(d.x(), -d.y());
}

TEST(TipCamera, StaysUprightWhileTheTipRollsOnDisplay) {
  REQUIRE_GL_OR_SKIP();
  const model::ArmModel& arm = test::defaultArm();
  TipCameraWidget dock(arm);
  dock.resize(480, 400);
  dock.show();
  // Bends in two planes, one after the other, roll the tip: joints 1–4 yawed, 5–8 pitched, 9–12
  // yawed back, 25° each; scaled from 0 to 1 the tip rolls through some 100°.
  Eigen::VectorXd bend = Eigen::VectorXd::Zero(arm.angles());
  for (int i = 0; i < 12; ++i) bend[i < 4 ? 2 * i : i < 8 ? 2 * i + 1 : 2 * i] = (i < 8 ? 25 : -25) * kDeg;
  const double t_ball = 0.12 / 0.5 / std::tan(0.5 * arm.camera.fov_deg * kDeg);  // its height in half-heights
  double least_roll = 1e9, most_roll = -1e9;
  for (double scale : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    runtime::ArmSnapshot s(arm);
    s.angles_rad = scale * bend;
    s.feed_m = 0.2;
    model::ArmPose pose;
    pose.resize(arm.joints());
    model::forwardKinematics(arm, s.angles_rad, s.feed_m, pose);
    const model::CameraView upright = model::tipCameraView(pose, arm.camera, true);
    least_roll = std::min(least_roll, upright.roll_rad);
    most_roll = std::max(most_roll, upright.roll_rad);
    dock.setEnvironment(ballAbove(upright));
    dock.setUpright(true);
    const QImage up = renderedBy(dock, s);
    if (qEnvironmentVariableIsSet("CDHM_TEST_IMAGES")) up.save(qEnvironmentVariable("CDHM_TEST_IMAGES") + QString("/tip-camera-upright-%1.png").arg(scale));
    const QPointF c = centroidOfDrawn(up);
    EXPECT_NEAR(c.x(), up.width() / 2.0, 2.0) << "scale " << scale << ": the ball straight above the centre";
    EXPECT_NEAR(c.y(), up.height() / 2.0 * (1 - t_ball), 2.0) << "scale " << scale;
    // Not undone: the image rolls with the tip, the ball turned about the centre by the roll,
    // counter-clockwise on the screen for a positive roll.
    dock.setUpright(false);
    const QImage own = dock.cameraImage();
    if (qEnvironmentVariableIsSet("CDHM_TEST_IMAGES")) own.save(qEnvironmentVariable("CDHM_TEST_IMAGES") + QString("/tip-camera-rolled-%1.png").arg(scale));
    const QPointF r = centroidOfDrawn(own);
    EXPECT_NEAR(clockwiseFromUp(r, own.size()), -upright.roll_rad, 0.6 * kDeg) << "scale " << scale;
    // A real camera's frame is that rolled image: turned back by the roll, the ball is where the
    // upright render has it.
    dock.setUpright(true);
    dock.showFrame(own);
    const QPointF back = centroidOfDrawn(dock.cameraImage());
    EXPECT_NEAR(back.x(), c.x(), 2.5) << "scale " << scale;
    EXPECT_NEAR(back.y(), c.y(), 2.5) << "scale " << scale;
  }
  EXPECT_GT(most_roll - least_roll, 80 * kDeg) << "the tip rolled through the poses";
  EXPECT_TRUE(dock.overlayLines().join("\n").contains("undone")) << dock.overlayLines().join("\n").toStdString();
}

TEST(TipCamera, AFileSourcePlaysThroughQtMultimedia) {
  QTemporaryDir dir;
  const QString video = test::makeTestVideo(dir.path(), "0xff20c040");  // green-ish: (32, 192, 64)
  QString error;
  std::unique_ptr<CameraFeed> feed = CameraFeed::open(video, error);
  ASSERT_TRUE(feed) << error.toStdString();
  EXPECT_TRUE(feed->isFile());
  EXPECT_TRUE(feed->description().contains("tip.avi"));
  const model::ArmModel& arm = test::defaultArm();
  TipCameraWidget dock(arm);
  QStringList failures;
  QObject::connect(&dock, &TipCameraWidget::message, [&](const QString& m) { failures << m; });
  CameraFeed* f = feed.get();
  dock.setFeed(std::move(feed));
  runtime::ArmSnapshot s(arm);
  s.feed_m = 0.3;
  dock.showSnapshot(s);
  ASSERT_TRUE(QTest::qWaitFor([&] { return f->framesShown() >= 3; }, 15000)) << failures.join("; ").toStdString();
  const QImage img = dock.cameraImage();
  ASSERT_EQ(img.size(), QSize(320, 240));
  const QColor c = img.pixelColor(160, 120);
  EXPECT_NEAR(c.red(), 32, 12);
  EXPECT_NEAR(c.green(), 192, 12);
  EXPECT_NEAR(c.blue(), 64, 12);
  EXPECT_TRUE(dock.overlayLines().contains("Feed 300 mm"));
  // It loops (a recorded inspection shown over and over): 30 frames at 15 a second last 2 s.
  ASSERT_TRUE(QTest::qWaitFor([&] { return f->framesShown() >= 40; }, 15000)) << failures.join("; ").toStdString();
  EXPECT_TRUE(failures.isEmpty()) << failures.join("; ").toStdString();
}

TEST(TipCamera, ANamedCameraThatIsNotThereIsRefusedNamingIt) {
  QString error;
  EXPECT_EQ(CameraFeed::open("/dev/video-none", error), nullptr);
  EXPECT_TRUE(error.contains("/dev/video-none")) << error.toStdString();
  EXPECT_TRUE(error.contains("cameras found")) << error.toStdString();
}

TEST(TipCamera, RecordingsGetASnapshotASecondWhenTheImageChanges) {
  const model::ArmModel& arm = test::defaultArm();
  TipCameraWidget dock(arm);
  QTemporaryDir dir;
  QString error;
  ASSERT_TRUE(dock.startSnapshots(dir.path(), error)) << error.toStdString();
  runtime::ArmSnapshot s(arm);
  QImage frame(320, 240, QImage::Format_RGB32);
  for (int k = 0; k < 3; ++k) {
    s.t_s = 10.0 + k;
    s.feed_m = 0.1 * k;
    dock.showSnapshot(s);
    frame.fill(QColor(40 * k, 100, 200));
    dock.showFrame(frame);
    ASSERT_TRUE(QTest::qWaitFor([&] { return dock.snapshotsWritten() == k + 1; }, 3000)) << "snapshot " << k + 1;
  }
  QTest::qWait(2500);  // two more seconds and nothing new: no further snapshot
  dock.stopSnapshots();
  EXPECT_EQ(dock.snapshotsWritten(), 3);
  QFile csv(dir.path() + "/camera.csv");
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  const QStringList rows = QString::fromUtf8(csv.readAll()).split('\n', Qt::SkipEmptyParts);
  ASSERT_EQ(rows.size(), 4);
  EXPECT_EQ(rows[0], "t_s,file,source,feed_mm,clearance_mm,roll_deg,upright");
  EXPECT_TRUE(rows[3].startsWith("12.000,camera/000003.jpg,")) << rows[3].toStdString();
  const QImage third(dir.path() + "/camera/000003.jpg");
  ASSERT_FALSE(third.isNull());
  EXPECT_NEAR(third.pixelColor(160, 120).red(), 80, 8);
  // A directory that cannot be made is refused, naming it.
  EXPECT_FALSE(dock.startSnapshots("/proc/no-such/rec", error));
  EXPECT_TRUE(error.contains("/proc/no-such/rec")) << error.toStdString();
}

// Replay: a recording's snapshots are shown by their time, the last one at or before it.
TEST(TipCamera, AReplayShowsTheRecordingsSnapshotsByTheirTime) {
  QTemporaryDir dir;
  ASSERT_TRUE(QDir().mkpath(dir.path() + "/camera"));
  QImage red(320, 240, QImage::Format_RGB32), green(320, 240, QImage::Format_RGB32);
  red.fill(QColor(200, 30, 30));
  green.fill(QColor(30, 200, 30));
  ASSERT_TRUE(red.save(dir.path() + "/camera/000001.jpg"));
  ASSERT_TRUE(green.save(dir.path() + "/camera/000002.jpg"));
  QFile csv(dir.path() + "/camera.csv");
  ASSERT_TRUE(csv.open(QIODevice::WriteOnly));
  csv.write("t_s,file,source,feed_mm,clearance_mm,roll_deg,upright\n10.000,camera/000001.jpg,camera,0.0,,0.0,1\n"
            "11.000,camera/000002.jpg,camera,1.0,,0.0,1\n12.0,camera/0000");  // the last line cut by a kill
  csv.close();
  const model::ArmModel& arm = test::defaultArm();
  TipCameraWidget dock(arm);
  QTemporaryDir none;
  EXPECT_FALSE(dock.showRecorded(none.path())) << "a recording without camera.csv";
  EXPECT_FALSE(dock.showingRecorded());
  ASSERT_TRUE(dock.showRecorded(dir.path()));
  runtime::ArmSnapshot s(arm);
  const auto at = [&](double t) {
    s.t_s = t;
    dock.showSnapshot(s);
    return dock.cameraImage();
  };
  EXPECT_TRUE(at(9.0).isNull()) << "before the first snapshot";
  EXPECT_GT(at(10.5).pixelColor(160, 120).red(), 150);
  EXPECT_GT(at(11.0).pixelColor(160, 120).green(), 150);
  EXPECT_GT(at(30.0).pixelColor(160, 120).green(), 150) << "the cut line is skipped";
  EXPECT_GT(at(10.0).pixelColor(160, 120).red(), 150) << "scrubbed back";
  dock.showFrame(green);  // a live frame meanwhile does not replace the recording's
  EXPECT_GT(dock.cameraImage().pixelColor(160, 120).red(), 150);
  dock.clearRecorded();
  EXPECT_FALSE(dock.showingRecorded());
  EXPECT_TRUE(dock.cameraImage().isNull());
}

}  // namespace
}  // namespace cdhm::widgets
