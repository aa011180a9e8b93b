// main() of the Qt widget tests: one QApplication, offscreen unless a platform is given (the GL
// tests run under xvfb-run with QT_QPA_PLATFORM=xcb), settings in a temporary directory.

#include <gtest/gtest.h>

#include <QApplication>
#include <QSettings>
#include <QTemporaryDir>

#include "widgets/arm_view_widget.h"

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  cdhm::widgets::setDefaultGlFormat();
  QApplication app(argc, argv);
  QTemporaryDir settings_dir;
  QSettings::setDefaultFormat(QSettings::IniFormat);
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings_dir.path());
  QApplication::setOrganizationName("cdhm-tests");
  QApplication::setApplicationName("widgets-test");
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
