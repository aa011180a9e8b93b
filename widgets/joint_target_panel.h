#pragma once
// Joint targets: α and β of every joint (spin boxes and sliders in degrees, the soft limit shown),
// Apply / Zero all / Hold current, the paper's presets, and a per-joint step or sine generator.
// It only asks (signals); the console posts the requests to the control thread, which runs presets
// and the generator as a target sequence (a stop ends them there, in the cycle that holds the arm).
//
// The editors mirror the commanded targets (the snapshot's desired angles) until the operator edits
// one: an edited box is marked until Apply sends it (or the commanded value catches up). An entry
// beyond the soft limit is refused visibly (BoundedSpinBox), never changed into another number.

#include <Eigen/Core>
#include <QWidget>
#include <functional>
#include <vector>

#include "core/planning/target_sequence.h"
#include "core/runtime/arm_snapshot.h"
#include "widgets/bounded_spin_box.h"

class QSlider;
class QComboBox;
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
  /// Puts a target into an editor (deg), as the operator would: marked edited until applied. A value
  /// beyond the soft limit is refused (false), the editor keeps its value.
  bool setEdited(int joint, model::Axis axis, double deg);
  BoundedSpinBox* spinBox(int joint, model::Axis axis) const;
  /// Asks for a named preset: "alpha-step", "beta-step", "six-joint", "sine". False if unknown.
  bool startPreset(const QString& name);
  /// Asks for the generator's step or sine (as set in its editors) around the commanded targets.
  /// False, with the reason in the status line, when it would pass the soft limit.
  bool startGenerator();
  static QStringList presetNames();
  /// How many editors hold an edit not yet applied.
  int editedCount() const;
  /// The status line (the running sequence, the last refusal).
  QString statusText() const;

 public slots:
  void apply();
  /// Fills every editor with 0 (straight); Apply sends it.
  void zeroAll();
  void holdCurrent();
  void showSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);

 signals:
  void targetsRequested(const Eigen::VectorXd& targets_rad);
  /// A preset or the generator: `sequence` from `base_rad`, or around the commanded targets when
  /// `base_is_desired`.
  void sequenceRequested(const cdhm::planning::TargetSequence& sequence, const Eigen::VectorXd& base_rad, bool base_is_desired);
  void sequenceStopRequested();
  /// The joint (1-based) the operator just moved: the first one Apply changed, the generator's.
  void jointOperated(int joint);
  void message(const QString& text);

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  QWidget* buildTargetTable();
  void buildGenerator();
  void markEdited(int k, bool edited);
  void showSequence(const runtime::ArmSnapshot::SequenceState& q);
  QString axisName(int k) const;
  const model::ArmModel& m_arm;
  std::vector<BoundedSpinBox*> m_spins;
  std::vector<QSlider*> m_sliders;
  std::vector<bool> m_edited;
  Eigen::VectorXd m_measured, m_commanded;
  bool m_accepts_targets = true;
  QComboBox *m_gen_joint, *m_gen_axis, *m_gen_shape;
  BoundedSpinBox *m_gen_amplitude, *m_gen_period;
  QLabel* m_status;
  std::vector<QLabel*> m_headers, m_joint_labels;
  QPushButton *m_apply, *m_zero, *m_hold, *m_run_preset, *m_gen_start, *m_gen_stop;
  QComboBox* m_presets;
  QGroupBox* m_gen_box;
  runtime::ArmSnapshot::SequenceState m_sequence;  // the last one shown
  // The last refusal or action, shown under the sequence line: kept as how to write it, so that a
  // language switch rewrites it too. Empty: none.
  std::function<QString()> m_note;
  /// Sets the note, shows it and returns its text (for message()).
  QString setNote(std::function<QString()> note);
};

}  // namespace cdhm::widgets
