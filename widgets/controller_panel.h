#pragma once
// Controller tuning: type (puller-follower, angle-only, the improved type), gains, dead zones,
// ε_d and the commanded speed limit; Apply sends them to the control thread (from its next cycle).
// Values are checked with the same validation as the arm file before anything is sent.

#include <QWidget>
#include <array>

#include "core/model/arm_model.h"

class QComboBox;
class QLabel;
class QFormLayout;
class QPushButton;

namespace cdhm::widgets {

class BoundedSpinBox;

class ControllerPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ControllerPanel(const model::ArmModel& model, QWidget* parent = nullptr);
  /// The parameters in the editors; `error` says what is wrong when they are not valid.
  model::ControllerParams edited(QString* error = nullptr) const;
  void setParams(const model::ControllerParams& params);

 public slots:
  void apply();

 signals:
  void paramsRequested(const cdhm::model::ControllerParams& params);
  void message(const QString& text);

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  const model::ArmModel& m_arm;
  QFormLayout* m_form;
  QPushButton* m_apply;
  QComboBox* m_type;
  BoundedSpinBox *m_k_theta, *m_k_eps, *m_dz_alpha, *m_dz_beta, *m_eps_d, *m_speed;
  std::array<BoundedSpinBox*, 6> boxes() const;
  QString labelOf(QWidget* field) const;  // the form's label of a field, as shown
  QLabel *m_rate, *m_status;
};

}  // namespace cdhm::widgets
