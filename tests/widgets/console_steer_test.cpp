// Steering live from the keyboard and a gamepad in the console (issue 15), offscreen: the real
// MainWindow on a real Session (simulated arm, the control thread in real time). Nothing moves
// without the dead-man; held, the keys (or the pad's triggers and stick) feed and turn the simulated
// arm; let go, the feed brakes to rest; Esc is E-STOP and ends steering for good; a gamepad that
// disconnects holds the arm. The gamepad is SDL's virtual joystick: no hardware.

#include <gtest/gtest.h>

#include <SDL.h>

#include <signal.h>

#include <QApplication>
#include <QComboBox>
#include <QDialog>
#include <QKeySequenceEdit>
#include <QTimer>
#include <QLabel>
#include <QLineEdit>
#include <QTest>
#include <array>
#include <numbers>

#include "core/sim/simulated_arm_factory.h"
#include "main_window.h"
#include "tests/support/console_window.h"
#include "tests/support/qt_wait.h"
#include "tests/support/test_arm.h"
#include "widgets/gamepad_input.h"
#include "widgets/steering_keys.h"
#include "widgets/steering_panel.h"
#include "widgets/trajectory_panel.h"
#include "core/io/path_file.h"

#include <QTemporaryDir>

namespace cdhm::console {
namespace {

using test::waitFor;

struct Console : test::ConsoleWindow {
  Console() : ConsoleWindow(test::defaultArm(), sim::simulatedArmFactory()) { start(); }
  widgets::SteeringPanel* panel() const { return window.steeringPanel(); }
  const runtime::ArmSnapshot::SteerState& steer() const { return snap().steer; }
  void press(Qt::Key k) { QTest::keyPress(&window, k); }
  void release(Qt::Key k) { QTest::keyRelease(&window, k); }
};

TEST(ConsoleSteering, TheKeyboardSteersTheSimulatedArmOnlyWhileTheDeadManIsHeld) {
  Console c;
  c.enableAndStart();
  c.click("steerBegin");
  ASSERT_TRUE(waitFor([&] { return c.steer().active; }, 5)) << c.steer().refusal.data();
  EXPECT_TRUE(c.panel()->keys()->armed());
  QLabel* status = c.window.findChild<QLabel*>("steerStatus");
  ASSERT_NE(status, nullptr);
  EXPECT_TRUE(status->text().contains("released")) << status->text().toStdString();

  // W alone: nothing moves.
  c.press(Qt::Key_W);
  EXPECT_EQ(c.panel()->input().feed_m_s, 0.0);
  QTest::qWait(500);
  EXPECT_EQ(c.steer().feed_speed_m_s, 0.0);
  EXPECT_EQ(c.steer().feed_ref_m, c.steer().feed_begin_m);
  c.release(Qt::Key_W);

  // Space held, then W and A: the input changes in the key's own call (the control thread takes
  // it at its next cycle: MotionSources.SteeringFollowsTheInput… counts that in cycles).
  c.press(Qt::Key_Space);
  EXPECT_TRUE(status->text().contains("HELD")) << status->text().toStdString();
  c.press(Qt::Key_W);
  EXPECT_NEAR(c.panel()->input().feed_m_s, 0.02, 1e-12);
  c.press(Qt::Key_A);
  EXPECT_GT(c.panel()->input().yaw_rad_per_m, 0.0);
  ASSERT_TRUE(waitFor([&] { return c.steer().feed_ref_m > c.steer().feed_begin_m + 0.03; }, 10))
      << "feed " << c.steer().feed_ref_m;
  EXPECT_NEAR(c.steer().applied.yaw_rad_per_m, c.panel()->input().yaw_rad_per_m, 1e-12);
  EXPECT_GT(c.steer().grown_m, 0.02);
  EXPECT_GT(c.snap().desired_rad.cwiseAbs().maxCoeff(), 0.1 * std::numbers::pi / 180);  // the tip turned

  // Space let go with W still down: the feed brakes to rest and stays there.
  c.release(Qt::Key_Space);
  EXPECT_EQ(c.panel()->input().feed_m_s, 0.0);
  ASSERT_TRUE(waitFor([&] { return c.steer().feed_speed_m_s == 0.0; }, 2));
  const double rest = c.steer().feed_ref_m;
  QTest::qWait(600);
  EXPECT_EQ(c.steer().feed_ref_m, rest);
  EXPECT_FALSE(c.steer().input_timed_out);
  c.release(Qt::Key_W);
  c.release(Qt::Key_A);

  // Esc is E-STOP whatever is held; steering ends and the keys are given back.
  c.press(Qt::Key_Space);
  c.press(Qt::Key_W);
  QTest::qWait(300);
  QTest::keyClick(&c.window, Qt::Key_Escape);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kEStopped; }, 2));
  ASSERT_TRUE(waitFor([&] { return !c.steer().active; }, 2));
  EXPECT_STREQ(c.steer().end_cause.data(), "E-STOP");
  EXPECT_FALSE(c.panel()->keys()->armed());
  c.release(Qt::Key_W);
  c.release(Qt::Key_Space);
}

