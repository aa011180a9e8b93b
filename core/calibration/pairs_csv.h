#pragma once
// Recorded calibration pairs as CSV: a header `joint,axis,reference_deg,counts`, then one pair a
// line (joint 1-based, axis alpha or beta, the reference angle in degrees, the ADC count). Blank
// lines and lines starting with # are skipped. docs/calibration.md.

#include <string>

#include "core/calibration/arm_calibration.h"

namespace cdhm::calibration {

/// Reads a pairs file for an arm of `joints` joints. Throws io::InputError naming the file, the
/// line ("line 7") and the reason, with the sensor where the line names one: a wrong header, a
/// missing or extra column, a joint or axis the arm does not have, a value that is not a finite
/// number.
ArmPoints readPairsCsv(const std::string& path, int joints);

/// Writes pairs in the same format (sensor by sensor). Throws std::runtime_error if it cannot.
void writePairsCsv(const std::string& path, const ArmPoints& points);

}  // namespace cdhm::calibration
