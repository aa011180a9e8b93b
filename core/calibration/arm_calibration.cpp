#include "core/calibration/arm_calibration.h"

#include <QDateTime>
#include <algorithm>

namespace cdhm::calibration {

std::vector<int> ArmCalibration::refused() const {
  std::vector<int> out;
  for (const SensorFit& f : fits)
    if (f.status == FitStatus::kRefused) out.push_back(f.sensor);
  return out;
}

std::vector<int> ArmCalibration::poor() const {
  std::vector<int> out;
  for (const SensorFit& f : fits)
    if (f.status == FitStatus::kPoor) out.push_back(f.sensor);
  return out;
}

ArmCalibration fitArm(const ArmPoints& points, const FitOptions& options) {
  ArmCalibration c;
  c.options = options;
  for (size_t k = 0; k < points.size(); ++k)
    c.fits.push_back(fitSensor(static_cast<int>(k), points[k], options));
  return c;
}

std::string refusalReport(const ArmCalibration& calibration) {
  std::string out;
  for (const SensorFit& f : calibration.fits)
    if (f.status == FitStatus::kRefused) out += io::sensorName(f.sensor) + ": " + f.refusal + "\n";
  return out;
}

std::map<std::string, double> criteriaOf(const FitOptions& o) {
  return {{"min_points", static_cast<double>(o.min_points)},
          {"min_span_deg", o.min_span_deg},
          {"min_gain_counts_per_deg", o.min_gain_counts_per_deg},
          {"outlier_k", o.outlier_k},
          {"min_sigma_counts", o.min_sigma_counts},
          {"max_count", static_cast<double>(o.max_count)},
          {"max_residual_rms_deg", o.max_residual_rms_deg},
          {"max_rejected_fraction", o.max_rejected_fraction}};
}

std::vector<SensorWiring> wiringOf(const model::BusMap& bus, int sensors) {
  std::vector<SensorWiring> wiring(static_cast<std::size_t>(std::max(sensors, 0)));
  for (const model::BoardSpec& b : bus.boards)
    for (std::size_t ch = 0; ch < b.angle.size(); ++ch)
      if (b.angle[ch] >= 0 && b.angle[ch] < sensors) wiring[static_cast<std::size_t>(b.angle[ch])] = {b.node, static_cast<int>(ch)};
  return wiring;
}

io::CalibrationFile toCalibrationFile(const ArmCalibration& calibration, const model::ArmModel& arm,
                                      const std::vector<SensorWiring>& wiring, const std::string& method,
                                      const std::string& date) {
  const std::vector<int> refused = calibration.refused();
  if (!refused.empty())
    throw CalibrationError(
        refused, "no calibration file for a refused data set:\n" + refusalReport(calibration));
  io::CalibrationFile file;
  file.date =
      date.empty() ? QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString() : date;
  file.arm = arm.name;
  file.method = method;
  file.criteria = criteriaOf(calibration.options);
  for (const SensorFit& f : calibration.fits) {
    io::CalibrationSensor s;
    s.joint = f.sensor / 2 + 1;
    s.axis = f.sensor % 2 ? model::Axis::kBeta : model::Axis::kAlpha;
    if (f.sensor >= 0 && static_cast<std::size_t>(f.sensor) < wiring.size()) {
      s.board = wiring[static_cast<std::size_t>(f.sensor)].board;
      s.channel = wiring[static_cast<std::size_t>(f.sensor)].channel;
    }
    s.mapping = f.mapping;
    s.residual_rms_deg = f.residual_rms_deg;
    s.max_error_deg = f.max_error_deg;
    s.resolution_deg_per_count = f.resolution_deg_per_count;
    s.span_min_deg = f.span_min_deg;
    s.span_max_deg = f.span_max_deg;
    s.points_used = f.points_used;
    s.points_rejected = static_cast<int>(f.rejected.size());
    for (const RejectedPoint& r : f.rejected)
      s.rejected.push_back({r.point.reference_deg, r.point.counts, r.reason});
    s.flags = f.flags;
    file.sensors.push_back(std::move(s));
  }
  return file;
}

void applyCalibration(const ArmCalibration& calibration, model::SensorParams& sensors,
                      const ApplyOptions& options) {
  const std::vector<int> refused = calibration.refused();
  if (!refused.empty())
    throw CalibrationError(
        refused, "cannot apply a calibration with refused sensors:\n" + refusalReport(calibration));
  if (calibration.fits.size() != sensors.calibration.size())
    throw CalibrationError({}, "the calibration has " + std::to_string(calibration.fits.size()) +
                                   " sensors, the arm " +
                                   std::to_string(sensors.calibration.size()));
  // A flagged sensor is used only when a person has accepted it by name.
  std::vector<int> blocked;
  std::string why;
  for (const SensorFit& f : calibration.fits) {
    if (f.status != FitStatus::kPoor) continue;
    if (std::find(options.accept_poor.begin(), options.accept_poor.end(), f.sensor) !=
        options.accept_poor.end())
      continue;
    blocked.push_back(f.sensor);
    why += io::sensorName(f.sensor) + ":";
    for (const std::string& fl : f.flags) why += " " + fl + ";";
    why += "\n";
  }
  if (!blocked.empty())
    throw CalibrationError(blocked,
                           "flagged sensors are not applied unless accepted by name:\n" + why);
  for (const SensorFit& f : calibration.fits)
    sensors.calibration[static_cast<size_t>(f.sensor)] = f.mapping;
}

}  // namespace cdhm::calibration
