#include "widgets/bounded_spin_box.h"

#include <QEvent>
#include <QLineEdit>
#include <QRegularExpression>

namespace cdhm::widgets {

BoundedSpinBox::BoundedSpinBox(QWidget* parent) : QDoubleSpinBox(parent) {
  setCorrectionMode(QAbstractSpinBox::CorrectToPreviousValue);
  setKeyboardTracking(false);  // valueChanged once the entry is finished, not per keystroke
  connect(lineEdit(), &QLineEdit::textEdited, this, &BoundedSpinBox::onTextEdited);
  connect(this, &QAbstractSpinBox::editingFinished, this, &BoundedSpinBox::onEditingFinished);
  connect(this, &QDoubleSpinBox::valueChanged, this, [this] {
    if (m_refused.isEmpty()) mark(false);
  });
  updateToolTip();
}

QString BoundedSpinBox::rangeText() const {
  return tr("%1 … %2%3").arg(locale().toString(minimum(), 'f', decimals()), locale().toString(maximum(), 'f', decimals()), suffix());
}

void BoundedSpinBox::setDescription(const QString& text) {
  m_description = text;
  updateToolTip();
}

void BoundedSpinBox::updateToolTip() {
  const QString range = tr("Range %1").arg(rangeText());
  setToolTip(m_description.isEmpty() ? range : m_description + "\n" + range);
}

bool BoundedSpinBox::numberLike(const QString& text, double* value) const {
  QString t = text;
  if (!suffix().isEmpty() && t.endsWith(suffix())) t.chop(suffix().size());
  if (!prefix().isEmpty() && t.startsWith(prefix())) t.remove(0, prefix().size());
  t = t.trimmed();
  // A number being typed: sign, digits, one decimal point (either separator), an exponent.
  static const QRegularExpression partial(QStringLiteral("^[+\\-\\x{2212}]?[0-9]*([.,][0-9]*)?([eE][+\\-]?[0-9]*)?$"));
  if (!partial.match(t).hasMatch()) return false;
  t.replace(QChar(0x2212), '-');
  bool ok = false;
  double v = locale().toDouble(t, &ok);
  if (!ok) v = QString(t).replace(',', '.').toDouble(&ok);
  if (value) *value = ok ? v : qQNaN();
  return true;
}

QValidator::State BoundedSpinBox::validate(QString& text, int& pos) const {
  const QValidator::State base = QDoubleSpinBox::validate(text, pos);
  if (base != QValidator::Invalid) return base;
  // Kept as typed (not dropped) so that it can be refused as a whole when the entry is finished.
  return numberLike(text, nullptr) ? QValidator::Intermediate : QValidator::Invalid;
}

void BoundedSpinBox::fixup(QString& input) const {
  // Called when the finished entry is not acceptable: it will be refused (the value stays).
  QString copy = input;
  int pos = 0;
  if (QDoubleSpinBox::validate(copy, pos) != QValidator::Acceptable) m_refused = input;
  QDoubleSpinBox::fixup(input);
}

void BoundedSpinBox::onTextEdited(const QString& text) {
  double v = 0;
  QString copy = text;
  int pos = 0;
  const bool acceptable = QDoubleSpinBox::validate(copy, pos) != QValidator::Invalid;
  const bool out_of_range = numberLike(text, &v) && !qIsNaN(v) && (v < minimum() || v > maximum());
  mark(!acceptable || out_of_range);
}

void BoundedSpinBox::onEditingFinished() {
  if (m_refused.isEmpty()) return;
  QString entry = m_refused;
  if (!suffix().isEmpty() && entry.endsWith(suffix())) entry.chop(suffix().size());
  m_refused.clear();
  mark(true);  // until the next accepted value
  emit entryRefused(entry.trimmed());
}

void BoundedSpinBox::mark(bool on) {
  if (on == m_marked) return;
  m_marked = on;
  setStyleSheet(on ? QStringLiteral("QDoubleSpinBox { border: 2px solid #d32f2f; }") : QString());
}

void BoundedSpinBox::changeEvent(QEvent* e) {
  if (e->type() == QEvent::LanguageChange) updateToolTip();
  QDoubleSpinBox::changeEvent(e);
}

}  // namespace cdhm::widgets
