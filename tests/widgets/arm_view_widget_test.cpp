// The 3D view: a placeholder with the reason where GL is unavailable; real pixels under Xvfb.

#include "widgets/arm_view_widget.h"

#include <gtest/gtest.h>

#include <QTest>

#include <QGuiApplication>
#include <QLabel>
#include <numbers>

#include "tests/support/test_arm.h"

namespace cdhm::widgets {
namespace {

TEST(ArmViewWidget, FallsBackToAPlaceholderOffscreen) {
  if (QGuiApplication::platformName() != "offscreen") GTEST_SKIP() << "runs on the offscreen platform";
  const QString reason = ArmViewWidget::unavailableReason();
  EXPECT_TRUE(reason.contains("offscreen")) << reason.toStdString();
  ArmViewWidget* view = nullptr;
  std::unique_ptr<QWidget> w(ArmViewWidget::create(test::defaultArm(), nullptr, &view));
  EXPECT_EQ(view, nullptr);
  auto* label = qobject_cast<QLabel*>(w.get());
  ASSERT_NE(label, nullptr);
  EXPECT_EQ(label->text(), reason);
  w->show();
  w->grab();  // paints without crashing
}

TEST(ArmViewWidget, SceneColoursCablesByElongation) {
  const auto& arm = test::defaultArm();
  ArmScene scene(arm);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(arm.angles()), eps = Eigen::VectorXd::Zero(arm.cables());
  eps[0] = 0.01;  // over-stretched
  scene.update(q, q, 0.0, eps, 0.002, 0);
  EXPECT_FALSE(scene.triangles().empty());
  EXPECT_FALSE(scene.lines().empty());
  const QColor red = elongationColor(0.01, 0, 0.002);
  bool found = false;
  for (const SceneVertex& v : scene.lines())
    if (std::abs(v.r - red.redF()) < 1e-6 && std::abs(v.g - red.greenF()) < 1e-6 && std::abs(v.b - red.blueF()) < 1e-6) found = true;
  EXPECT_TRUE(found) << "cable 1 drawn in the over-stretched colour";
  EXPECT_EQ(scene.jointCenters().size(), 12u);
}

TEST(ArmViewWidget, RendersTheArmOnDisplay) {
  const QString reason = ArmViewWidget::unavailableReason();
  // Under xvfb-run (ctest's widgets.gl_renders_under_xvfb) GL must work: a skip there is a failure.
  if (!reason.isEmpty() && qEnvironmentVariableIsSet("CDHM_REQUIRE_GL")) FAIL() << reason.toStdString();
  if (!reason.isEmpty()) GTEST_SKIP() << reason.toStdString();
  const auto& arm = test::defaultArm();
  ArmViewWidget view(arm);
  view.resize(640, 480);
  view.show();
  runtime::ArmSnapshot s(arm);
  s.angles_rad[0] = 10 * std::numbers::pi / 180;
  view.showSnapshot(s);
  // The view's GL window renders once it is exposed.
  QImage img;
  EXPECT_TRUE(QTest::qWaitFor([&] { return !(img = view.grabFramebuffer()).isNull(); }, 5000));
  ASSERT_FALSE(img.isNull());
  EXPECT_GT(view.framesRendered(), 0u);
  // Count pixels that differ from the background clear colour.
  const QColor background = img.pixelColor(2, 2);
  int drawn = 0;
  for (int y = 0; y < img.height(); y += 2)
    for (int x = 0; x < img.width(); x += 2)
      if (img.pixelColor(x, y) != background) ++drawn;
  EXPECT_GT(drawn, 2000) << "the arm, cables and grid cover a visible part of the view";
}

}  // namespace
}  // namespace cdhm::widgets
