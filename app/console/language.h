#pragma once
// The console's language: English (the source strings) or a translation, installed
// (share/cdhm/translations/cdhm_<lang>.qm beside the binaries) or else compiled in
// (:/i18n/cdhm_<lang>.qm), switchable at run time (every panel retranslates on LanguageChange).

#include <QObject>
#include <QString>
#include <QTranslator>

namespace cdhm::console {

class Language : public QObject {
  Q_OBJECT
 public:
  using QObject::QObject;
  /// "en" or a translated language such as "zh_CN". Returns false (and keeps the present one) for a
  /// language without a translation.
  bool set(const QString& language);
  QString current() const { return m_current; }
  /// Where the translation came from: an installed file's path, the compiled-in ":/i18n/…", or
  /// empty for English.
  QString source() const { return m_source; }
  /// The language for this system's locale: "zh_CN" for Chinese locales, else "en".
  static QString fromSystemLocale();
  static QStringList available();

 private:
  QTranslator m_translator;
  bool m_installed = false;
  QString m_current = "en";
  QString m_source;
};

}  // namespace cdhm::console
