#include "widgets/step_readout_widget.h"

#include <QEvent>
#include <QHeaderView>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "core/control/step_analysis.h"
#include "core/model/units.h"
#include "widgets/number_text.h"

namespace cdhm::widgets {
namespace {
constexpr double kKeepS = 15.0;
// A target that moved less than this from one snapshot to the next held (a step's target does not
// move at all; a 10° sine at 30 snapshots a second moves up to 0.26° between two).
constexpr double kHoldDeg = 0.01;
}  // namespace

StepReadoutWidget::StepReadoutWidget(const model::ArmModel& model, QWidget* parent)
    : QWidget(parent), m_arm(model), m_desired(model.angles()), m_actual(model.angles()) {
  m_table = new QTableWidget(0, 6, this);

  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(m_table);
  retranslate();
}

void StepReadoutWidget::retranslate() {
  m_table->setHorizontalHeaderLabels({tr("Joint"), tr("Axis"), tr("Target (°)"), tr("Settling (s)"), tr("Overshoot (°)"), tr("Steady error (°)")});
  for (int row = 0; row < m_table->rowCount(); ++row) fillRow(row);  // the rows in the new language too
}

void StepReadoutWidget::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

int StepReadoutWidget::rowCount() const { return m_table->rowCount(); }
QString StepReadoutWidget::cell(int row, int column) const { return m_table->item(row, column) ? m_table->item(row, column)->text() : QString(); }

void StepReadoutWidget::addSnapshot(const runtime::ArmSnapshot& s) {
  if (s.state != runtime::State::kRunning) return;
  // While a path is traced or the arm steered the targets move every cycle: those are not steps.
  // The data of that time is kept (a step after it is analysed from its own start).
  using P = planning::PathPhase;
  const bool tracing = (s.path.loaded && s.path.phase != P::kIdle && s.path.phase != P::kDone &&
                        !(s.path.phase == P::kStopped && s.path.feed_ref_m == s.feed_m)) ||
                       s.steer.active;
  // Time going back: a new run (the console switched arms); the steps analysed so far stay listed.
  if (!m_t.empty() && s.t_s < m_t.back()) {
    m_t.clear();
    for (auto& d : m_desired) d.clear();
    for (auto& a : m_actual) a.clear();
    m_pending.clear();
    m_candidates.clear();
  }
  // Last snapshot's jumps: a step where the target held since, a motion where it moved on.
  std::vector<Candidate> candidates;
  candidates.swap(m_candidates);
  for (const Candidate& c : candidates)
    if (!tracing && std::abs(s.desired_rad[c.index] * kRadToDeg - c.value) <= kHoldDeg) startStep(c.index, c.t_start);
  for (int k = 0; k < m_arm.angles(); ++k) {
    const double d = s.desired_rad[k] * kRadToDeg;
    if (!tracing && !m_desired[k].empty() && std::abs(d - m_desired[k].back()) > 0.2) m_candidates.push_back({k, s.t_s, d});
  }
  m_t.push_back(s.t_s);
  for (int k = 0; k < m_arm.angles(); ++k) {
    m_desired[k].push_back(s.desired_rad[k] * kRadToDeg);
    m_actual[k].push_back(s.angles_rad[k] * kRadToDeg);
  }
  while (!m_t.empty() && m_t.front() < s.t_s - kKeepS) {
    m_t.pop_front();
    for (int k = 0; k < m_arm.angles(); ++k) {
      m_desired[k].pop_front();
      m_actual[k].pop_front();
    }
  }
  for (size_t p = 0; p < m_pending.size();) {
    if (s.t_s - m_pending[p].t_start >= kWaitS) {
      analyse(m_pending[p]);
      m_pending.erase(m_pending.begin() + long(p));
    } else {
      ++p;
    }
  }
}

void StepReadoutWidget::startStep(int index, double t_start) {
  // A new step on this axis: analyse the one before it first.
  for (size_t p = 0; p < m_pending.size(); ++p)
    if (m_pending[p].index == index) {
      analyse(m_pending[p]);
      m_pending.erase(m_pending.begin() + long(p));
      break;
    }
  m_pending.push_back({index, t_start});
}

void StepReadoutWidget::analyse(const Pending& p) {
  // From just before the step to now, on this axis alone.
  std::vector<double> t, d, a;
  for (size_t n = 0; n < m_t.size(); ++n) {
    if (m_t[n] < p.t_start - 0.5) continue;
    t.push_back(m_t[n]);
    d.push_back(m_desired[p.index][n]);
    a.push_back(m_actual[p.index][n]);
  }
  const auto steps = control::analyseSteps(t, d, a, 0.2, 0.5);
  if (steps.empty()) return;
  m_rows.push_front({p.index, steps.front()});
  if (m_rows.size() > kRowsShown) m_rows.pop_back();
  m_table->insertRow(0);
  fillRow(0);
  while (m_table->rowCount() > int(kRowsShown)) m_table->removeRow(m_table->rowCount() - 1);
}

void StepReadoutWidget::fillRow(int row) {
  const auto& [index, f] = m_rows[static_cast<std::size_t>(row)];
  const QStringList values = {QString::number(index / 2 + 1),
                              index % 2 ? tr("β") : tr("α"),
                              fixedText(f.target, 2),
                              f.settling_time_s ? QString::number(*f.settling_time_s, 'f', 2) : tr("not settled"),
                              fixedText(f.overshoot, 2),
                              fixedText(f.steady_error, 3)};
  for (int c = 0; c < values.size(); ++c) m_table->setItem(row, c, new QTableWidgetItem(values[c]));
}

}  // namespace cdhm::widgets
