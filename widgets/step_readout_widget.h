#pragma once
// Step response readout: after a step of a joint's target, its settling time (0.2° band),
// overshoot and steady error, from the snapshots the console receives (core/control/step_analysis).

#include <QWidget>
#include <deque>
#include <vector>

#include "core/control/step_analysis.h"
#include "core/runtime/arm_snapshot.h"

class QTableWidget;

namespace cdhm::widgets {

class StepReadoutWidget : public QWidget {
  Q_OBJECT
 public:
  explicit StepReadoutWidget(const model::ArmModel& model, QWidget* parent = nullptr);
  /// Rows shown: one per analysed step, newest first.
  int rowCount() const;
  QString cell(int row, int column) const;

 public slots:
  void addSnapshot(const cdhm::runtime::ArmSnapshot& snapshot);

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  struct Pending {
    int index;       // angle index [α1, β1, …]
    double t_start;  // when the target changed
  };
  struct Candidate {
    int index;
    double t_start;  // when the target jumped
    double value;    // to what (°)
  };
  void analyse(const Pending& p);
  void startStep(int index, double t_start);
  void fillRow(int row);
  const model::ArmModel& m_arm;
  std::deque<double> m_t;
  std::vector<std::deque<double>> m_desired, m_actual;
  std::vector<Pending> m_pending;
  // A target that jumped at the last snapshot: a step if it holds at this one, else a motion (a
  // sine, a ramp) whose every snapshot moves the target, and not analysed.
  std::vector<Candidate> m_candidates;
  // What the table shows, newest first (written again on a language switch).
  std::deque<std::pair<int, control::StepFigures>> m_rows;
  static constexpr std::size_t kRowsShown = 50;
  QTableWidget* m_table;
  static constexpr double kWaitS = 4.0;  // analyse a step this long after it (or at the next one)
};

}  // namespace cdhm::widgets
