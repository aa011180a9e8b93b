#include "cli_common.h"

#include <QCanBus>
#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>
#include <cmath>
#include <cstdio>

#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/record/recording.h"
#include "core/record/recording_loader.h"
#include "core/sim/simulated_arm_factory.h"

namespace cdhm::cli {

bool parseArguments(QCommandLineParser& parser, const QStringList& args, int max_positional) {
  parser.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
  const QCommandLineOption help = parser.addHelpOption();
  if (!parser.parse(args)) throw UsageError{parser.errorText().toStdString()};
  if (parser.isSet(help)) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return false;
  }
  if (parser.positionalArguments().size() > max_positional)
    throw UsageError{"unexpected argument \"" +
                     parser.positionalArguments().at(max_positional).toStdString() + "\""};
  return true;
}

model::ArmModel loadArm(const QCommandLineParser& parser) {
  const std::string path =
      parser.isSet("arm") ? parser.value("arm").toStdString() : io::defaultArmFilePath();
  return io::loadArmFile(path);
}

model::ArmModel loadSimulatedArm(const QCommandLineParser& parser) {
  model::ArmModel arm = loadArm(parser);
  if (const std::string why = sim::simulationRefusal(arm); !why.empty()) throw io::InputError(arm.source, "", why);
  return arm;
}

model::ArmModel loadRecordingArm(const QCommandLineParser& parser, const std::string& recording) {
  const QJsonObject header = record::readRecordingHeader(recording);
  if (parser.isSet("arm")) return io::loadArmFile(parser.value("arm").toStdString());
  const std::string where = QFileInfo(QString::fromStdString(recording)).isDir() ? recording + "/header.json" : recording;
  const std::string arm_path = header.value("arm_file").toString().toStdString();
  if (arm_path.empty()) throw io::InputError(where, "arm_file", "is missing: give --arm");
  if (!QFileInfo::exists(QString::fromStdString(arm_path)))
    throw io::InputError(where, "arm_file", "\"" + arm_path + "\" does not exist here: give --arm");
  return io::loadArmFile(arm_path);
}

void checkOutputFile(const QString& path, const char* option) {
  const QFileInfo info(path);
  if (info.isDir()) throw UsageError{std::string("--") + option + ": " + path.toStdString() + " is a directory"};
  if (!info.absoluteDir().exists())
    throw UsageError{std::string("--") + option + ": the directory of " + path.toStdString() + " does not exist"};
}

std::vector<double> parseNumberList(const QString& text, const char* option) {
  std::vector<double> out;
  const QStringList parts = text.split(',', Qt::KeepEmptyParts);
  for (qsizetype k = 0; k < parts.size(); ++k) {
    bool ok = false;
    const double v = parts[k].trimmed().toDouble(&ok);
    if (!ok || !std::isfinite(v))
      throw UsageError{std::string("--") + option + ": entry " + std::to_string(k + 1) + " (\"" +
                       parts[k].toStdString() + "\") is not a number"};
    out.push_back(v);
  }
  return out;
}

void checkOutputDirectory(const QString& dir, const char* option) {
  // The nearest part of the path that exists must be a directory this process may write into.
  QFileInfo at(QDir::cleanPath(QDir::current().absoluteFilePath(dir)));
  while (!at.exists() && !at.isRoot() && at.absoluteFilePath() != at.absolutePath())
    at = QFileInfo(at.absolutePath());
  const std::string name = std::string("--") + option + " " + dir.toStdString();
  if (at.exists() && !at.isDir())
    throw UsageError{name + ": cannot be created: " + at.filePath().toStdString() + " is a file, not a directory"};
  if (at.exists() && !at.isWritable())
    throw UsageError{name + ": cannot be created: " + at.filePath().toStdString() + " is not writable"};
}

void checkCanPlugin(const std::string& plugin, const std::string& option) {
  const QStringList known = QCanBus::instance()->plugins();
  if (!known.contains(QString::fromStdString(plugin)))
    throw UsageError{option + ": no CAN plugin \"" + plugin + "\" (plugins here: " + known.join(", ").toStdString() + ")"};
}

void printJson(const QJsonObject& object) {
  const QByteArray bytes = QJsonDocument(object).toJson(QJsonDocument::Indented);
  std::fwrite(bytes.constData(), 1, static_cast<size_t>(bytes.size()), stdout);
}

}  // namespace cdhm::cli
