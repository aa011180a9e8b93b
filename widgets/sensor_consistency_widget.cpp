#include "widgets/sensor_consistency_widget.h"

#include <QBrush>
#include <QColor>
#include <QEvent>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "core/model/units.h"
#include "core/session/session.h"
#include "widgets/number_text.h"

namespace cdhm::widgets {
namespace {
}  // namespace

SensorConsistencyWidget::SensorConsistencyWidget(const model::ArmModel& model, QWidget* parent)
    : QWidget(parent), m_arm(model), m_status(model.angles(), control::SensorStatus::kOk) {
  m_note = new QLabel(this);
  m_note->setWordWrap(true);
  m_table = new QTableWidget(model.angles(), kColumns, this);
  m_table->setObjectName("sensorTable");
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  m_table->verticalHeader()->setVisible(false);
  m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  m_table->setSelectionMode(QAbstractItemView::NoSelection);
  for (int r = 0; r < model.angles(); ++r)
    for (int c = 0; c < kColumns; ++c) {
      auto* item = new QTableWidgetItem;
      item->setTextAlignment(c == kSensor || c == kStatus ? Qt::Alignment(Qt::AlignLeft | Qt::AlignVCenter)
                                                          : Qt::Alignment(Qt::AlignRight | Qt::AlignVCenter));
      m_table->setItem(r, c, item);
    }
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(m_note);
  layout->addWidget(m_table);
  retranslate();
}

void SensorConsistencyWidget::retranslate() {
  m_note->setText(tr("Each sensor against the angle the motors imply (cable lengths and modelled "
                     "stretch); residual = measured − implied, mean over 0.5 s. Judged under "
                     "puller-follower-ff only."));
  m_table->setHorizontalHeaderLabels(
      {tr("Sensor"), tr("Measured (°)"), tr("Implied (°)"), tr("Residual (°)"), tr("Status")});
  for (int r = 0; r < m_arm.angles(); ++r) {
    m_table->item(r, kSensor)->setText(session::Session::sensorName(r));
    m_table->item(r, kStatus)->setText(m_valid ? statusText(m_status[r]) : QString());
  }
}

void SensorConsistencyWidget::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) retranslate();
  QWidget::changeEvent(e);
}

QString SensorConsistencyWidget::statusText(control::SensorStatus s) const {
  switch (s) {
    case control::SensorStatus::kOk: return tr("ok");
    case control::SensorStatus::kDrift: return tr("drift");
    case control::SensorStatus::kStuck: return tr("stuck");
  }
  return {};
}

int SensorConsistencyWidget::rowCount() const { return m_table->rowCount(); }

QString SensorConsistencyWidget::cell(int row, int column) const {
  const QTableWidgetItem* item = m_table->item(row, column);
  return item ? item->text() : QString();
}

control::SensorStatus SensorConsistencyWidget::rowStatus(int row) const { return m_status.at(row); }

bool SensorConsistencyWidget::rowHighlighted(int row) const {
  return m_table->item(row, kSensor)->background().style() != Qt::NoBrush;
}

void SensorConsistencyWidget::showSnapshot(const runtime::ArmSnapshot& s) {
  const runtime::ArmSnapshot::Consistency& c = s.consistency;
  if (!c.valid || static_cast<int>(c.status.size()) != m_arm.angles()) return;
  // 72 cells at the refresh rate cost the GUI thread even in a hidden tab: while hidden only the
  // status column is kept (it is what tests and the colours need), the numbers when shown again.
  if (!isVisible()) {
    bool same = m_valid;
    for (int r = 0; r < m_arm.angles() && same; ++r) same = c.status[r] == m_status[r];
    if (same) return;
  }
  m_valid = true;
  for (int r = 0; r < m_arm.angles(); ++r) {
    m_table->item(r, kMeasured)->setText(fixedText(s.angles_rad[r] * kRadToDeg, 2));
    m_table->item(r, kImplied)->setText(fixedText(c.implied_rad[r] * kRadToDeg, 2));
    m_table->item(r, kResidual)->setText(fixedText(c.residual_rad[r] * kRadToDeg, 2));
    if (c.status[r] == m_status[r] && !m_table->item(r, kStatus)->text().isEmpty()) continue;
    m_status[r] = c.status[r];
    m_table->item(r, kStatus)->setText(statusText(c.status[r]));
    // Amber for a drift, red for a stuck sensor; no brush (the table's own) when consistent.
    const QBrush brush = c.status[r] == control::SensorStatus::kStuck   ? QBrush(QColor(255, 150, 150))
                         : c.status[r] == control::SensorStatus::kDrift ? QBrush(QColor(255, 215, 120))
                                                                        : QBrush();
    for (int col = 0; col < kColumns; ++col) m_table->item(r, col)->setBackground(brush);
  }
}

}  // namespace cdhm::widgets
