#pragma once
// Degrees and radians, one pair of names for the whole tree: x_deg · kDegToRad is radians,
// x_rad · kRadToDeg is degrees. (Files used to define their own kDeg or kRad, some as π/180 and
// some as 180/π.)

#include <numbers>

namespace cdhm {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

}  // namespace cdhm
