#pragma once
// Opens a recording whichever way it was written (docs/recording.md): a directory with its CSV
// files (csv_recording.h), a directory recorded without them (its recording.mcap), or an MCAP
// file itself (mcap_recording.h). Both readers sit below this one; neither calls it.

#include <QJsonObject>
#include <string>

#include "core/model/arm_model.h"
#include "core/record/recording.h"

namespace cdhm::record {

/// header.json of the recording in `dir` (or of the MCAP file `dir`: mcap_recording.h); throws
/// io::InputError naming the file (a missing directory, a directory that is no recording, a
/// malformed header).
QJsonObject readRecordingHeader(const std::string& dir);

/// The whole recording for `arm`, the arm it was made with (the telemetry header must be that
/// arm's): from telemetry.csv and controller.jsonl, or from recording.mcap where the directory has
/// no CSV, or from the MCAP file `dir` itself. Throws io::InputError naming the file, the line and
/// the column (the message and the field in MCAP).
Recording loadRecording(const std::string& dir, const model::ArmModel& arm);

}  // namespace cdhm::record
