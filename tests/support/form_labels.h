#pragma once
// The labels of every QFormLayout row under a widget: a field without a label is one the operator
// cannot name (and that Qt cannot retranslate).

#include <QFormLayout>
#include <QLabel>
#include <QStringList>
#include <QWidget>

namespace cdhm::test {

/// For each field row of every form under `root`: its label's text, or "<none>" where it has none.
/// Rows that span both columns (a button, a status line) are not fields and are left out.
inline QStringList formLabels(const QWidget* root) {
  QStringList out;
  for (const QFormLayout* form : root->findChildren<QFormLayout*>()) {
    for (int row = 0; row < form->rowCount(); ++row) {
      if (form->itemAt(row, QFormLayout::SpanningRole)) continue;
      const QLayoutItem* label = form->itemAt(row, QFormLayout::LabelRole);
      const auto* l = label ? qobject_cast<const QLabel*>(label->widget()) : nullptr;
      out << (l ? l->text() : QStringLiteral("<none>"));
    }
  }
  return out;
}

}  // namespace cdhm::test
