// File → Live monitor… (app/console/monitor_control.h): the dialog starts the monitor with what
// was entered, remembers it, stops it again; a token file that cannot be used is said, and nothing
// serves. The protocol itself: tests/cli/monitor_node_test.cpp.

#include <gtest/gtest.h>

#include <cstring>

#include <QAction>
#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTimer>
#include <functional>

#include "app/console/monitor_control.h"
#include "core/sim/simulated_arm_factory.h"
#include "language.h"
#include "tests/support/console_window.h"
#include "tests/support/test_arm.h"
#include "widgets/event_log_widget.h"

namespace cdhm::console {
namespace {

// Answers the dialog once it is up: `fill` sets its fields, then OK; a warning that follows is
// closed.
void answerDialog(const std::function<void(QDialog&)>& fill) {
  QTimer::singleShot(50, [fill] {
    for (QWidget* w : QApplication::topLevelWidgets())
      if (auto* d = qobject_cast<QDialog*>(w);
          d && d->objectName() == "monitorDialog" && d->isVisible()) {
        fill(*d);
        d->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok)->click();
        QTimer::singleShot(50, [] {
          for (QWidget* m : QApplication::topLevelWidgets())
            if (auto* box = qobject_cast<QMessageBox*>(m); box && box->isVisible()) box->accept();
        });
        return;
      }
    ADD_FAILURE() << "no monitor dialog";
  });
}

// A token file (or any small file) with `text`; false where it cannot be written.
bool writeFile(const QString& path, const char* text) {
  QFile f(path);
  return f.open(QIODevice::WriteOnly) && f.write(text) == qint64(std::strlen(text));
}

TEST(ConsoleMonitor, TheDialogStartsRemembersAndStopsTheMonitor) {
  test::ConsoleWindow c(test::defaultArm(), sim::simulatedArmFactory());
  MonitorControl control(c.session, c.window);
  QTemporaryDir dir;
  ASSERT_TRUE(writeFile(dir.filePath("token"), "a-token-for-the-dialog\n"));
  answerDialog([&](QDialog& d) {
    d.findChild<QCheckBox*>("serve")->setChecked(true);
    d.findChild<QSpinBox*>("port")->setValue(0);
    d.findChild<QLineEdit*>("tokenFile")->setText(dir.filePath("token"));
    d.findChild<QCheckBox*>("atLaunch")->setChecked(true);
  });
  control.configure();
  ASSERT_NE(control.monitor(), nullptr) << c.window.eventLog()->entries().join("\n").toStdString();
  EXPECT_GT(control.monitor()->port(), 0);
  auto* label = c.window.findChild<QLabel*>("monitorWatchers");
  ASSERT_NE(label, nullptr);
  EXPECT_TRUE(label->isVisible());
  EXPECT_TRUE(label->text().contains("nobody watching")) << label->text().toStdString();
  EXPECT_TRUE(QSettings().value("monitor/enabled").toBool());
  EXPECT_EQ(QSettings().value("monitor/token_file").toString(), dir.filePath("token"));
  // Stopped from the dialog.
  answerDialog([](QDialog& d) { d.findChild<QCheckBox*>("serve")->setChecked(false); });
  control.configure();
  EXPECT_EQ(control.monitor(), nullptr);
  EXPECT_FALSE(label->isVisible());
  // A short token: said, nothing serves.
  ASSERT_TRUE(writeFile(dir.filePath("bad"), "short\n"));
  answerDialog([&](QDialog& d) {
    d.findChild<QCheckBox*>("serve")->setChecked(true);
    d.findChild<QLineEdit*>("tokenFile")->setText(dir.filePath("bad"));
  });
  control.configure();
  EXPECT_EQ(control.monitor(), nullptr);
  EXPECT_FALSE(c.window.eventLog()->entries().filter("Monitor not started").isEmpty());
  QSettings().remove("monitor");
}

// View → Language switches the monitor's menu entry and status text too, live.
TEST(ConsoleMonitor, ItsActionAndStatusFollowALanguageSwitch) {
  test::ConsoleWindow c(test::defaultArm(), sim::simulatedArmFactory());
  MonitorControl control(c.session, c.window);
  QTemporaryDir dir;
  ASSERT_TRUE(writeFile(dir.filePath("token"), "a-token-for-the-dialog\n"));
  monitor::MonitorOptions o;
  o.port = 0;
  QString error;
  ASSERT_TRUE(monitor::readTokenFile(dir.filePath("token"), o.token, error)) << error.toStdString();
  ASSERT_TRUE(control.start(o, error)) << error.toStdString();
  QAction* action = c.window.findChild<QAction*>("liveMonitor");
  auto* label = c.window.findChild<QLabel*>("monitorWatchers");
  ASSERT_TRUE(action && label);
  EXPECT_EQ(action->text(), "Live &monitor…");
  console::Language language;  // what View → Language sets
  ASSERT_TRUE(language.set("zh_CN"));
  QApplication::processEvents();
  EXPECT_EQ(action->text(), QString("实时&监视器…"));
  EXPECT_TRUE(label->text().contains("无人观看")) << label->text().toStdString();
  ASSERT_TRUE(language.set("en"));
  QApplication::processEvents();
  EXPECT_EQ(action->text(), "Live &monitor…");
  EXPECT_TRUE(label->text().contains("nobody watching")) << label->text().toStdString();
}

// File → Record shows a recording however it started (here the session's own, as --record does).
TEST(ConsoleMonitor, TheRecordActionShowsARecordingStartedElsewhere) {
  test::ConsoleWindow c(test::defaultArm(), sim::simulatedArmFactory());
  QAction* record = c.window.findChild<QAction*>("record");
  ASSERT_NE(record, nullptr);
  QTemporaryDir dir;
  std::string error;
  ASSERT_TRUE(c.session.startRecording((dir.path() + "/rec").toStdString(), error)) << error;
  EXPECT_TRUE(record->isChecked());
  c.session.stopRecording();
  EXPECT_FALSE(record->isChecked());
}

}  // namespace
}  // namespace cdhm::console
