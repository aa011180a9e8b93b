// The arm-file loader (core/io/arm_file.h) on untrusted bytes, through loadArmFileFromBytes: the
// same loader as loadArmFile after the file is read.
//
// Properties: nothing crashes, reads out of bounds or hits undefined behaviour; a refusal is an
// io::InputError naming this file and giving a reason (any other exception escapes and libFuzzer
// reports it); an accepted arm validates, and its kinematics at the straight pose and at its
// joint limits is finite. A `sensors.calibration_file` is read relative to the working directory
// (scripts/fuzz.sh runs the targets in an empty one).

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/model/kinematics.h"
#include "tests/fuzz/fuzz_check.h"

namespace {
constexpr const char* kName = "fuzz-arm.json";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  cdhm::io::ArmFile arm;
  try {
    arm = cdhm::io::loadArmFileFromBytes(kName, bytes);
  } catch (const cdhm::io::InputError& e) {
    FUZZ_CHECK(!e.reason().empty(), "refused without a reason: %s", e.what());
    // The arm file itself, or the calibration file it names.
    FUZZ_CHECK(!e.file().empty(), "the refusal names no file: %s", e.what());
    return 0;
  }
  const cdhm::model::ArmModel& m = arm.model;
  FUZZ_CHECK(cdhm::model::validate(m).empty(), "an accepted arm does not validate");
  FUZZ_CHECK(m.joints() > 0 && m.cables() == 3 * m.joints(), "joints %d cables %d", m.joints(),
             m.cables());
  FUZZ_CHECK(static_cast<int>(m.sensors.calibration.size()) == m.angles(),
             "%zu sensor mappings for %d angles", m.sensors.calibration.size(), m.angles());
  // Kinematics straight and at the joint limits.
  cdhm::model::ArmPose pose;
  pose.resize(m.joints());
  Eigen::VectorXd lengths(m.cables());
  for (const double angle : {0.0, m.geometry.joint_limit_rad, -m.geometry.joint_limit_rad}) {
    const Eigen::VectorXd angles = Eigen::VectorXd::Constant(m.angles(), angle);
    cdhm::model::forwardKinematics(m, angles, m.feed.travel_min_m, pose);
    FUZZ_CHECK(pose.tip_m.allFinite(), "tip not finite at %g rad", angle);
    cdhm::model::cablePathLengths(m, angles, lengths);
    FUZZ_CHECK(lengths.allFinite(), "cable path lengths not finite at %g rad", angle);
  }
  return 0;
}
