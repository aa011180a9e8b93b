// main() for core test binaries that need Qt's event loops (QtSerialBus, QProcess): one
// QCoreApplication for the whole binary (platform-notes: "Tests with Qt").

#include <gtest/gtest.h>

#include <QCoreApplication>

#include "core/can/can_bus.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QCoreApplication app(argc, argv);
  cdhm::can::quietCanPluginLogging();
  return RUN_ALL_TESTS();
}
