#include "core/env/hollow_distance.h"

#include <algorithm>
#include <cmath>

namespace cdhm::env {
namespace {

// Signed distance from (x, y) to the rectangle [x0, x1] × [y0, y1], and its nearest boundary point.
double rectangle(double x, double y, double x0, double x1, double y0, double y1, double& cx, double& cy) {
  const double hx = 0.5 * (x1 - x0), hy = 0.5 * (y1 - y0);
  const double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
  const double qx = std::abs(x - mx) - hx, qy = std::abs(y - my) - hy;
  if (qx > 0 || qy > 0) {  // outside: the clamped point
    cx = std::clamp(x, x0, x1);
    cy = std::clamp(y, y0, y1);
    return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  }
  cx = x;
  cy = y;
  if (qx > qy) cx = x < mx ? x0 : x1;  // inside: the nearer side
  else cy = y < my ? y0 : y1;
  return std::max(qx, qy);
}

// A unit vector normal to t (for a point on the axis, where any radial direction is as near).
Eigen::Vector3d anyNormal(const Eigen::Vector3d& t) {
  const Eigen::Vector3d a = std::abs(t.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return t.cross(a).normalized();
}

// The flat ring of a bend's end at centreline point e with normal n (a disk of radii ri..ro).
double ring(const Solid& s, const Eigen::Vector3d& e, const Eigen::Vector3d& n, const Eigen::Vector3d& p,
            Eigen::Vector3d& closest) {
  const double h = (p - e).dot(n);
  const Eigen::Vector3d in_plane = (p - e) - h * n;
  const double r = in_plane.norm();
  const Eigen::Vector3d u = r > 1e-12 ? Eigen::Vector3d(in_plane / r) : anyNormal(n);
  const double rc = std::clamp(r, s.inner_radius_m, s.outerRadius());
  closest = e + rc * u;
  return std::hypot(h, r - rc);
}

double tube(const Solid& s, const Eigen::Vector3d& p, Eigen::Vector3d& closest) {
  const Eigen::Vector3d d = s.to_m - s.from_m;
  const double len = d.norm();
  const Eigen::Vector3d t = d / len;
  const double along = (p - s.from_m).dot(t);
  const Eigen::Vector3d radial = (p - s.from_m) - along * t;
  const double rho = radial.norm();
  const Eigen::Vector3d u = rho > 1e-12 ? Eigen::Vector3d(radial / rho) : anyNormal(t);
  double cs = 0, cr = 0;
  const double sd = rectangle(along, rho, 0.0, len, s.inner_radius_m, s.outerRadius(), cs, cr);
  closest = s.from_m + cs * t + cr * u;
  return sd;
}

double bend(const Solid& s, const Eigen::Vector3d& p, Eigen::Vector3d& closest) {
  const Eigen::Vector3d c = s.bendCenter(), b = s.start_dir.cross(s.turn_dir);
  const Eigen::Vector3d w = p - c;
  const double z = w.dot(b);
  const Eigen::Vector3d wp = w - z * b;
  const double rho = wp.norm();
  double phi = std::atan2(wp.dot(s.start_dir), -wp.dot(s.turn_dir));
  if (phi < 0) phi += 2.0 * 3.14159265358979323846;
  Eigen::Vector3d at_end;
  const double d0 = ring(s, s.bendPoint(0.0), s.bendTangent(0.0), p, closest);
  const double d1 = ring(s, s.bendEnd(), s.bendEndDir(), p, at_end);
  double best = d0;
  if (d1 < d0) {
    best = d1;
    closest = at_end;
  }
  if (phi > s.angle_rad || rho < 1e-12) return best;  // beyond the ends: a ring is the nearest
  // In the bend's sector: the annulus round the centreline in this point's half-plane.
  const Eigen::Vector3d n = wp / rho;
  const double qx = rho - s.bend_radius_m, q = std::hypot(qx, z);
  const double ex = q > 1e-12 ? qx / q : 1.0, ez = q > 1e-12 ? z / q : 0.0;
  const double sd = std::max(s.inner_radius_m - q, q - s.outerRadius());
  double rad = std::clamp(q, s.inner_radius_m, s.outerRadius());
  if (sd < 0) {
    rad = q - s.inner_radius_m < s.outerRadius() - q ? s.inner_radius_m : s.outerRadius();
    // Inside the wall: the end faces may be nearer than the curved ones.
    if (-sd > best) return -best;
  }
  closest = c + (s.bend_radius_m + ex * rad) * n + ez * rad * b;
  return sd;
}

}  // namespace

double pointToHollow(const Solid& s, const Eigen::Vector3d& p, Eigen::Vector3d& closest) {
  return s.shape == Solid::Shape::kTube ? tube(s, p, closest) : bend(s, p, closest);
}

double segmentToHollow(const Solid& s, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       Eigen::Vector3d& on_segment, Eigen::Vector3d& on_solid) {
  constexpr int kSamples = 16;
  Eigen::Vector3d c;
  auto f = [&](double t) { return pointToHollow(s, a + t * (b - a), c); };
  int best_k = 0;
  double best = f(0.0);
  for (int k = 1; k < kSamples; ++k) {
    const double v = f(static_cast<double>(k) / (kSamples - 1));
    if (v < best) {
      best = v;
      best_k = k;
    }
  }
  // Golden-section search on the samples either side of the best.
  double lo = std::max(0, best_k - 1) / double(kSamples - 1), hi = std::min(kSamples - 1, best_k + 1) / double(kSamples - 1);
  constexpr double kG = 0.6180339887498949;
  double x1 = hi - kG * (hi - lo), x2 = lo + kG * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 24; ++it) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kG * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kG * (hi - lo);
      f2 = f(x2);
    }
  }
  double t = f1 < f2 ? x1 : x2;
  double v = std::min(f1, f2);
  if (best < v) {  // a sampled point (an end of the segment) is as far as the search got
    t = static_cast<double>(best_k) / (kSamples - 1);
    v = best;
  }
  on_segment = a + t * (b - a);
  pointToHollow(s, on_segment, on_solid);
  return v;
}

}  // namespace cdhm::env
