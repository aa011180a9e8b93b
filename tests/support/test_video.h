#pragma once
// A short test video (a solid colour, 320×240, 30 frames at 15 a second, Motion JPEG in AVI) made
// with GStreamer's own tools, as a camera would send it: the tip camera's Qt Multimedia path plays
// it (gstreamer1.0-tools, scripts/setup.sh).

#include <gtest/gtest.h>

#include <QProcess>
#include <QStandardPaths>
#include <QString>

namespace cdhm::test {

/// Writes `dir`/tip.avi in the colour `argb` ("0xAARRGGBB") and returns its path.
inline QString makeTestVideo(const QString& dir, const char* argb) {
  const QString gst = QStandardPaths::findExecutable("gst-launch-1.0");
  EXPECT_FALSE(gst.isEmpty()) << "gst-launch-1.0 (gstreamer1.0-tools, scripts/setup.sh) is needed";
  const QString file = dir + "/tip.avi";
  const QStringList args = {"-q", "videotestsrc", "num-buffers=30", "pattern=solid-color", QString("foreground-color=%1").arg(argb), "!",
                            "video/x-raw,width=320,height=240,framerate=15/1", "!", "videoconvert", "!", "jpegenc", "!", "avimux", "!",
                            "filesink", "location=" + file};
  QProcess p;
  p.start(gst, args);
  EXPECT_TRUE(p.waitForFinished(30000));
  EXPECT_EQ(p.exitCode(), 0) << p.readAllStandardError().toStdString();
  return file;
}

}  // namespace cdhm::test
