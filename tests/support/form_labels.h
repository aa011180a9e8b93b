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

/// The field of the form row labelled `label` under `root`, or null: what an operator finds by its
/// label.
inline QWidget* formField(const QWidget* root, const QString& label) {
  for (const QFormLayout* form : root->findChildren<QFormLayout*>())
    for (int row = 0; row < form->rowCount(); ++row) {
      const QLayoutItem* l = form->itemAt(row, QFormLayout::LabelRole);
      const auto* text = l ? qobject_cast<const QLabel*>(l->widget()) : nullptr;
      const QLayoutItem* field = form->itemAt(row, QFormLayout::FieldRole);
      if (text && field && text->text() == label) return field->widget();
    }
  return nullptr;
}

}  // namespace cdhm::test
