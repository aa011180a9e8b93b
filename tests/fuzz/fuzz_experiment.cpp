// The experiment loader (core/experiment/experiment.h) on untrusted bytes, through
// loadExperimentFromBytes, checked against the shipped arm: the same loader as loadExperiment after
// the file is read.
//
// Properties: nothing crashes, reads out of bounds, hits undefined behaviour or hangs; a refusal is
// an io::InputError naming this file and giving a reason; an accepted experiment asks for angles
// inside its soft limit at every time (targets plus every waveform at its peaks), and its path, if
// any, builds a spline or is refused with a PathError. A path section's `file` is read relative to
// the working directory (scripts/fuzz.sh runs the targets in an empty one).

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/planning/path.h"
#include "core/experiment/experiment.h"
#include "tests/fuzz/fuzz_check.h"

namespace {
constexpr const char* kName = "fuzz-experiment.json";

const cdhm::model::ArmModel& shippedArm() {
  static const cdhm::model::ArmModel arm =
      cdhm::io::loadArmFile(CDHM_RESOURCE_DIR "/arms/sjtu-cdhm12.json");
  return arm;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using cdhm::experiment::Experiment;
  const cdhm::model::ArmModel& arm = shippedArm();
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  Experiment e;
  try {
    e = cdhm::experiment::loadExperimentFromBytes(kName, bytes, arm);
  } catch (const cdhm::io::InputError& err) {
    FUZZ_CHECK(!err.reason().empty(), "refused without a reason: %s", err.what());
    FUZZ_CHECK(!err.file().empty(), "the refusal names no file: %s", err.what());
    return 0;
  }
  FUZZ_CHECK(e.duration_s > 0 && std::isfinite(e.duration_s), "duration %g", e.duration_s);
  for (int j : e.movedJoints())
    FUZZ_CHECK(j >= 1 && j <= arm.joints(), "moves joint %d of %d", j, arm.joints());

  // Every time the desired angles can peak: the target steps, each waveform's quarter and
  // three-quarter periods (its extremes), and an even grid.
  std::vector<double> times;
  for (const auto& s : e.targets) times.push_back(s.t_s);
  for (const auto& f : e.waveforms) {
    for (int k = 0; k < 8 && k < f.cycles; ++k) {
      times.push_back(f.start_s + (k + 0.25) * f.period_s);
      times.push_back(f.start_s + (k + 0.75) * f.period_s);
    }
    times.push_back(f.start_s);
    times.push_back(f.end_s());
  }
  for (int k = 0; k <= 64; ++k) times.push_back(e.duration_s * k / 64.0);
  Eigen::VectorXd desired(arm.angles());
  const double limit = e.controller.soft_limit_rad + 1e-9;
  for (double t : times) {
    e.desiredAt(t, desired);
    FUZZ_CHECK(desired.allFinite(), "desired angles not finite at %g s", t);
    FUZZ_CHECK(desired.cwiseAbs().maxCoeff() <= limit,
               "desired angle %g deg beyond the soft limit of %g deg at t = %g s",
               desired.cwiseAbs().maxCoeff() * 180 / M_PI, e.controller.soft_limit_rad * 180 / M_PI,
               t);
  }

  if (e.path) {
    try {
      const cdhm::planning::Path path(e.path->spec);
      FUZZ_CHECK(!(path.length() < 0), "negative path length");
    } catch (const cdhm::planning::PathError& err) {
      FUZZ_CHECK(!err.reason().empty(), "the spline is refused without a reason");
    }
  }
  return 0;
}
