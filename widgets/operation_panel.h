#pragma once
// Operation and safety: Pretension, Enable (latch without pretension), Start, Hold, Acknowledge and
// the red E-STOP, enabled by the state (Pretension only on an arm that measures tension); the state
// and a fault banner naming node, bus and cause.

#include <QWidget>

#include "core/runtime/arm_snapshot.h"

class QLabel;
class QPushButton;

namespace cdhm::widgets {

class OperationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit OperationPanel(QWidget* parent = nullptr);
  QPushButton* button(const QString& object_name) const;
  /// The banner's text (empty when hidden).
  QString bannerText() const;
  /// Whether the arm measures cable tension, which the pretension step needs (a CAN arm reads it
  /// from its drives' currents where its file has motors.current). Without it Pretension stays
  /// disabled and says why.
  void setPretensionAvailable(bool available);
  /// While a recording replays: every button but E-STOP is disabled (the live arm is held).
  void setReplay(bool replay);

 public slots:
  void showSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);

 signals:
  void commandRequested(cdhm::runtime::Command::Kind kind);
  void emergencyStopRequested();

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  runtime::ArmSnapshot m_last;  // state and fault only, to redraw in another language
  bool m_pretension_available = true, m_replay = false;
  QLabel *m_state, *m_banner;
  QPushButton *m_pretension, *m_enable, *m_start, *m_hold, *m_ack, *m_estop;
};

}  // namespace cdhm::widgets
