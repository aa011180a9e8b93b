#pragma once
// The shipped arm file, loaded once per test binary.

#include <string>

#include "core/io/arm_file.h"

namespace cdhm::test {

inline std::string resourcePath(const std::string& rel) { return std::string(CDHM_RESOURCE_DIR) + "/" + rel; }

inline const model::ArmModel& defaultArm() {
  static const model::ArmModel arm = io::loadArmFile(resourcePath("arms/sjtu-cdhm12.json"));
  return arm;
}

}  // namespace cdhm::test
