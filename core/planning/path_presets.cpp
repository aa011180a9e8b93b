#include "core/planning/path_presets.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

namespace cdhm::planning {

namespace {

constexpr double kSampleAngle_rad = std::numbers::pi / 180.0;
constexpr double kSampleSpacing_m = 0.01;

// Samples curve(φ), φ ∈ [0, end], into waypoints `count` + 1, clamped to the exact end tangents.
Path sampled(const std::function<Eigen::Vector3d(double)>& curve, double end, int count,
             const Eigen::Vector3d& end_tangent) {
  PathSpec spec;
  spec.waypoints_m.reserve(count + 1);
  for (int i = 0; i <= count; ++i) spec.waypoints_m.push_back(curve(end * i / count));
  spec.start_tangent = Eigen::Vector3d::UnitX();
  spec.end_tangent = end_tangent;
  return Path(std::move(spec));
}

int samples(double turn_rad, double length_m) {
  return std::max({2, static_cast<int>(std::ceil(std::abs(turn_rad) / kSampleAngle_rad)),
                   static_cast<int>(std::ceil(length_m / kSampleSpacing_m))});
}

void requirePositive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string(what) + " must be a positive finite number");
}

}  // namespace

Path straightPath(double length_m, double start_x_m) {
  requirePositive(length_m, "straightPath: length_m");
  PathSpec spec;
  spec.waypoints_m = {Eigen::Vector3d(start_x_m, 0, 0),
                      Eigen::Vector3d(start_x_m + length_m, 0, 0)};
  return Path(std::move(spec));
}

Path arcPath(double radius_m, double angle_rad, double start_x_m) {
  requirePositive(radius_m, "arcPath: radius_m");
  if (!(std::abs(angle_rad) > 0.0) || std::abs(angle_rad) > 2.0 * std::numbers::pi)
    throw std::invalid_argument("arcPath: angle_rad must be non-zero and at most 2π in size");
  const double side = angle_rad > 0 ? 1.0 : -1.0;
  const double turn = std::abs(angle_rad);
  const auto curve = [=](double phi) -> Eigen::Vector3d {
    return Eigen::Vector3d(start_x_m + radius_m * std::sin(phi),
                           side * radius_m * (1.0 - std::cos(phi)), 0.0);
  };
  return sampled(curve, turn, samples(turn, radius_m * turn),
                 Eigen::Vector3d(std::cos(turn), side * std::sin(turn), 0.0));
}

Path sCurvePath(double length_m, double offset_m, double start_x_m) {
  requirePositive(length_m, "sCurvePath: length_m");
  if (!std::isfinite(offset_m)) throw std::invalid_argument("sCurvePath: offset_m must be finite");
  const double two_pi = 2.0 * std::numbers::pi;
  const auto curve = [=](double x) -> Eigen::Vector3d {
    return Eigen::Vector3d(
        start_x_m + x, offset_m * (x / length_m - std::sin(two_pi * x / length_m) / two_pi), 0.0);
  };
  return sampled(curve, length_m, samples(0.0, length_m), Eigen::Vector3d::UnitX());
}

Path helixPath(double radius_m, double rise_per_turn_m, double turns, double start_x_m) {
  requirePositive(radius_m, "helixPath: radius_m");
  requirePositive(rise_per_turn_m, "helixPath: rise_per_turn_m");
  requirePositive(turns, "helixPath: turns");
  // The helix about z, H(φ) = (R sin φ, R(1 − cos φ), c φ), leaves the origin along (R, 0, c);
  // a rotation about y by γ = atan2(c, R) turns that direction onto +x.
  const double c = rise_per_turn_m / (2.0 * std::numbers::pi);
  const double gamma = std::atan2(c, radius_m);
  const double cg = std::cos(gamma), sg = std::sin(gamma);
  const auto rotate = [=](const Eigen::Vector3d& v) -> Eigen::Vector3d {
    return Eigen::Vector3d(cg * v.x() + sg * v.z(), v.y(), -sg * v.x() + cg * v.z());
  };
  // (An explicit return type: `a + b` of Eigen is an expression that must not outlive a and b.)
  const auto curve = [=](double phi) -> Eigen::Vector3d {
    return Eigen::Vector3d(start_x_m, 0, 0) +
           rotate(Eigen::Vector3d(radius_m * std::sin(phi), radius_m * (1.0 - std::cos(phi)),
                                  c * phi));
  };
  const double end = 2.0 * std::numbers::pi * turns;
  const Eigen::Vector3d end_tangent =
      rotate(Eigen::Vector3d(radius_m * std::cos(end), radius_m * std::sin(end), c));
  return sampled(curve, end, samples(end, end * std::hypot(radius_m, c)), end_tangent);
}

Path paperLikePath(double start_x_m) {
  PathSpec spec;
  // Offsets from the start (x forward, y left, z up), in m; waypoints 1..6 carry the markers.
  const Eigen::Vector3d start(start_x_m, 0, 0);
  // Lateral y = 0.15·sin²(πx/1.25) (left, then back), climbing z = 0.11·(1 − cos(πx/1.1)).
  constexpr double kOffsets[8][3] = {
      {0.000, 0.000, 0.000}, {0.155, 0.022, 0.011}, {0.310, 0.074, 0.040}, {0.465, 0.127, 0.084},
      {0.620, 0.150, 0.132}, {0.775, 0.130, 0.176}, {0.925, 0.080, 0.207}, {1.090, 0.023, 0.220}};
  for (const auto& d : kOffsets)
    spec.waypoints_m.push_back(start + Eigen::Vector3d(d[0], d[1], d[2]));
  for (int m = 1; m <= 6; ++m) spec.markers.push_back(MarkerSpec{"M" + std::to_string(m), m});
  return Path(std::move(spec));
}

std::optional<Path> namedPreset(const std::string& name, double start_x_m) {
  if (name == "straight") return straightPath(1.0, start_x_m);
  if (name == "arc") return arcPath(1.5, 35.0 * std::numbers::pi / 180.0, start_x_m);
  if (name == "s-curve") return sCurvePath(1.0, 0.1, start_x_m);
  if (name == "helix") return helixPath(1.0, 2.0, 0.2, start_x_m);
  if (name == "paper-like") return paperLikePath(start_x_m);
  return std::nullopt;
}

std::string presetNames() { return "straight, arc, s-curve, helix, paper-like"; }

}  // namespace cdhm::planning

