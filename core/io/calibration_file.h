#pragma once
// The calibration file of an arm (JSON, "format": "cdhm-calibration", "version": 1): every joint
// sensor's fitted ADC mapping with the figures of its fit. Written by `cdhm calibrate`
// (core/calibration), referenced by the arm file's `sensors.calibration_file`. Format:
// docs/calibration.md.

#include <QJsonObject>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/bus_map.h"
#include "core/model/arm_model.h"

namespace cdhm::io {

/// A point the fit left out, with the reason (`sensors[k].rejected[i]`).
struct CalibrationRejectedPoint {
  double reference_deg = 0;
  double counts = 0;
  std::string reason;
};

/// One sensor's entry (`sensors[k]`).
struct CalibrationSensor {
  int joint = 0;  ///< 1-based
  model::Axis axis = model::Axis::kAlpha;
  int board = -1;                       ///< CAN node id of its acquisition board, -1 if not known
  int channel = -1;                     ///< 0-based channel on that board, -1 if not known
  model::SensorCalibration mapping;     ///< counts = offset + gain · angle_deg
  double residual_rms_deg = 0;          ///< RMS of the fit's residuals over the points used
  double max_error_deg = 0;             ///< largest |residual| over the points used
  double resolution_deg_per_count = 0;  ///< 1 / |gain|: the angle of one ADC count
  double span_min_deg = 0, span_max_deg = 0;  ///< range of the reference angles used
  int points_used = 0;
  int points_rejected = 0;
  std::vector<CalibrationRejectedPoint>
      rejected;  ///< every rejected point (points_rejected of them)
  /// Why the fit is poor; empty for a usable sensor. A flagged sensor is never applied unless
  /// `accept_poor` is set (by a person, in the file).
  std::vector<std::string> flags;
  bool accept_poor = false;

  bool usable() const { return flags.empty(); }
  /// Index into the angle vector [α1, β1, α2, …].
  int index() const { return 2 * (joint - 1) + (axis == model::Axis::kBeta ? 1 : 0); }
};

/// A whole calibration file.
struct CalibrationFile {
  std::string source;  ///< the file it was loaded from (for messages); not written
  std::string date;    ///< when the data were fitted, ISO 8601 (e.g. 2024-05-01T12:00:00Z)
  std::string arm;     ///< the arm file's `name`
  std::string method;  ///< how the reference angles were obtained, free text
  std::map<std::string, double> criteria;  ///< the fit's thresholds (max_residual_rms_deg, …)
  std::vector<CalibrationSensor> sensors;  ///< in angle-vector order when written by the program
};

/// "joint 3 beta": how a sensor is named in every message.
std::string sensorName(int joint, model::Axis axis);
/// The same for an index into the angle vector.
std::string sensorName(int index);

/// Loads and checks a calibration file. With `joints` > 0 the file must list each of the arm's
/// 2·joints sensors exactly once. Throws InputError naming the file, the dotted field and the
/// reason for anything missing, of the wrong type, out of range, inconsistent or unknown.
CalibrationFile loadCalibrationFile(const std::string& path, int joints = 0);

/// The same from the bytes of a calibration file in memory (the loader's fuzz entry); `name` is the
/// file that errors name. loadCalibrationFile reads the file and runs the same loader.
CalibrationFile loadCalibrationFromBytes(const std::string& name, std::string_view bytes,
                                         int joints = 0);

/// The file's JSON (what saveCalibrationFile writes).
QJsonObject calibrationToJson(const CalibrationFile& file);

/// Writes the file (indented JSON). Throws std::runtime_error naming the path if it cannot.
void saveCalibrationFile(const std::string& path, const CalibrationFile& file);

/// Replaces the gain and offset of every sensor the file lists. Throws InputError (the file,
/// `sensors[k]`) for a flagged sensor without `accept_poor`, naming the sensor and its flags;
/// nothing is changed then.
void applyCalibrationFile(const CalibrationFile& file, model::SensorParams& sensors);

/// Checks the board and channel the file recorded for each sensor against the arm's bus map:
/// a sensor now read by another channel carries another sensor's calibration. Throws InputError
/// (the file, `sensors[k].board`).
void checkCalibrationAgainstBusMap(const CalibrationFile& file, const model::BusMap& map);

}  // namespace cdhm::io
