#pragma once
// The trajectory panel (issue 7): pick a preset or load a path file, edit its waypoints and
// markers, check it against the arm (the refusal names the arc length), preview the planned arm
// along it with a scrubber, set the feed speed, and Start / Pause / Resume / Reverse / Stop it
// while the progress and the live tip and shape deviation follow the snapshots.
//
// Waypoints are shown in millimetres from the arm's tip at feed 0 (the experiment files' default
// origin, docs/trajectories.md); files hold the base frame. The panel only builds and checks
// paths and asks for commands through signals; MainWindow hands a prepared path to the session.

#include <QWidget>
#include <functional>
#include <memory>

#include "core/model/arm_model.h"
#include "core/planning/path.h"
#include "core/runtime/arm_snapshot.h"
#include "core/planning/path_execution.h"
#include "widgets/arm_scene.h"

class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSlider;
class QTableWidget;
class QGroupBox;

namespace cdhm::widgets {

class BoundedSpinBox;

class TrajectoryPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TrajectoryPanel(const model::ArmModel& model, QWidget* parent = nullptr);
  ~TrajectoryPanel() override;
  void retranslate();

  /// Fills the table from a preset (namedPreset's names) and checks it. False for an unknown name.
  bool selectPreset(const QString& name);
  /// Loads a path file (*.json: io/path_file.h, else CSV: planning/path_csv.h; base frame); false
  /// with the reason shown when it cannot be read.
  bool loadFile(const QString& file);
  /// Fills the table from `spec` (base frame; e.g. a steered path) and checks it, as loadFile does.
  bool loadSpec(const planning::PathSpec& spec);
  /// Writes the table's path (JSON for *.json, else CSV; base frame); false with the reason shown.
  bool saveFile(const QString& file);
  /// Builds the path from the table and checks it against the arm at the set feed speed. True
  /// when it can be run; the reason (with the arc length) is shown otherwise.
  bool check();
  /// After a successful check(): the checked run, for the session (nullptr if none). The panel
  /// keeps its own planner for the preview.
  std::unique_ptr<planning::PathExecution> takePrepared();

  /// Progress, deviations, phase and refusals from the control thread.
  void showSnapshot(const runtime::ArmSnapshot& snapshot);

  // For tests and scripting.
  QString statusText() const;
  double progressPercent() const;
  QString deviationText() const;
  int waypointCount() const;
  /// Feed speed (m/s) set in the panel.
  double feedSpeed() const;
  void setFeedSpeed(double m_s);
  /// Moves the preview scrubber to `fraction` (0..1) of the feed range.
  void setPreviewFraction(double fraction);
  const ArmScene::PathOverlay& overlay() const { return m_overlay; }
  /// The planned angles at the start of the checked path (the "move to start" target).
  const Eigen::VectorXd& firstPose() const { return m_first_pose; }

  /// The place the arm works in: a checked path whose body would come within its margin (and the
  /// fixture's tracking allowance) is refused, naming where, the part and the solid. Null: none.
  void setEnvironment(std::shared_ptr<const env::Environment> environment);

 signals:
  /// A checked path is ready (takePrepared()); the owner hands it to the session.
  void pathPrepared();
  void startRequested();
  void pauseRequested();
  void resumeRequested();
  void reverseRequested();
  void stopRequested();
  /// Move the arm to the path's first pose (rad, [α1, β1, …]) before starting.
  void moveToStartRequested(const Eigen::VectorXd& targets_rad);
  /// The path, its markers and the planned shapes to draw in the 3D view changed.
  void overlayChanged(const cdhm::widgets::ArmScene::PathOverlay& overlay);

 private:
  QGroupBox* buildPathBox();
  QGroupBox* buildRunBox();
  void connectButtons();
  void fillTable(const planning::PathSpec& spec);
  planning::PathSpec tableSpec(QString& error) const;
  void updatePreview();
  void setStatus(const QString& text, bool error);
  /// A status written again in the new language on a language switch.
  void setStatus(std::function<QString()> text, bool error);
  void updateButtons(planning::PathPhase phase, bool loaded);
  void changeEvent(QEvent* e) override;

  const model::ArmModel& m_model;
  double m_x0 = 0;  // the straight arm's tip x at feed 0: the table's origin
  QGroupBox *m_path_box = nullptr, *m_run_box = nullptr;
  QLabel *m_preset_label = nullptr, *m_speed_label = nullptr, *m_preview_label = nullptr;
  QComboBox* m_preset = nullptr;
  QPushButton *m_load = nullptr, *m_save = nullptr, *m_add = nullptr, *m_remove = nullptr, *m_check = nullptr;
  QTableWidget* m_table = nullptr;
  BoundedSpinBox* m_speed = nullptr;
  QSlider* m_scrub = nullptr;
  QPushButton *m_to_start = nullptr, *m_start = nullptr, *m_pause = nullptr, *m_reverse = nullptr, *m_stop = nullptr;
  QProgressBar* m_progress = nullptr;
  QLabel *m_status = nullptr, *m_deviation = nullptr, *m_arc = nullptr;
  std::unique_ptr<planning::PathExecution> m_prepared;   // checked, not yet handed over
  std::shared_ptr<const env::Environment> m_env;
  std::unique_ptr<env::Clearance> m_clearance;           // of m_env, for the check
  std::unique_ptr<planning::TipFollowingPlanner> m_preview;  // the checked path's planner
  double m_feed_begin = 0, m_feed_end = 0;
  Eigen::VectorXd m_first_pose;
  ArmScene::PathOverlay m_overlay;
  std::uint32_t m_refusals_seen = 0;
  // When the tip's place and deviation were last written (snapshot time): at most 4 times a second,
  // the deviation's sensor noise (mm at the tip) relaid the panel at every snapshot.
  double m_readout_t_s = -1e9;
  bool m_status_error = false;
  std::function<QString()> m_status_text;  // empty: nothing checked yet
  planning::PathPhase m_phase = planning::PathPhase::kIdle;
  bool m_loaded = false;
};

}  // namespace cdhm::widgets
