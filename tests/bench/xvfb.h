#pragma once
// An X display of the benchmark's own: Xvfb at 1920×1080×24 on a display number nobody uses, for
// the benchmarks that need a real window system (the whole console, OpenGL).

#include <QFile>
#include <QProcess>
#include <QStandardPaths>
#include <QString>
#include <QThread>

namespace cdhm::bench {

/// Starts Xvfb in `server` and returns its display (":90"), once its socket exists; empty when
/// Xvfb is not installed.
inline QString startXvfb(QProcess& server) {
  const QString xvfb = QStandardPaths::findExecutable("Xvfb");
  if (xvfb.isEmpty()) return {};
  int display = 90;
  while (display < 120 && QFile::exists(QString("/tmp/.X11-unix/X%1").arg(display))) ++display;
  server.start(xvfb, {QString(":%1").arg(display), "-screen", "0", "1920x1080x24", "-nolisten", "tcp"});
  for (int k = 0; k < 100 && !QFile::exists(QString("/tmp/.X11-unix/X%1").arg(display)); ++k) QThread::msleep(50);
  return QString(":%1").arg(display);
}

}  // namespace cdhm::bench
