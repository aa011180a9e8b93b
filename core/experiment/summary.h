#pragma once
// The figures of an experiment's summary.json computed from its telemetry rows alone, so that
// anyone can recompute them from telemetry.csv (experiments.md, "summary.json").

#include <QJsonObject>
#include <vector>

#include "core/experiment/experiment.h"
#include "core/model/arm_model.h"
#include "core/record/telemetry.h"

namespace cdhm::experiment {

/// The figures of summary.json's "joints", "cables" and "path" from the rows.
QJsonObject summarizeTelemetry(const Experiment& experiment, const model::ArmModel& arm,
                               const std::vector<record::TelemetryRow>& rows);

}  // namespace cdhm::experiment
