// The connection dialog (Arm → Connect to CAN arm…) on its own, and reached from the real
// MainWindow with an ArmConnection: fields, defaults, validation, language, and a refused spec that
// leaves the simulated arm running. Nothing here opens a CAN interface (console_can_test does, under
// the virtualcan lock).

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QElapsedTimer>
#include <QMenu>
#include <QPushButton>
#include <QCheckBox>
#include <QSignalSpy>
#include <QTest>
#include <functional>

#include "arm_connection.h"
#include "language.h"
#include "main_window.h"
#include "tests/support/qt_wait.h"
#include "tests/support/form_labels.h"
#include "tests/support/test_arm.h"
#include "widgets/connection_dialog.h"
#include "widgets/event_log_widget.h"
#include "core/sim/simulated_arm_factory.h"

namespace cdhm::widgets {
namespace {

const QStringList kBuses{"can0", "can1", "can2", "can3"};

TEST(ConnectionDialog, EveryFieldHasALabel) {
  ConnectionDialog d(kBuses, {"virtualcan", "socketcan"});
  EXPECT_EQ(test::formLabels(&d), (QStringList{"Plugin", "Interfaces", "Connect timeout", "CAN log", "Feed"}));
}

TEST(ConnectionDialog, OffersThePluginsWithTheArmFilesInterfacesAndVirtualcansTwoChannels) {
  ConnectionDialog d(kBuses, {"virtualcan", "peakcan", "socketcan"});
  auto* plugins = d.findChild<QComboBox*>("plugin");
  ASSERT_NE(plugins, nullptr);
  ASSERT_EQ(plugins->count(), 3);
  EXPECT_EQ(plugins->itemData(0).toString(), "socketcan");
  EXPECT_EQ(plugins->itemData(1).toString(), "virtualcan");
  EXPECT_EQ(plugins->itemData(2).toString(), "peakcan");
  // socketcan first, on the arm file's interfaces; the default timeout is cdhm run's.
  EXPECT_EQ(d.plugin(), "socketcan");
  EXPECT_EQ(d.interfaces(), "can0,can1,can2,can3");
  EXPECT_DOUBLE_EQ(d.connectTimeout(), 2.0);
  EXPECT_EQ(d.spec(), "socketcan:can0,can1,can2,can3");
  // Choosing virtualcan in the list squeezes the four buses onto its two channels.
  emit plugins->activated(1);
  EXPECT_EQ(d.plugin(), "virtualcan");
  EXPECT_EQ(d.interfaces(), "can0,can1");
  EXPECT_EQ(d.spec(), "virtualcan:can0,can1");
  // Spaces around the commas are dropped; URLs (virtualcan on another port) and maps pass as typed.
  d.setInterfaces(" can0 , can1 ");
  EXPECT_EQ(d.spec(), "virtualcan:can0,can1");
  d.setInterfaces("tcp://127.0.0.1:35500/can0,tcp://127.0.0.1:35500/can1");
  EXPECT_EQ(d.spec(), "virtualcan:tcp://127.0.0.1:35500/can0,tcp://127.0.0.1:35500/can1");
  EXPECT_EQ(ConnectionDialog::defaultInterfaces("socketcan", {"can0"}), "can0");
  EXPECT_EQ(ConnectionDialog::defaultInterfaces("virtualcan", {"can0"}), "can0");

  // Without a list: what QtSerialBus has here, socketcan and virtualcan first.
  ConnectionDialog here(kBuses, console::ArmConnection::plugins());
  auto* found = here.findChild<QComboBox*>("plugin");
  ASSERT_GE(found->count(), 2);
  EXPECT_EQ(found->itemData(0).toString(), "socketcan");
  EXPECT_EQ(found->itemData(1).toString(), "virtualcan");
}

TEST(ConnectionDialog, AnEmptyOrMalformedInterfaceListIsRefusedWithAMessage) {
  ConnectionDialog d(kBuses, {"socketcan", "virtualcan"});
  QSignalSpy requested(&d, &ConnectionDialog::connectRequested);
  d.setInterfaces("   ");
  QString error;
  EXPECT_TRUE(d.spec(&error).isEmpty());
  EXPECT_TRUE(error.contains("Enter the interfaces")) << error.toStdString();
  QTest::mouseClick(d.button("connect"), Qt::LeftButton);
  EXPECT_EQ(requested.count(), 0);
  EXPECT_TRUE(d.statusText().contains("Enter the interfaces")) << d.statusText().toStdString();
  EXPECT_TRUE(d.statusText().contains("can0,can1,can2,can3")) << "the message shows an example";

  d.setInterfaces("can0,,can1");
  QTest::mouseClick(d.button("connect"), Qt::LeftButton);
  EXPECT_EQ(requested.count(), 0);
  EXPECT_TRUE(d.statusText().contains("empty interface name")) << d.statusText().toStdString();
  d.setInterfaces("can0,can 1");
  QTest::mouseClick(d.button("connect"), Qt::LeftButton);
  EXPECT_EQ(requested.count(), 0);
  EXPECT_TRUE(d.statusText().contains("\"can 1\"")) << d.statusText().toStdString();

  // Valid: the request carries the spec and the timeout, and the dialog says it is connecting.
  d.setPlugin("virtualcan");
  d.setConnectTimeout(3.5);
  QTest::mouseClick(d.button("connect"), Qt::LeftButton);
  ASSERT_EQ(requested.count(), 1);
  EXPECT_EQ(requested.at(0).at(0).toString(), "virtualcan:can0,can1");
  EXPECT_DOUBLE_EQ(requested.at(0).at(1).toDouble(), 3.5);
  EXPECT_EQ(requested.at(0).at(2).toString(), "") << "no CAN log unless asked for";
  d.setCanLog("  /tmp/arm can.log ");
  QTest::mouseClick(d.button("connect"), Qt::LeftButton);
  ASSERT_EQ(requested.count(), 2);
  EXPECT_EQ(requested.at(1).at(2).toString(), "/tmp/arm can.log");
  EXPECT_FALSE(requested.at(1).at(3).toBool()) << "the feed is homed only when the operator ticks it";
  d.findChild<QCheckBox*>("homeFeed")->click();
  QTest::mouseClick(d.button("connect"), Qt::LeftButton);
  ASSERT_EQ(requested.count(), 3);
  EXPECT_TRUE(requested.at(2).at(3).toBool());
  EXPECT_TRUE(d.statusText().contains("Connecting to virtualcan:can0,can1")) << d.statusText().toStdString();
  d.showResult(false, "virtualcan:can2: no such channel");
  EXPECT_EQ(d.statusText(), "virtualcan:can2: no such channel");
  EXPECT_TRUE(d.button("connect")->isEnabled());
}

TEST(ConnectionDialog, SaysWhatTheConsoleRunsOnAndOffersTheWayBack) {
  ConnectionDialog d(kBuses, {"socketcan", "virtualcan"});
  QSignalSpy back(&d, &ConnectionDialog::simulatedArmRequested);
  EXPECT_TRUE(d.armText().contains("simulated arm")) << d.armText().toStdString();
  EXPECT_FALSE(d.button("simulatedArm")->isEnabled());
  d.setArm("virtualcan:can0,can1");
  EXPECT_TRUE(d.armText().contains("CAN arm on virtualcan:can0,can1")) << d.armText().toStdString();
  ASSERT_TRUE(d.button("simulatedArm")->isEnabled());
  QTest::mouseClick(d.button("simulatedArm"), Qt::LeftButton);
  EXPECT_EQ(back.count(), 1);
  d.setArm(QString());
  EXPECT_FALSE(d.button("simulatedArm")->isEnabled());
}

TEST(ConnectionDialog, SwitchesToChineseLiveAndBack) {
  ConnectionDialog d(kBuses, {"socketcan", "virtualcan"});
  console::Language language;
  ASSERT_EQ(d.windowTitle(), "Connect to a CAN arm");
  ASSERT_TRUE(language.set("zh_CN"));
  QApplication::processEvents();
  EXPECT_EQ(d.windowTitle(), QString::fromUtf8("连接 CAN 机械臂"));
  EXPECT_EQ(d.button("connect")->text(), QString::fromUtf8("连接"));
  EXPECT_EQ(d.button("simulatedArm")->text(), QString::fromUtf8("仿真机械臂"));
  EXPECT_TRUE(d.armText().contains(QString::fromUtf8("仿真机械臂"))) << d.armText().toStdString();
  ASSERT_TRUE(language.set("en"));
  QApplication::processEvents();
  EXPECT_EQ(d.windowTitle(), "Connect to a CAN arm");
  EXPECT_EQ(d.button("connect")->text(), "Connect");
}

}  // namespace
}  // namespace cdhm::widgets

