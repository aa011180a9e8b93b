#pragma once
// An independent clearance for the tests: the distance from points sampled every 0.2 mm along a
// capsule's axis to each solid, by the solids' own formulas (no FCL, no tessellation), minus the
// capsule's radius. The sampled minimum is at most 0.1 mm above the true one (distance is
// 1-Lipschitz), and exact for the solid primitives.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/env/arm_body.h"
#include "core/env/environment.h"

namespace cdhm::env::test {

// Distance from p to the solid (0 inside).
inline double pointToSolid(const Solid& s, const Eigen::Vector3d& p) {
  auto axial = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& q, double& along, double& radial) {
    const Eigen::Vector3d t = (b - a).normalized();
    along = (q - a).dot(t);
    radial = ((q - a) - along * t).norm();
    return (b - a).norm();
  };
  double s_ax = 0, rho = 0;
  switch (s.shape) {
    case Solid::Shape::kBox: {
      const Eigen::Vector3d q = s.rotation.transpose() * (p - s.center_m);
      return (q.cwiseAbs() - 0.5 * s.size_m).cwiseMax(0.0).norm();
    }
    case Solid::Shape::kSphere: return std::max(0.0, (p - s.center_m).norm() - s.radius_m);
    case Solid::Shape::kCapsule: {
      const double len = axial(s.from_m, s.to_m, p, s_ax, rho);
      const double c = std::clamp(s_ax, 0.0, len);
      return std::max(0.0, std::hypot(s_ax - c, rho) - s.radius_m);
    }
    case Solid::Shape::kCylinder:
    case Solid::Shape::kTube: {
      const double len = axial(s.from_m, s.to_m, p, s_ax, rho);
      const double da = std::max({-s_ax, s_ax - len, 0.0});
      const double dr = s.shape == Solid::Shape::kCylinder ? std::max(rho - s.radius_m, 0.0)
                                                            : std::max({s.inner_radius_m - rho, rho - s.outerRadius(), 0.0});
      return std::hypot(da, dr);
    }
    case Solid::Shape::kTubeBend: {
      const Eigen::Vector3d c = s.bendCenter(), b = s.start_dir.cross(s.turn_dir);
      const Eigen::Vector3d w = p - c;
      const double z = w.dot(b);
      const Eigen::Vector3d wp = w - z * b;
      double phi = std::atan2(wp.dot(s.start_dir), -wp.dot(s.turn_dir));
      if (phi < 0) phi += 2 * M_PI;
      double best = std::numeric_limits<double>::infinity();
      if (phi <= s.angle_rad) {  // in the bend's sector: the annulus in this half-plane
        const double q = std::hypot(wp.norm() - s.bend_radius_m, z);
        best = std::max({s.inner_radius_m - q, q - s.outerRadius(), 0.0});
      }
      for (double end : {0.0, s.angle_rad}) {  // the flat rings at both ends
        const Eigen::Vector3d e = s.bendPoint(end), n = s.bendTangent(end);
        const double h = (p - e).dot(n);
        const double r = ((p - e) - h * n).norm();
        best = std::min(best, std::hypot(h, std::max({s.inner_radius_m - r, r - s.outerRadius(), 0.0})));
      }
      return best;
    }
    case Solid::Shape::kMesh: break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// An environment of one sphere called "ball".
inline Environment oneBall(const Eigen::Vector3d& center_m, double radius_m) {
  Environment env;
  Solid ball;
  ball.name = "ball";
  ball.shape = Solid::Shape::kSphere;
  ball.center_m = center_m;
  ball.radius_m = radius_m;
  env.solids.push_back(ball);
  return env;
}

/// The least distance between the capsule and the solid, sampled every `step_m` along its axis.
inline double capsuleToSolid(const Capsule& c, const Solid& s, double step_m = 2e-4) {
  const double len = (c.b - c.a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= n; ++k) best = std::min(best, pointToSolid(s, c.a + (c.b - c.a) * (double(k) / n)));
  return best - c.radius_m;
}

}  // namespace cdhm::env::test
