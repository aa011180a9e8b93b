#include "widgets/event_log_widget.h"

#include <QDateTime>

namespace cdhm::widgets {

EventLogWidget::EventLogWidget(QWidget* parent) : QPlainTextEdit(parent) {
  setReadOnly(true);
  setMaximumBlockCount(5000);
}

void EventLogWidget::addEvent(const QString& text) {
  const QString line = QDateTime::currentDateTime().toString("HH:mm:ss.zzz") + "  " + text;
  m_entries << line;
  appendPlainText(line);
}

}  // namespace cdhm::widgets