namespace cdhm::console {
namespace {

using test::waitFor;

const io::ArmFile& shippedArmFile() {
  static const io::ArmFile f = io::loadArmFileWithBusMap(test::resourcePath("arms/sjtu-cdhm12.json"));
  return f;
}

TEST(Console, TheArmMenuOpensTheConnectionDialogAndARefusedSpecLeavesTheSimulatedArmRunning) {
  using K = runtime::Command::Kind;
  const io::ArmFile& f = shippedArmFile();
  session::Session session(f.model, sim::simulatedArmFactory());
  ArmConnection connection(session, f.bus_map);
  MainWindow window(session, &connection);
  window.show();
  std::string error;
  ASSERT_TRUE(session.start(error)) << error;
  session.post(runtime::Command::of(K::kLatch));
  session.post(runtime::Command::of(K::kStart));
  ASSERT_TRUE(waitFor([&] { return session.snapshot().state == runtime::State::kRunning; }, 10));

  auto* menu = window.findChild<QMenu*>("armMenu");
  ASSERT_NE(menu, nullptr);
  EXPECT_EQ(menu->title(), "&Arm");
  auto* action = window.findChild<QAction*>("connectCan");
  ASSERT_NE(action, nullptr);
  ASSERT_TRUE(action->isEnabled());
  EXPECT_FALSE(window.findChild<QAction*>("useSimulatedArm")->isEnabled()) << "already on the simulated arm";
  action->trigger();
  widgets::ConnectionDialog* dialog = window.connectionDialog();
  ASSERT_NE(dialog, nullptr);
  EXPECT_TRUE(dialog->isVisible());
  EXPECT_EQ(dialog->interfaces(), "can0,can1,can2,can3") << "the arm file's interfaces";

  // Five interfaces for four buses: refused before anything is opened or stopped.
  dialog->setPlugin("virtualcan");
  dialog->setInterfaces("can0,can1,can2,can3,can4");
  QTest::mouseClick(dialog->button("connect"), Qt::LeftButton);
  EXPECT_FALSE(connection.onCan());
  EXPECT_TRUE(dialog->statusText().contains("5 interfaces for the arm file's 4 buses")) << dialog->statusText().toStdString();
  EXPECT_TRUE(window.eventLog()->entries().join('\n').contains("Not connected"));
  const std::uint64_t before = session.snapshot().loop.cycles;
  ASSERT_TRUE(waitFor([&] { return session.snapshot().loop.cycles > before + 20; }, 10));
  EXPECT_EQ(session.snapshot().state, runtime::State::kRunning) << "the simulated arm's run goes on";
  EXPECT_NE(session.truth(), nullptr);
}

TEST(Console, AnArmFileWithoutACanSectionRunsSimulatedOnly) {
  session::Session session(test::defaultArm(), sim::simulatedArmFactory());
  ArmConnection connection(session, std::nullopt);
  MainWindow window(session, &connection);
  auto* action = window.findChild<QAction*>("connectCan");
  ASSERT_NE(action, nullptr);
  EXPECT_FALSE(action->isEnabled());
  EXPECT_TRUE(action->toolTip().contains("no can section")) << action->toolTip().toStdString();
  QString error;
  EXPECT_FALSE(connection.connectCan("virtualcan:can0,can1", 2.0, error));
  EXPECT_TRUE(error.contains("no can section")) << error.toStdString();
}

}  // namespace
}  // namespace cdhm::console