// Steering ended (an E-STOP) with keys still held: their auto-repeat and release go to nobody
// until they are let go, not into whatever widget has the focus then; a new press afterwards does.
TEST(ConsoleSteering, KeysHeldWhenSteeringEndsAreSwallowedUntilReleased) {
  widgets::SteeringKeys keys;
  QLineEdit edit;
  edit.show();
  edit.setFocus();
  auto send = [&](QEvent::Type type, int key, const QString& text, bool repeat) {
    QKeyEvent e(type, key, Qt::NoModifier, text, repeat);
    QApplication::sendEvent(&edit, &e);
  };
  keys.setArmed(true);
  send(QEvent::KeyPress, Qt::Key_Space, " ", false);
  send(QEvent::KeyPress, Qt::Key_W, "w", false);
  EXPECT_TRUE(keys.deadMan());
  keys.setArmed(false);  // steering ended with Space and W down
  EXPECT_EQ(keys.held(), 0) << "nothing steers once disarmed";
  for (int k = 0; k < 5; ++k) send(QEvent::KeyPress, Qt::Key_W, "w", true);  // W's auto-repeat
  send(QEvent::KeyRelease, Qt::Key_W, "w", false);
  send(QEvent::KeyPress, Qt::Key_Space, " ", true);
  send(QEvent::KeyRelease, Qt::Key_Space, " ", false);
  EXPECT_EQ(edit.text(), QString()) << "the held keys did not type into the focused field";
  send(QEvent::KeyPress, Qt::Key_W, "w", false);  // a new press, once let go, is the field's again
  EXPECT_EQ(edit.text(), QString("w"));
}

TEST(ConsoleSteering, BeginIsOfferedOnlyWhileRunningAndEndReleasesFirst) {
  Console c;
  auto* begin = c.button("steerBegin");
  auto* end = c.button("steerEnd");
  ASSERT_NE(begin, nullptr);
  ASSERT_NE(end, nullptr);
  QTest::qWait(300);
  EXPECT_FALSE(begin->isEnabled());
  EXPECT_TRUE(c.panel()->stateText().contains("not running")) << c.panel()->stateText().toStdString();
  c.enableAndStart();
  ASSERT_TRUE(waitFor([&] { return begin->isEnabled(); }, 5));
  c.click("steerBegin");
  ASSERT_TRUE(waitFor([&] { return end->isEnabled(); }, 5));
  c.press(Qt::Key_Space);
  c.press(Qt::Key_W);
  ASSERT_TRUE(waitFor([&] { return c.steer().feed_speed_m_s > 0.019; }, 5));
  // End while feeding: the keys are let go, the feed brakes, steering ends at rest.
  c.click("steerEnd");
  ASSERT_TRUE(waitFor([&] { return !c.steer().active; }, 3));
  EXPECT_EQ(c.steer().feed_speed_m_s, 0.0);
  EXPECT_STREQ(c.steer().end_cause.data(), "operator: end");
  EXPECT_FALSE(c.panel()->keys()->armed());
  c.release(Qt::Key_W);
  c.release(Qt::Key_Space);
  EXPECT_EQ(c.snap().state, runtime::State::kRunning);
}

