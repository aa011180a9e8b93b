#pragma once
// Joint targets: α and β of every joint (spin boxes and sliders in degrees, soft limits shown),
// Apply / Zero all / Hold current, the paper's presets, and a per-joint step or sine generator.
// It only asks for targets (signal); the console posts them to the control thread.

#include <Eigen/Core>
#include <QWidget>
#include <vector>

#include "core/runtime/arm_snapshot.h"

class QDoubleSpinBox;
class QSlider;
class QComboBox;
class QTimer;
class QLabel;
class QPushButton;
class QGroupBox;

namespace cdhm::widgets {

class JointTargetPanel : public QWidget {
  Q_OBJECT
 public:
  explicit JointTargetPanel(const model::ArmModel& model, QWidget* parent = nullptr);

  /// The targets in the editors (rad, [α1, β1, …]).
  Eigen::VectorXd editedTargets() const;
  /// Puts a target into the editors (deg); clamped to the soft limit like the control loop does.
  void setEdited(int joint, model::Axis axis, double deg);
  QDoubleSpinBox* spinBox(int joint, model::Axis axis) const;
  /// Starts a named preset: "alpha-step", "beta-step", "six-joint", "sine". False if unknown.
  bool startPreset(const QString& name);
  static QStringList presetNames();

 public slots:
  void apply();
  void zeroAll();
  void holdCurrent();
  void showSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);

 signals:
  void targetsRequested(const Eigen::VectorXd& targets_rad);
  void message(const QString& text);

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  void generatorTick();
  const model::ArmModel& m_arm;
  std::vector<QDoubleSpinBox*> m_spins;
  std::vector<QSlider*> m_sliders;
  Eigen::VectorXd m_measured;
  QComboBox *m_gen_joint, *m_gen_axis, *m_gen_shape;
  QDoubleSpinBox *m_gen_amplitude, *m_gen_period;
  QTimer* m_timer;
  QLabel* m_status;
  std::vector<QLabel*> m_headers, m_joint_labels;
  QPushButton *m_apply, *m_zero, *m_hold, *m_run_preset, *m_gen_start, *m_gen_stop;
  QComboBox* m_presets;
  QGroupBox* m_gen_box;
  // The running sequence or generator: time since start and what it does.
  double m_t0 = 0, m_elapsed = 0;
  QString m_running;
  Eigen::VectorXd m_base;
};

}  // namespace cdhm::widgets
