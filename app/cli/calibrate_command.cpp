// `cdhm calibrate (--sim | --data PAIRS.csv) --out CAL.json [--arm ARM.json] …`: fits every joint
// sensor's ADC mapping to (reference angle, count) pairs collected on the simulated arm or read
// from a CSV, prints a table per sensor and writes the arm's calibration file
// (docs/calibration.md).

#include <QFileInfo>
#include <cmath>
#include <cstdio>

#include "cli_common.h"
#include "commands.h"
#include "core/calibration/arm_calibration.h"
#include "core/calibration/pairs_csv.h"
#include "core/calibration/sim_collection.h"
#include "core/sim/simulated_arm_factory.h"
#include "core/io/arm_file.h"
#include "core/model/units.h"

namespace cdhm::cli {
namespace {

double oneNumber(const QCommandLineParser& p, const char* option, double lo, double hi) {
  const std::vector<double> v = parseNumberList(p.value(option), option);
  if (v.size() != 1 || !(v[0] >= lo && v[0] <= hi))
    throw UsageError{std::string("--") + option + " takes one number in [" +
                     QString::number(lo).toStdString() + ", " + QString::number(hi).toStdString() +
                     "]"};
  return v[0];
}

int oneInteger(const QCommandLineParser& p, const char* option, int lo, int hi) {
  const double v = oneNumber(p, option, lo, hi);
  if (v != std::floor(v)) throw UsageError{std::string("--") + option + " takes an integer"};
  return static_cast<int>(v);
}

std::string boardText(const io::CalibrationSensor* s) {
  if (!s || s->board < 0) return "-";
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%02X/%d", s->board, s->channel);
  return buf;
}

// The per-sensor table; with `truth` (simulated arm) also the true mapping and the largest angle
// error of the fitted mapping over ±`range_deg`.
void printTable(const calibration::ArmCalibration& cal, const io::CalibrationFile* file,
                const std::vector<model::SensorCalibration>* truth, double range_deg) {
  std::printf("%-14s %-8s %10s %10s %8s %8s %8s %5s %4s", "sensor", "board/ch", "gain c/deg",
              "offset c", "rms deg", "max deg", "deg/c", "used", "rej");
  if (truth) std::printf(" %10s %10s %9s", "true gain", "true off", "err deg");
  std::printf("  %s\n", "status");
  for (const calibration::SensorFit& f : cal.fits) {
    const io::CalibrationSensor* s = file ? &file->sensors[static_cast<size_t>(f.sensor)] : nullptr;
    std::printf("%-14s %-8s ", io::sensorName(f.sensor).c_str(), boardText(s).c_str());
    if (f.status == calibration::FitStatus::kRefused) {
      std::printf("refused: %s\n", f.refusal.c_str());
      continue;
    }
    std::printf("%10.4f %10.2f %8.4f %8.4f %8.5f %5d %4zu", f.mapping.gain_counts_per_deg,
                f.mapping.offset_counts, f.residual_rms_deg, f.max_error_deg,
                f.resolution_deg_per_count, f.points_used, f.rejected.size());
    if (truth) {
      const model::SensorCalibration& t = (*truth)[static_cast<size_t>(f.sensor)];
      // Angle error of the fitted mapping against the true one, largest at an end of the range.
      double err = 0;
      for (double a : {-range_deg, range_deg})
        err = std::max(err, std::abs(f.angleDeg(t.offset_counts + t.gain_counts_per_deg * a) - a));
      std::printf(" %10.4f %10.2f %9.4f", t.gain_counts_per_deg, t.offset_counts, err);
    }
    if (f.usable()) {
      std::printf("  ok\n");
    } else {
      std::string why;
      for (const std::string& fl : f.flags) why += (why.empty() ? "" : "; ") + fl;
      std::printf("  POOR: %s\n", why.c_str());
    }
  }
}

void addCalibrateOptions(QCommandLineParser& parser) {
  parser.setApplicationDescription(
      "Fits every joint sensor's ADC mapping (counts = offset + gain x angle) to (reference angle, "
      "count) pairs by least squares, rejecting outliers, prints a table per sensor and writes the "
      "arm's calibration file. Exit status 0: every sensor usable; 1: written, but some sensors "
      "are "
      "flagged poor; 2: bad input or a refused data set (nothing written).");
  parser.addOption(
      {"sim", "Collect the pairs on the simulated arm (true angles from the simulator)."});
  parser.addOption({"data", "Fit recorded pairs: CSV with columns joint,axis,reference_deg,counts.",
                    "PAIRS.csv"});
  parser.addOption({"out", "The calibration file to write.", "CAL.json"});
  parser.addOption({"arm", "Arm file (default: the shipped SJTU arm).", "ARM.json"});
  parser.addOption({"seed", "--sim: the simulator's seed (default: the arm file's).", "N"});
  parser.addOption(
      {"sensor-error",
       "--sim: the simulated sensors' true gain and offset differ from the arm file's by a "
       "Gaussian of this spread (σ), drawn with the seed (default: the arm file's sim section).",
       "GAIN_PCT,OFFSET_COUNTS"});
  parser.addOption({"amplitude-deg", "--sim: sweep each axis over ±A degrees (default 20).", "A"});
  parser.addOption({"levels", "--sim: poses per axis (default 9).", "N"});
  parser.addOption({"samples", "--sim: samples per pose (default 20).", "N"});
  parser.addOption({"pairs-out", "--sim: also write the collected pairs as CSV.", "PAIRS.csv"});
  parser.addOption(
      {"max-residual-deg", "Flag a sensor poor above this residual RMS (default 0.05).", "DEG"});
  parser.addOption({"outlier-k", "Reject points beyond k x robust sigma (default 5).", "K"});
  parser.addOption({"min-points", "Refuse a sensor with fewer points (default 10).", "N"});
  parser.addOption(
      {"min-span-deg", "Refuse a sensor whose reference angles span less (default 5).", "DEG"});
}

calibration::FitOptions fitOptionsOf(const QCommandLineParser& parser, const model::ArmModel& arm) {
  calibration::FitOptions fit;
  fit.max_count = arm.sensors.maxCount();
  if (parser.isSet("max-residual-deg"))
    fit.max_residual_rms_deg = oneNumber(parser, "max-residual-deg", 1e-6, 10);
  if (parser.isSet("outlier-k")) fit.outlier_k = oneNumber(parser, "outlier-k", 1, 100);
  if (parser.isSet("min-points")) fit.min_points = oneInteger(parser, "min-points", 3, 1000000);
  if (parser.isSet("min-span-deg")) fit.min_span_deg = oneNumber(parser, "min-span-deg", 0, 180);
  return fit;
}

// Where the pairs came from and how, for the table and the file.
struct Pairs {
  calibration::ArmPoints points;
  calibration::SimCollection collected;  // --sim: with the simulated sensors' truth
  std::string method, where;
};

// --sim: the pairs collected on a simulator of `arm` (its seed and sensor errors as the options say).
Pairs collectOnSim(const QCommandLineParser& parser, model::ArmModel& arm, double range_deg) {
  Pairs p;
  if (parser.isSet("seed")) arm.sim.seed = static_cast<unsigned>(oneInteger(parser, "seed", 0, 2000000000));
  if (parser.isSet("sensor-error")) {
    const std::vector<double> e = parseNumberList(parser.value("sensor-error"), "sensor-error");
    if (e.size() != 2 || !(e[0] >= 0 && e[0] <= 50) || !(e[1] >= 0 && e[1] <= 1000))
      throw UsageError{
          "--sensor-error takes GAIN_PCT,OFFSET_COUNTS: a gain spread in [0, 50] % and an offset "
          "spread in [0, 1000] counts"};
    arm.sim.sensor_gain_spread = e[0] / 100.0;
    arm.sim.sensor_offset_spread_counts = e[1];
  }
  calibration::SimCollectionOptions so;
  if (parser.isSet("amplitude-deg")) so.amplitude_deg = oneNumber(parser, "amplitude-deg", 1, range_deg + 1e-9);
  if (parser.isSet("levels")) so.levels = oneInteger(parser, "levels", 2, 100);
  if (parser.isSet("samples")) so.samples_per_pose = oneInteger(parser, "samples", 1, 10000);
  p.collected = calibration::collectOnSimulatedArm(arm, sim::simulatedArmFactory(), so);
  p.points = p.collected.points;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "simulated arm: true angles from the simulator (seed %u, sensor gain spread %g %%, offset "
                "spread %g counts); each axis swept over +-%g deg in %d poses, %d samples per pose",
                arm.sim.seed, 100.0 * arm.sim.sensor_gain_spread, arm.sim.sensor_offset_spread_counts,
                so.amplitude_deg, so.levels, so.samples_per_pose);
  p.method = buf;
  p.where = "the simulated arm";
  if (parser.isSet("pairs-out")) calibration::writePairsCsv(parser.value("pairs-out").toStdString(), p.points);
  return p;
}

}  // namespace

