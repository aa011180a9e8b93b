#pragma once
// The calibration of a whole arm: every sensor's fit, the calibration file it becomes, and applying
// it to the arm's sensor mappings, where a flagged sensor is never used silently
// (docs/calibration.md).

#include <stdexcept>
#include <string>
#include <vector>

#include "core/calibration/sensor_fit.h"
#include "core/model/bus_map.h"
#include "core/io/calibration_file.h"
#include "core/model/arm_model.h"

namespace cdhm::calibration {

/// The pairs collected for every sensor of an arm, indexed like the angle vector [α1, β1, …].
using ArmPoints = std::vector<std::vector<CalibrationPoint>>;

/// Every sensor's fit and the thresholds they were fitted with.
struct ArmCalibration {
  std::vector<SensorFit> fits;  ///< one per sensor, index [α1, β1, …]
  FitOptions options;

  std::vector<int> refused() const;  ///< sensors whose data were refused
  std::vector<int> poor() const;     ///< sensors fitted but flagged
};

/// A calibration that may not be used as asked: the message names every sensor concerned and why.
class CalibrationError : public std::runtime_error {
 public:
  CalibrationError(std::vector<int> sensors, const std::string& message)
      : std::runtime_error(message), m_sensors(std::move(sensors)) {}
  const std::vector<int>& sensors() const { return m_sensors; }

 private:
  std::vector<int> m_sensors;
};

/// Fits every sensor (fitSensor).
ArmCalibration fitArm(const ArmPoints& points, const FitOptions& options = {});

/// "joint 3 beta: <refusal>" for every refused sensor, one per line; empty if none.
std::string refusalReport(const ArmCalibration& calibration);

/// The fit's thresholds as a calibration file's `criteria`.
std::map<std::string, double> criteriaOf(const FitOptions& options);

/// Which sensor board (its node id) and channel (0-based) reads a sensor; -1 where not known.
struct SensorWiring {
  int board = -1, channel = -1;
};

/// Per sensor [α1, β1, …] of an arm of `sensors` axes, its board and channel in the bus map `bus`
/// (the arm file's `can` section).
std::vector<SensorWiring> wiringOf(const model::BusMap& bus, int sensors);

/// The calibration file of a fit: arm name, `date` (ISO 8601; empty: now, UTC), how the data were
/// taken (`method`), per sensor its ids (board and channel from `wiring`, when given: wiringOf),
/// mapping, figures, rejected points and flags. Throws CalibrationError if any sensor was refused:
/// a file holds a mapping for every sensor of the arm.
io::CalibrationFile toCalibrationFile(const ArmCalibration& calibration, const model::ArmModel& arm,
                                      const std::vector<SensorWiring>& wiring, const std::string& method,
                                      const std::string& date = {});

/// Sensors whose poor fit a person has looked at and accepts.
struct ApplyOptions {
  std::vector<int> accept_poor;
};

/// Replaces `sensors.calibration` with the fitted mappings. Throws CalibrationError and changes
/// nothing if any sensor was refused, or is flagged and not in `options.accept_poor`.
void applyCalibration(const ArmCalibration& calibration, model::SensorParams& sensors,
                      const ApplyOptions& options = {});

}  // namespace cdhm::calibration
