#pragma once
// Reading a recording directory's CSV files back (docs/recording.md): header.json, telemetry.csv
// and controller.jsonl. recording_loader.h picks this reader or the MCAP one.

#include <QJsonObject>
#include <string>

#include "core/model/arm_model.h"
#include "core/record/recording.h"

namespace cdhm::record {

/// header.json of the recording directory `dir`; throws io::InputError naming the file (no
/// header.json, a malformed one, another format).
QJsonObject readCsvRecordingHeader(const std::string& dir);

/// The recording in `dir` whose header.json is `header`, from telemetry.csv (whose header must be
/// `arm`'s) and controller.jsonl. Throws io::InputError naming the file, the line and the column.
Recording loadCsvRecording(const std::string& dir, const QJsonObject& header, const model::ArmModel& arm);

}  // namespace cdhm::record
