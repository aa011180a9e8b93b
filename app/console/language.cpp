#include "language.h"

#include <QCoreApplication>
#include <QFileInfo>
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
  m_source.clear();
  if (language != "en") {
    // Installed beside the binaries (share/cdhm/translations, cmake --install), else the copy
    // compiled into the program.
    const QString file = "cdhm_" + language + ".qm";
    const QString installed = QCoreApplication::applicationDirPath() + "/../share/cdhm/translations/" + file;
    if (QFileInfo::exists(installed) && m_translator.load(installed)) m_source = QFileInfo(installed).canonicalFilePath();
    else if (m_translator.load(":/i18n/" + file)) m_source = ":/i18n/" + file;
    else return false;
    QCoreApplication::installTranslator(&m_translator);
    m_installed = true;
  }
  m_current = language;
  return true;
}

}  // namespace cdhm::console
