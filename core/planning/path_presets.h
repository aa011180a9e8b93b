#pragma once
// Ready-made paths. Every preset starts at (start_x_m, 0, 0) on the feed axis and leaves it along
// +x (no corner where the arm's straight part meets the path); place it in front of the arm's tip
// with `straightTipX` (tip_following_planner.h) to begin tip following from the straight arm.
// Curves that are not splines by nature (arc, helix, S-curve) are sampled at least every 1° of turn
// and every 10 mm and splined with their exact end tangents: the spline is within about 1e-9 m of
// the analytic curve.

#include <optional>
#include <string>

#include "core/planning/path.h"

namespace cdhm::planning {

/// A straight path of `length_m` along +x.
Path straightPath(double length_m, double start_x_m = 0.0);

/// A planar arc in the x–y plane of radius `radius_m` turning through `angle_rad` (> 0 toward +y,
/// < 0 toward −y), tangent to +x at its start. Throws std::invalid_argument for radius ≤ 0 or a
/// turn of 0 or of more than 2π.
Path arcPath(double radius_m, double angle_rad, double start_x_m = 0.0);

/// An S-curve in the x–y plane: over `length_m` along x it moves sideways by `offset_m` (> 0 toward
/// +y), y(x) = offset·(x/L − sin(2πx/L)/(2π)); curvature 0 and tangent +x at both ends. Its largest
/// curvature is about 2π·|offset|/L².
Path sCurvePath(double length_m, double offset_m, double start_x_m = 0.0);

/// A circular helix of radius `radius_m` rising `rise_per_turn_m` per turn over `turns` turns, its
/// axis tilted in the x–z plane so that it leaves the start along +x, turning toward +y and
/// climbing toward +z (both angles of every joint are used). Curvature R/(R² + c²), torsion c/(R² +
/// c²) with c = rise/(2π).
Path helixPath(double radius_m, double rise_per_turn_m, double turns, double start_x_m = 0.0);

/// A 3D curve of 1.16 m like the trajectory of the paper's Fig. 12: from the start it bends left
/// and up, then back to the right while still climbing (0.15 m to the left at most, 0.22 m up at
/// the end), through six markers "M1".."M6" (waypoints 1..6) at arc lengths 0.16, 0.32, 0.49, 0.66,
/// 0.82 and 0.98 m, so that a tip entering it at f_b = 0 visits all six within 1 m of feed.
/// Curvature at most 2.4 1/m (at its start); the paper's arm follows it with every angle below 15°.
Path paperLikePath(double start_x_m = 0.0);

/// The presets by name, with fixed sizes an operator can start from (the console's list, the
/// experiment files' `"preset"`): "straight" (1 m), "arc" (R 1.5 m turning 35° to the left),
/// "s-curve" (1 m long, 0.1 m sideways), "helix" (R 1 m, 2 m rise per turn, 0.2 turns),
/// "paper-like" (paperLikePath). nullopt for an unknown name.
std::optional<Path> namedPreset(const std::string& name, double start_x_m = 0.0);
/// The names namedPreset knows, comma-separated.
std::string presetNames();

}  // namespace cdhm::planning
