#pragma once
// A QDoubleSpinBox for limited quantities that refuses an entry beyond its range visibly instead of
// turning it into another number. (QDoubleSpinBox drops the keystroke it cannot accept: "30" with
// a ±28 range becomes 3, "1e3" becomes 13.) Here any number can be typed; one outside the range is
// marked with a red border while it is shown, its range is in the tooltip, and when the entry is
// finished it is refused (entryRefused) and the box keeps the value it had.

#include <QDoubleSpinBox>

namespace cdhm::widgets {

class BoundedSpinBox : public QDoubleSpinBox {
  Q_OBJECT
 public:
  explicit BoundedSpinBox(QWidget* parent = nullptr);
  /// Whether the box is marked: its text is, or its last entry was, out of range or not a number.
  bool marked() const { return m_marked; }
  /// "−28.00 … 28.00 °": the range in the box's units.
  QString rangeText() const;
  /// The tooltip before the range line (e.g. what the box sets).
  void setDescription(const QString& text);

 signals:
  /// An entry was refused; `entry` is what was typed, the box kept its value.
  void entryRefused(const QString& entry);

 protected:
  QValidator::State validate(QString& text, int& pos) const override;
  void fixup(QString& input) const override;
  void changeEvent(QEvent* e) override;

 private:
  void mark(bool on);
  void updateToolTip();
  void onTextEdited(const QString& text);
  void onEditingFinished();
  bool numberLike(const QString& text, double* value) const;
  bool m_marked = false;
  QString m_description;
  mutable QString m_refused;  // the entry fixup() could not make acceptable, until editingFinished
};

}  // namespace cdhm::widgets
