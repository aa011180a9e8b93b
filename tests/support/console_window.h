#pragma once
// The console as cdhm-console's main() builds it, for the tests that drive the real window: a
// session on an arm model (the arm made by the factory), its ArmConnection where the arm file has a
// bus map (the Arm menu), and the MainWindow shown. Not started by the constructor: call start().

#include <QApplication>
#include <QPushButton>
#include <QSize>
#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>

#include "app/console/arm_connection.h"
#include "app/console/main_window.h"
#include "core/session/session.h"
#include "tests/support/qt_wait.h"

namespace cdhm::test {

struct ConsoleWindow {
  ConsoleWindow(const model::ArmModel& model, hw::ArmFactory factory,
                std::optional<can::BusMap> bus_map = std::nullopt, QSize size = QSize(1400, 900))
      : session(model,
                [this, make = std::move(factory)](const model::ArmModel& m) {
                  std::unique_ptr<hw::Arm> a = make(m);
                  arm = a.get();
                  return a;
                }),
        connection(bus_map ? std::make_unique<console::ArmConnection>(session, std::move(bus_map)) : nullptr),
        window(session, connection.get()) {
    window.resize(size);
    window.show();
    QApplication::setActiveWindow(&window);
  }
  /// Connects the session's arm (Disconnected → Connected).
  void start() {
    std::string error;
    EXPECT_TRUE(session.start(error)) << error;
  }
  const runtime::ArmSnapshot& snap() const { return session.snapshot(); }
  QPushButton* button(const char* name) const { return window.findChild<QPushButton*>(name); }
  /// Clicks the button once it is enabled (a click on a disabled button does nothing).
  void click(const char* name) {
    QPushButton* b = button(name);
    ASSERT_NE(b, nullptr) << name;
    ASSERT_TRUE(waitFor([&] { return b->isEnabled(); }, 10)) << name << " stays disabled";
    QTest::mouseClick(b, Qt::LeftButton);
  }
  /// Enable (latched as found), then Start, each waited for.
  void enableAndStart() {
    click("enable");
    ASSERT_TRUE(waitFor([&] { return snap().state == runtime::State::kReady; }, 10));
    click("start");
    ASSERT_TRUE(waitFor([&] { return snap().state == runtime::State::kRunning; }, 10));
  }

  hw::Arm* arm = nullptr;  // the one the factory made for the session (before any switch)
  session::Session session;
  std::unique_ptr<console::ArmConnection> connection;  // with a bus map only
  console::MainWindow window;
};

}  // namespace cdhm::test