TEST(ConsoleSteering, TheSteeredPathIsSavedAndRepeatedAsAPlannedPath) {
  Console c;
  c.enableAndStart();
  c.click("steerBegin");
  ASSERT_TRUE(waitFor([&] { return c.steer().active; }, 5));
  c.press(Qt::Key_Space);
  c.press(Qt::Key_W);
  c.press(Qt::Key_A);
  ASSERT_TRUE(waitFor([&] { return c.steer().grown_m > 0.03; }, 10));
  c.release(Qt::Key_A);
  c.release(Qt::Key_W);
  c.release(Qt::Key_Space);
  c.click("steerEnd");
  ASSERT_TRUE(waitFor([&] { return !c.steer().active; }, 3));
  // Saved: a path file with the leader's points, on the feed axis at its start.
  const planning::PathSpec steered = c.panel()->steeredPath();
  ASSERT_EQ(steered.waypoints_m.size(), static_cast<size_t>(runtime::ArmSnapshot::SteerState::kLeaderPoints));
  QTemporaryDir dir;
  const QString file = dir.path() + "/steered.json";
  ASSERT_TRUE(c.panel()->saveSteeredPath(file));
  const planning::PathSpec loaded = io::loadPathFile(file.toStdString());
  EXPECT_EQ(loaded.waypoints_m.size(), steered.waypoints_m.size());
  EXPECT_NEAR(loaded.waypoints_m.front().y(), 0.0, 1e-12);
  EXPECT_GT(loaded.waypoints_m.back().y(), 0.0);  // it turned toward +y
  // Repeat: the Trajectory panel has it, checked and ready to trace (and to reverse out).
  c.click("steerRepeat");
  widgets::TrajectoryPanel* trajectory = c.window.trajectoryPanel();
  EXPECT_EQ(trajectory->waypointCount(), runtime::ArmSnapshot::SteerState::kLeaderPoints);
  ASSERT_TRUE(waitFor([&] { return c.snap().path.loaded; }, 5)) << trajectory->statusText().toStdString();
}

TEST(ConsoleSteering, TheKeysAreChangedTogetherCheckedAndKeptInTheSettings) {
  using K = widgets::SteeringKeys;
  std::array<int, K::kActions> keys{};
  for (int a = 0; a < K::kActions; ++a) keys[static_cast<size_t>(a)] = K::defaultKey(static_cast<K::Action>(a));
  {
    Console c;
    // Refused whole: Esc, and one key for two actions.
    auto bad = keys;
    bad[K::kActDeadMan] = Qt::Key_Escape;
    EXPECT_FALSE(c.panel()->setKeys(bad));
    bad = keys;
    bad[K::kActIn] = Qt::Key_S;  // the feed-back key
    EXPECT_FALSE(c.panel()->setKeys(bad));
    EXPECT_EQ(c.panel()->keys()->key(K::kActIn), Qt::Key_W);
    // G is the dead-man and I feeds in from now on.
    auto good = keys;
    good[K::kActDeadMan] = Qt::Key_G;
    good[K::kActIn] = Qt::Key_I;
    ASSERT_TRUE(c.panel()->setKeys(good));
    c.enableAndStart();
    c.click("steerBegin");
    ASSERT_TRUE(waitFor([&] { return c.steer().active; }, 5));
    c.press(Qt::Key_Space);
    c.press(Qt::Key_I);
    EXPECT_EQ(c.panel()->input().feed_m_s, 0.0);  // Space is no longer the dead-man
    c.press(Qt::Key_G);
    EXPECT_NEAR(c.panel()->input().feed_m_s, 0.02, 1e-12);
    c.release(Qt::Key_G);
    c.release(Qt::Key_I);
    c.release(Qt::Key_Space);
    EXPECT_EQ(c.panel()->input().feed_m_s, 0.0);
  }
  // A console started later has them (the settings), and the defaults come back when asked.
  {
    Console c;
    EXPECT_EQ(c.panel()->keys()->key(K::kActDeadMan), Qt::Key_G);
    EXPECT_EQ(c.panel()->keys()->key(K::kActIn), Qt::Key_I);
    EXPECT_TRUE(c.panel()->setKeys(keys));
  }
}

