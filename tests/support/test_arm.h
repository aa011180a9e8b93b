#pragma once
// The shipped arm file, loaded once per test binary.

#include <string>

#include "core/io/arm_file.h"

namespace cdhm::test {

// Appended, not `std::string(…) + "/" + rel`: with the tests' precompiled header gcc 12 inlines that
// into a false -Warray-bounds (a known gcc 12 diagnostic on std::string's operator+).
inline std::string resourcePath(const std::string& rel) {
  std::string path = CDHM_RESOURCE_DIR;
  path += '/';
  path += rel;
  return path;
}

inline const model::ArmModel& defaultArm() {
  static const model::ArmModel arm = io::loadArmFile(resourcePath("arms/sjtu-cdhm12.json"));
  return arm;
}

}  // namespace cdhm::test
