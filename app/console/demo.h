#pragma once
// The simulated-arm demo (--demo): the paper's experiments one after another, each with a caption
// saying what it shows, until the console is closed.

#include <QObject>
#include <QTimer>

#include "core/runtime/session.h"

namespace cdhm::console {

class MainWindow;

class Demo : public QObject {
  Q_OBJECT
 public:
  Demo(runtime::Session& session, MainWindow& window, QObject* parent = nullptr);
  void start();
  int stage() const { return m_stage; }

 private:
  void next();
  runtime::Session& m_session;
  MainWindow& m_window;
  QTimer m_timer;
  int m_stage = -1;
};

}  // namespace cdhm::console