int calibrateCommand(const QStringList& args) {
  QCommandLineParser parser;
  addCalibrateOptions(parser);
  if (!parseArguments(parser, args, 0)) return kOk;
  const bool sim = parser.isSet("sim");
  if (sim == parser.isSet("data")) throw UsageError{"give one of --sim or --data PAIRS.csv"};
  if (!parser.isSet("out")) throw UsageError{"missing --out CAL.json"};
  for (const char* o : {"seed", "sensor-error", "amplitude-deg", "levels", "samples", "pairs-out"})
    if (!sim && parser.isSet(o)) throw UsageError{std::string("--") + o + " applies to --sim only"};

  const std::string arm_path =
      parser.isSet("arm") ? parser.value("arm").toStdString() : io::defaultArmFilePath();
  io::ArmFile arm_file = io::loadArmFileWithBusMap(arm_path);
  model::ArmModel arm = arm_file.model;

  const calibration::FitOptions fit = fitOptionsOf(parser, arm);

  const double range_deg = arm.controller.soft_limit_rad * kRadToDeg;
  Pairs pairs;
  if (sim) {
    pairs = collectOnSim(parser, arm, range_deg);
  } else {
    pairs.where = parser.value("data").toStdString();
    pairs.points = calibration::readPairsCsv(pairs.where, arm.joints());
    pairs.method = "recorded pairs: " + QFileInfo(QString::fromStdString(pairs.where)).fileName().toStdString();
  }
  const calibration::ArmPoints& points = pairs.points;
  const calibration::SimCollection& collected = pairs.collected;
  const std::string& method = pairs.method;
  const std::string& where = pairs.where;

  const calibration::ArmCalibration cal = calibration::fitArm(points, fit);
  std::printf("calibration of \"%s\" from %s\n", arm.name.c_str(), where.c_str());
  if (sim) std::printf("%d poses, %.1f s simulated\n", collected.poses, collected.sim_time_s);
  // A refused data set: the table says which sensors, stderr why; nothing is written.
  if (!cal.refused().empty()) {
    printTable(cal, nullptr, sim ? &collected.truth : nullptr, range_deg);
    for (const calibration::SensorFit& f : cal.fits)
      if (f.status == calibration::FitStatus::kRefused)
        std::fprintf(stderr, "cdhm calibrate: %s: %s: %s\n", where.c_str(),
                     io::sensorName(f.sensor).c_str(), f.refusal.c_str());
    std::fprintf(stderr, "cdhm calibrate: %zu of %zu sensors refused; %s not written\n",
                 cal.refused().size(), cal.fits.size(), qPrintable(parser.value("out")));
    return kBadInput;
  }
  const io::CalibrationFile file = calibration::toCalibrationFile(
      cal, arm, arm_file.bus_map ? calibration::wiringOf(*arm_file.bus_map, arm.angles()) : std::vector<calibration::SensorWiring>{},
      method);
  printTable(cal, &file, sim ? &collected.truth : nullptr, range_deg);
  io::saveCalibrationFile(parser.value("out").toStdString(), file);
  std::printf("wrote %s\n", qPrintable(parser.value("out")));
  const std::vector<int> poor = cal.poor();
  if (!poor.empty()) {
    std::string names;
    for (int s : poor) names += (names.empty() ? "" : ", ") + io::sensorName(s);
    std::fprintf(stderr,
                 "cdhm calibrate: flagged poor, recorded as not usable: %s; an arm file using this "
                 "calibration is refused unless \"accept_poor\": true is set on them\n",
                 names.c_str());
    return kFailure;
  }
  return kOk;
}

}  // namespace cdhm::cli
