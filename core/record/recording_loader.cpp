#include "core/record/recording_loader.h"

#include <QFileInfo>

#include "core/io/json_reader.h"
#include "core/record/csv_recording.h"
#include "core/record/mcap_recording.h"

namespace cdhm::record {

QJsonObject readRecordingHeader(const std::string& dir) {
  const QFileInfo info(QString::fromStdString(dir));
  if (!info.exists()) throw io::InputError(dir, "", "no such directory or file");
  if (info.isDir()) return readCsvRecordingHeader(dir);
  if (isMcapFile(dir)) return readMcapRecordingHeader(dir);
  throw io::InputError(dir, "", "neither a recording directory (with header.json) nor an MCAP file");
}

Recording loadRecording(const std::string& dir, const model::ArmModel& arm) {
  if (!QFileInfo(QString::fromStdString(dir)).isDir() && isMcapFile(dir)) return loadMcapRecording(dir, arm);
  const QJsonObject header = readRecordingHeader(dir);
  // Recorded without the CSV: the MCAP file.
  const QJsonObject files = header.value("files").toObject();
  if (!files.contains("telemetry") && files.contains("mcap"))
    return loadMcapRecording(dir + "/" + files.value("mcap").toString().toStdString(), arm);
  return loadCsvRecording(dir, header, arm);
}

}  // namespace cdhm::record