TEST(ConsoleSteering, EscInTheKeysDialogIsEStopNotAKey) {
  Console c;
  c.enableAndStart();
  bool pressed = false;
  // Once the dialog is up: Esc in the dead-man's key editor, then close the dialog.
  QTimer::singleShot(500, [&] {
    QWidget* dialog = QApplication::activeModalWidget();
    ASSERT_NE(dialog, nullptr);
    auto* edit = dialog->findChild<QKeySequenceEdit*>("key_deadman");
    ASSERT_NE(edit, nullptr);
    edit->setFocus();
    QTest::keyClick(edit, Qt::Key_Escape);
    pressed = true;
    EXPECT_NE(edit->keySequence(), QKeySequence(Qt::Key_Escape)) << "Esc was recorded as a key";
    QTimer::singleShot(300, dialog, [dialog] { static_cast<QDialog*>(dialog)->reject(); });
  });
  c.click("steerKeys");
  EXPECT_TRUE(pressed);
  ASSERT_TRUE(waitFor([&] { return c.snap().state == runtime::State::kEStopped; }, 2)) << "Esc in the dialog did not E-STOP";
  EXPECT_EQ(c.panel()->keys()->key(widgets::SteeringKeys::kActDeadMan), Qt::Key_Space);
}

TEST(ConsoleSteering, CartesianJogFromTheKeysMovesTheTipSidewaysAndModesChangeAtRest) {
  Console c;
  c.enableAndStart();
  auto* mode = c.window.findChild<QComboBox*>("steerMode");
  ASSERT_NE(mode, nullptr);
  mode->setCurrentIndex(static_cast<int>(runtime::ArmSnapshot::SteerState::Mode::kJog));
  c.click("steerBegin");
  ASSERT_TRUE(waitFor([&] { return c.steer().active; }, 5)) << c.steer().refusal.data();
  EXPECT_EQ(c.steer().mode, runtime::ArmSnapshot::SteerState::Mode::kJog);
  ASSERT_TRUE(waitFor([&] { return c.steer().tip_m.x() > 1.0; }, 2));  // published
  const Eigen::Vector3d start = c.steer().tip_m;
  // Space and A: the tip toward +y at the jog speed (20 mm/s), the feed stays.
  c.press(Qt::Key_Space);
  c.press(Qt::Key_A);
  EXPECT_NEAR(c.panel()->input().yaw_rad_per_m, 0.02, 1e-12);  // y speed, in the jog's axes
  ASSERT_TRUE(waitFor([&] { return c.steer().tip_m.y() > start.y() + 0.01; }, 5));
  c.release(Qt::Key_A);
  c.release(Qt::Key_Space);
  ASSERT_TRUE(waitFor([&] { return !c.steer().moving; }, 2));
  const Eigen::Vector3d moved = c.steer().tip_m - start;
  EXPECT_LT(std::abs(moved.x()) + std::abs(moved.z()), 0.05 * moved.y());
  // At rest: follow the leader from this shape.
  mode->setCurrentIndex(static_cast<int>(runtime::ArmSnapshot::SteerState::Mode::kFollow));
  ASSERT_TRUE(waitFor([&] { return c.steer().mode == runtime::ArmSnapshot::SteerState::Mode::kFollow; }, 2));
  EXPECT_TRUE(c.steer().active);
}

TEST(ConsoleSteering, TheGamepadLeavesSigtermAndSigintToTheProcess) {
  // SDL installs its own SIGINT/SIGTERM handlers unless told not to: the console would not end on
  // kill. Found under Xvfb (kill did nothing); the dispositions must be as they were.
  struct sigaction term_before {}, int_before {}, term_after {}, int_after {};
  ASSERT_EQ(sigaction(SIGTERM, nullptr, &term_before), 0);
  ASSERT_EQ(sigaction(SIGINT, nullptr, &int_before), 0);
  {
    widgets::GamepadInput pad;
    ASSERT_TRUE(pad.available());
    ASSERT_EQ(sigaction(SIGTERM, nullptr, &term_after), 0);
    ASSERT_EQ(sigaction(SIGINT, nullptr, &int_after), 0);
  }
  EXPECT_EQ(term_after.sa_handler, term_before.sa_handler);
  EXPECT_EQ(int_after.sa_handler, int_before.sa_handler);
}

