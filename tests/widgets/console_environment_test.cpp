// The console in an environment (issue 16), offscreen: the real MainWindow on a real Session with
// the cluttered cell. The snapshot carries the measured body's clearance and the view says it; a
// joint target that would swing the links into the left post is held at the margin by the virtual
// fixture, told in the event log; a target away from the post is taken again.

#include <gtest/gtest.h>

#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <numbers>

#include "core/env/environment_file.h"
#include "core/io/mcap.h"
#include "core/sim/simulated_arm_factory.h"
#include "main_window.h"
#include "tests/support/console_window.h"
#include "tests/support/qt_wait.h"
#include "tests/support/test_arm.h"
#include "widgets/event_log_widget.h"
#include "widgets/trajectory_panel.h"
#include "widgets/camera_feed.h"
#include "widgets/tip_camera_widget.h"
#include "tests/support/test_video.h"
#include "replay_mode.h"

#include <QFile>
#include <QTemporaryDir>

namespace cdhm::console {
namespace {

using test::waitFor;

TEST(ConsoleEnvironment, TheFixtureHoldsAJointTargetAtThePostsMarginAndLetsTheArmBackAway) {
  const auto env = std::make_shared<const env::Environment>(
      env::loadEnvironment(test::resourcePath("environments/cluttered-cell.json")));
  test::ConsoleWindow c(test::defaultArm(), sim::simulatedArmFactory(env));
  c.session.setEnvironment(env);
  c.start();
  c.enableAndStart();
  ASSERT_TRUE(waitFor([&] { return c.snap().clearance.valid; }, 5));
  // The straight arm: the left post's 130 mm is the nearest.
  EXPECT_NEAR(c.snap().clearance.now.distance_m, 0.22 - 0.05 - 0.04, 0.003);
  QLabel* label = c.window.findChild<QLabel*>("clearanceLabel");
  if (label) {  // the GL view is there (not where OpenGL is unavailable)
    ASSERT_TRUE(waitFor([&] { return label->text().contains("left post"); }, 5)) << label->text().toStdString();
  }

  Eigen::VectorXd targets = Eigen::VectorXd::Zero(test::defaultArm().angles());
  targets[0] = 10 * std::numbers::pi / 180;  // joint 1 α: links 9–10 would go through the post
  c.session.setTargets(targets);
  ASSERT_TRUE(waitFor([&] { return c.snap().clearance.fixture_holding; }, 15));
  EXPECT_EQ(c.snap().clearance.fixture_stops, 1u);
  EXPECT_EQ(c.snap().state, runtime::State::kRunning);  // held under control, not stopped
  QTest::qWait(2000);  // settled at the margin
  EXPECT_GE(c.snap().clearance.now.distance_m, c.snap().clearance.margin_m - 0.0015);
  EXPECT_LT(c.snap().angles_rad[0], 6 * std::numbers::pi / 180);
  const QStringList log = c.window.eventLog()->entries();
  EXPECT_TRUE(log.filter("virtual fixture: link 9 would come within").size() == 1) << log.join("\n").toStdString();
  if (label) {
    EXPECT_TRUE(label->text().contains("virtual fixture")) << label->text().toStdString();
  }

  // Backing away is taken at once.
  targets[0] = 0;
  c.session.setTargets(targets);
  ASSERT_TRUE(waitFor([&] { return !c.snap().clearance.fixture_holding && c.snap().angles_rad[0] < 1 * std::numbers::pi / 180; }, 15));
  EXPECT_GT(c.snap().clearance.now.distance_m, 0.1);
}

TEST(ConsoleEnvironment, TheTrajectoryPanelRefusesAPathIntoASolidNamingWhereThePartAndTheSolid) {
  auto env = std::make_shared<env::Environment>(env::loadEnvironment(test::resourcePath("environments/cluttered-cell.json")));
  env->name = "cell";
  test::ConsoleWindow c(test::defaultArm(), sim::simulatedArmFactory(env));
  c.session.setEnvironment(env);
  widgets::TrajectoryPanel* panel = c.window.trajectoryPanel();
  // Straight on from the tip for 0.5 m: clear of every solid of the cell, so checked and taken.
  planning::PathSpec into;
  for (int k = 0; k <= 25; ++k) into.waypoints_m.emplace_back(2.0 + 0.02 * k, 0, 0);
  EXPECT_TRUE(panel->loadSpec(into)) << panel->statusText().toStdString();
  // With a post planted in its way, the same path is refused before motion.
  auto planted = std::make_shared<env::Environment>(*env);
  env::Solid post;
  post.name = "planted post";
  post.shape = env::Solid::Shape::kCylinder;
  post.from_m = {2.4, 0, -0.3};
  post.to_m = {2.4, 0, 0.3};
  post.radius_m = 0.05;
  planted->solids.push_back(post);
  c.session.setEnvironment(planted);
  EXPECT_FALSE(panel->loadSpec(into));
  const QString status = panel->statusText();
  EXPECT_TRUE(status.contains("link 12 comes within")) << status.toStdString();
  EXPECT_TRUE(status.contains("of planted post")) << status.toStdString();
  EXPECT_TRUE(status.contains("s = 0.")) << status.toStdString();
}

// The tip camera in the console: a real camera's frames (here a file, as --camera plays it) with
// the pipe's clearance in its overlay, and a recording started from the console gets its snapshots.
TEST(ConsoleEnvironment, ARecordingGetsTheTipCamerasSnapshotsWithTheClearance) {
  const auto env = std::make_shared<const env::Environment>(env::loadEnvironment(test::resourcePath("environments/pipe-elbow.json")));
  test::ConsoleWindow c(test::defaultArm(), sim::simulatedArmFactory(env));
  c.session.setEnvironment(env);
  QTemporaryDir dir;
  QString error;
  std::unique_ptr<widgets::CameraFeed> feed = widgets::CameraFeed::open(test::makeTestVideo(dir.path(), "0xff808080"), error);
  ASSERT_TRUE(feed) << error.toStdString();
  widgets::TipCameraWidget* camera = c.window.tipCamera();
  ASSERT_NE(camera, nullptr);
  c.window.setCameraFeed(std::move(feed));
  c.start();
  c.enableAndStart();
  ASSERT_TRUE(waitFor([&] { return !camera->cameraImage().isNull(); }, 15));
  ASSERT_TRUE(waitFor([&] { return camera->overlayLines().join("\n").contains("to inlet"); }, 10)) << camera->overlayLines().join("\n").toStdString();
  std::string rec_error;
  const std::string rec = (dir.path() + "/rec").toStdString();
  ASSERT_TRUE(c.session.startRecording(rec, rec_error)) << rec_error;
  ASSERT_TRUE(waitFor([&] { return camera->snapshotsWritten() >= 2; }, 10));
  c.session.stopRecording();
  QFile csv(dir.path() + "/rec/camera.csv");
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  const QStringList rows = QString::fromUtf8(csv.readAll()).split('\n', Qt::SkipEmptyParts);
  ASSERT_GE(rows.size(), 3);
  const QStringList first = rows[1].split(',');
  ASSERT_EQ(first.size(), 7) << rows[1].toStdString();
  EXPECT_EQ(first[1], "camera/000001.jpg");
  EXPECT_EQ(first[2], "camera");
  EXPECT_FALSE(first[4].isEmpty()) << "the clearance at the snapshot";
  EXPECT_TRUE(QFile::exists(dir.path() + "/rec/camera/000002.jpg"));
  EXPECT_TRUE(QFile::exists(dir.path() + "/rec/telemetry.csv")) << "the camera's files beside the recording's own";
  EXPECT_EQ(c.window.eventLog()->entries().filter("Tip camera:").size(), 1) << c.window.eventLog()->entries().join("\n").toStdString();
  // The same snapshots, every one, on the MCAP file's /arm/camera (foxglove.CompressedImage).
  const io::mcap::File mcap = io::mcap::readFile(rec + "/recording.mcap");
  const io::mcap::Channel* images = mcap.channel("/arm/camera");
  ASSERT_NE(images, nullptr);
  EXPECT_EQ(mcap.schemas.at(images->schema_id).name, "foxglove.CompressedImage");
  int image_messages = 0;
  for (const io::mcap::Message& m : mcap.messages) {
    if (m.channel_id != images->id) continue;
    ++image_messages;
    const QJsonObject o = QJsonDocument::fromJson(QByteArray::fromStdString(m.data)).object();
    EXPECT_EQ(o["format"].toString(), "jpeg");
    EXPECT_EQ(o["frame_id"].toString(), "tip_camera");
    const QImage jpeg = QImage::fromData(QByteArray::fromBase64(o["data"].toString().toLatin1()), "JPEG");
    EXPECT_FALSE(jpeg.isNull());
  }
  EXPECT_EQ(image_messages, camera->snapshotsWritten());
  EXPECT_EQ(image_messages, rows.size() - 1);  // camera.csv's rows under its header
  // Replayed, the dock shows the recording's snapshots; back to the live arm, the live camera.
  QString replay_error;
  ASSERT_TRUE(c.window.replay()->open(dir.path() + "/rec", replay_error)) << replay_error.toStdString();
  EXPECT_TRUE(camera->showingRecorded());
  ASSERT_TRUE(waitFor([&] { return !camera->cameraImage().isNull(); }, 5));
  c.window.replay()->backToLive();
  EXPECT_FALSE(camera->showingRecorded());
  ASSERT_TRUE(waitFor([&] { return !camera->cameraImage().isNull(); }, 10)) << "the file camera again";
}

}  // namespace
}  // namespace cdhm::console
