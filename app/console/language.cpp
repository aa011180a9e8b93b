#include "language.h"

#include <QCoreApplication>
#include <QLocale>

namespace cdhm::console {

QStringList Language::available() { return {"en", "zh_CN"}; }

QString Language::fromSystemLocale() { return QLocale::system().name().startsWith("zh") ? "zh_CN" : "en"; }

bool Language::set(const QString& language) {
  if (!available().contains(language)) return false;
  if (language == m_current) return true;
  if (m_installed) {
    QCoreApplication::removeTranslator(&m_translator);
    m_installed = false;
  }
  if (language != "en") {
    if (!m_translator.load(":/i18n/cdhm_" + language + ".qm")) return false;
    QCoreApplication::installTranslator(&m_translator);
    m_installed = true;
  }
  m_current = language;
  return true;
}

}  // namespace cdhm::console