TEST(ConsoleSteering, AVirtualGamepadSteersTheSimulatedArmAndItsDisconnectHoldsIt) {
  ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER), 0) << SDL_GetError();
  {
    Console c;
    widgets::GamepadInput* pad = c.panel()->gamepad();
    ASSERT_TRUE(pad->available());
    EXPECT_FALSE(pad->connected());
    c.enableAndStart();
    c.click("steerBegin");
    ASSERT_TRUE(waitFor([&] { return c.steer().active; }, 5));
    // Plugged in while steering (hot-plug): SDL maps a virtual controller as a gamepad.
    SDL_VirtualJoystickDesc desc{};
    desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    desc.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
    desc.naxes = SDL_CONTROLLER_AXIS_MAX;
    desc.nbuttons = SDL_CONTROLLER_BUTTON_MAX;
    desc.name = "cdhm virtual pad";
    const int index = SDL_JoystickAttachVirtualEx(&desc);
    ASSERT_GE(index, 0) << SDL_GetError();
    SDL_Joystick* joystick = SDL_JoystickOpen(index);
    ASSERT_NE(joystick, nullptr) << SDL_GetError();
    ASSERT_TRUE(waitFor([&] { return pad->connected(); }, 2));
    EXPECT_EQ(pad->name(), "cdhm virtual pad");
    QLabel* status = c.window.findChild<QLabel*>("steerStatus");
    EXPECT_TRUE(status->text().contains("cdhm virtual pad")) << status->text().toStdString();

    // The trigger without the dead-man: nothing.
    SDL_JoystickSetVirtualAxis(joystick, SDL_CONTROLLER_AXIS_TRIGGERRIGHT, 32767);
    QTest::qWait(400);
    EXPECT_EQ(c.steer().feed_speed_m_s, 0.0);
    // RB held: the right trigger feeds in at the panel's speed, the stick pushed left turns the tip
    // toward +y at the panel's curvature.
    SDL_JoystickSetVirtualButton(joystick, SDL_CONTROLLER_BUTTON_RIGHTSHOULDER, 1);
    SDL_JoystickSetVirtualAxis(joystick, SDL_CONTROLLER_AXIS_LEFTX, -32768);
    ASSERT_TRUE(waitFor([&] { return c.steer().feed_ref_m > c.steer().feed_begin_m + 0.02; }, 10))
        << "feed " << c.steer().feed_ref_m;
    EXPECT_TRUE(pad->deadMan());
    EXPECT_NEAR(c.steer().feed_speed_m_s, 0.02, 1e-9);
    EXPECT_NEAR(c.steer().applied.yaw_rad_per_m, 90 * std::numbers::pi / 180, 1e-9);
    EXPECT_NEAR(c.steer().applied.pitch_rad_per_m, 0.0, 1e-9);
    EXPECT_TRUE(status->text().contains("HELD")) << status->text().toStdString();
    EXPECT_GT(c.snap().desired_rad.cwiseAbs().maxCoeff(), 0.1 * std::numbers::pi / 180);

    // Unplugged with the dead-man held: released at once, the feed brakes to rest and holds.
    SDL_JoystickClose(joystick);
    ASSERT_EQ(SDL_JoystickDetachVirtual(index), 0) << SDL_GetError();
    ASSERT_TRUE(waitFor([&] { return !pad->connected(); }, 2));
    EXPECT_EQ(c.panel()->input().feed_m_s, 0.0);
    ASSERT_TRUE(waitFor([&] { return c.steer().feed_speed_m_s == 0.0; }, 2));
    const double rest = c.steer().feed_ref_m;
    QTest::qWait(500);
    EXPECT_EQ(c.steer().feed_ref_m, rest);
    EXPECT_TRUE(c.steer().active);  // still steering, at rest: another input can go on
    EXPECT_FALSE(c.steer().input_timed_out);  // released by the panel, not by the watchdog
  }
  SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
}

}  // namespace
}  // namespace cdhm::console
