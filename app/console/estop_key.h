#pragma once
// Esc is E-STOP from anywhere in the console (README): the main window's application shortcut does
// it while no modal dialog is up, but Qt blocks a window's shortcuts behind a modal dialog (a file
// dialog, the steering keys' editor). This application-wide filter does it there: an Esc pressed
// while a modal dialog is up is an E-STOP too, and then still closes the dialog as Esc does; in a
// key editor (which would record Esc as a key) it is taken, only E-STOP.

#include <QObject>
#include <functional>

namespace cdhm::console {

class EStopKey : public QObject {
 public:
  /// Installs itself on the application; `estop` is called on the GUI thread.
  EStopKey(QObject* parent, std::function<void()> estop);
  ~EStopKey() override;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  std::function<void()> m_estop;
};

}  // namespace cdhm::console
