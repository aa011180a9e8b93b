#pragma once
// The event log: every state transition and operator action, with a timestamp.

#include <QPlainTextEdit>

namespace cdhm::widgets {

class EventLogWidget : public QPlainTextEdit {
  Q_OBJECT
 public:
  explicit EventLogWidget(QWidget* parent = nullptr);
  QStringList entries() const { return m_entries; }

 public slots:
  void addEvent(const QString& text);

 private:
  QStringList m_entries;
};

}  // namespace cdhm::widgets
