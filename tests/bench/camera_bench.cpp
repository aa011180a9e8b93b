// The simulated tip camera (widgets/tip_camera_renderer.h): one 640×480 frame of pipe-elbow from
// the tip, on software OpenGL (Mesa llvmpipe) under Xvfb, read back as an image — what the console
// pays per frame while the tip moves (at most 10 a second). OpenGL needs a display: cdhm-bench runs
// offscreen, so this benchmark runs itself again as a child on an Xvfb of its own (QT_QPA_PLATFORM
// xcb) and reports the child's time per frame.

#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QGuiApplication>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <cstdlib>

#include "core/env/environment_file.h"
#include "core/io/path_file.h"
#include "core/planning/tip_following_planner.h"
#include "tests/bench/bench_app.h"
#include "tests/bench/xvfb.h"
#include "tests/support/test_arm.h"
#include "widgets/tip_camera_renderer.h"

namespace {

// In the child, on a display: frames along the pipe's centreline, 50 poses from feed 0 to 1 m.
void renderFrames(benchmark::State& state) {
  cdhm::bench::app();
  const auto& arm = cdhm::test::defaultArm();
  cdhm::widgets::TipCameraRenderer renderer;
  QString why;
  if (!renderer.initialize(why)) {
    state.SkipWithError(why.toStdString().c_str());
    return;
  }
  renderer.setEnvironment(std::make_shared<const cdhm::env::Environment>(
      cdhm::env::loadEnvironment(cdhm::test::resourcePath("environments/pipe-elbow.json"))));
  const cdhm::planning::TipFollowingPlanner planner(
      arm, cdhm::planning::Path(cdhm::io::loadPathFile(cdhm::test::resourcePath("environments/pipe-elbow-path.json"))));
  std::vector<cdhm::model::CameraView> views;
  cdhm::planning::TipFollowingPlan plan;
  plan.resize(arm.joints());
  cdhm::model::ArmPose pose;
  pose.resize(arm.joints());
  for (int k = 0; k < 50; ++k) {
    planner.plan(k / 49.0, plan);
    cdhm::model::forwardKinematics(arm, plan.angles_rad, k / 49.0, pose);
    views.push_back(cdhm::model::tipCameraView(pose, arm.camera, true));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const QImage img = renderer.render(views[k++ % views.size()], arm.camera, QSize(640, 480));
    benchmark::DoNotOptimize(img.constBits());
  }
}

void BM_TipCameraRender(benchmark::State& state) {
  cdhm::bench::app();
  double seconds_per_frame = 0;
  for (auto _ : state) {
    QProcess server;
    const QString display = cdhm::bench::startXvfb(server);
    if (display.isEmpty()) {
      state.SkipWithError("Xvfb is not installed (scripts/setup.sh installs it)");
      return;
    }
    QProcess child;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("DISPLAY", display);
    env.insert("QT_QPA_PLATFORM", "xcb");
    env.insert("CDHM_BENCH_CAMERA_CHILD", "1");
    child.setProcessEnvironment(env);
    child.start(QCoreApplication::applicationFilePath(), {"--benchmark_filter=^BM_TipCameraRenderOnDisplay$", "--benchmark_format=json"});
    const bool finished = child.waitForFinished(120000);
    const QByteArray out = child.readAllStandardOutput();
    server.terminate();
    server.waitForFinished(5000);
    const QJsonArray runs = QJsonDocument::fromJson(out).object().value("benchmarks").toArray();
    if (!finished || runs.isEmpty() || runs[0].toObject().contains("error_message")) {
      state.SkipWithError(("the child on Xvfb gave no figure: " +
                           (runs.isEmpty() ? QString::fromUtf8(child.readAllStandardError()) : runs[0].toObject().value("error_message").toString()))
                              .toStdString()
                              .c_str());
      return;
    }
    const QJsonObject r = runs[0].toObject();
    const QString unit = r.value("time_unit").toString();
    const double scale = unit == "ns" ? 1e-9 : unit == "us" ? 1e-6 : unit == "ms" ? 1e-3 : 1.0;
    seconds_per_frame = r.value("real_time").toDouble() * scale;
    state.SetIterationTime(seconds_per_frame);
  }
  state.counters["frames_per_s_at_one_core"] = seconds_per_frame > 0 ? 1.0 / seconds_per_frame : 0;
}
// The child (CDHM_BENCH_CAMERA_CHILD set, on the display) has the frame loop; the parent one run
// that starts it.
const bool g_registered = [] {
  if (std::getenv("CDHM_BENCH_CAMERA_CHILD"))
    benchmark::RegisterBenchmark("BM_TipCameraRenderOnDisplay", renderFrames)->Unit(benchmark::kMillisecond);
  else
    benchmark::RegisterBenchmark("BM_TipCameraRender", BM_TipCameraRender)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
