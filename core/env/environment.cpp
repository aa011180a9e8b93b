#include "core/env/environment.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cdhm::env {
namespace {

constexpr double kPi = std::numbers::pi;

// Two unit vectors normal to `t` (unit) and to each other, (t, u, v) right-handed.
void normals(const Eigen::Vector3d& t, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  const Eigen::Vector3d a = std::abs(t.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  u = t.cross(a).normalized();
  v = t.cross(u);
}

// A circle of the sweep: centre, the two axes of its plane, radius.
struct Ring {
  Eigen::Vector3d c, u, v;
};

// Appends `n` vertices on the ring at radius r; returns the index of the first.
int addRing(TriangleMesh& m, const Ring& ring, double r, int n) {
  const int first = static_cast<int>(m.vertices.size());
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * kPi * k / n;
    m.vertices.push_back(ring.c + r * (std::cos(a) * ring.u + std::sin(a) * ring.v));
  }
  return first;
}

// Quads between two rings of n vertices each; `flip` turns the winding (an inner wall faces the axis).
void joinRings(TriangleMesh& m, int a, int b, int n, bool flip) {
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    if (!flip) {
      m.triangles.emplace_back(a + k, a + k1, b + k1);
      m.triangles.emplace_back(a + k, b + k1, b + k);
    } else {
      m.triangles.emplace_back(a + k, b + k1, a + k1);
      m.triangles.emplace_back(a + k, b + k, b + k1);
    }
  }
}

// A fan from a centre vertex to a ring (a disk closing a cylinder's end).
void capRing(TriangleMesh& m, const Eigen::Vector3d& centre, int ring, int n, bool flip) {
  const int c = static_cast<int>(m.vertices.size());
  m.vertices.push_back(centre);
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    if (flip) m.triangles.emplace_back(c, ring + k1, ring + k);
    else m.triangles.emplace_back(c, ring + k, ring + k1);
  }
}

// A hollow swept along `rings` (a tube: two rings; a bend: many): inner and outer walls, end rings.
void hollow(TriangleMesh& m, const std::vector<Ring>& rings, double ri, double ro, int n) {
  std::vector<int> inner, outer;
  for (const Ring& r : rings) {
    inner.push_back(addRing(m, r, ri, n));
    outer.push_back(addRing(m, r, ro, n));
  }
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
    joinRings(m, outer[k], outer[k + 1], n, false);
    joinRings(m, inner[k], inner[k + 1], n, true);
  }
  joinRings(m, inner.front(), outer.front(), n, false);
  joinRings(m, inner.back(), outer.back(), n, true);
}

// A solid of revolution about a→b: rings at (axial offset, radius) profile points, closed at the ends.
void revolve(TriangleMesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const std::vector<std::pair<double, double>>& profile, int n) {
  const Eigen::Vector3d t = (b - a).normalized();
  Ring ring;
  normals(t, ring.u, ring.v);
  std::vector<int> rings;
  for (const auto& [s, r] : profile) {
    ring.c = a + s * t;
    rings.push_back(addRing(m, ring, r, n));
  }
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) joinRings(m, rings[k], rings[k + 1], n, false);
  capRing(m, a + profile.front().first * t, rings.front(), n, true);
  capRing(m, a + profile.back().first * t, rings.back(), n, false);
}

void box(TriangleMesh& m, const Solid& s) {
  const Eigen::Vector3d h = 0.5 * s.size_m;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z());
    m.vertices.push_back(s.center_m + s.rotation * corner);
  }
  // Two triangles per face, outward normals: −x, +x, −y, +y, −z, +z.
  const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
}

}  // namespace

std::shared_ptr<const Environment> physicsEnvironment(std::shared_ptr<const Environment> known,
                                                      std::shared_ptr<const Environment> hidden) {
  if (!hidden || hidden->solids.empty()) return known;
  if (!known) return hidden;
  auto both = std::make_shared<Environment>(*known);
  both->solids.insert(both->solids.end(), hidden->solids.begin(), hidden->solids.end());
  return both;
}

Eigen::Vector3d Solid::bendPoint(double phi) const {
  return bendCenter() + bend_radius_m * (-std::cos(phi) * turn_dir + std::sin(phi) * start_dir);
}

Eigen::Vector3d Solid::bendTangent(double phi) const {
  return std::cos(phi) * start_dir + std::sin(phi) * turn_dir;
}

int Environment::find(const std::string& n) const {
  for (std::size_t k = 0; k < solids.size(); ++k)
    if (solids[k].name == n) return static_cast<int>(k);
  return -1;
}

Eigen::AlignedBox3d Environment::bounds() const {
  Eigen::AlignedBox3d box;
  for (const Solid& s : solids)
    for (const Eigen::Vector3d& v : tessellate(s, 24).vertices) box.extend(v);
  return box;
}

const char* shapeName(Solid::Shape shape) {
  switch (shape) {
    case Solid::Shape::kBox: return "box";
    case Solid::Shape::kCylinder: return "cylinder";
    case Solid::Shape::kSphere: return "sphere";
    case Solid::Shape::kCapsule: return "capsule";
    case Solid::Shape::kTube: return "tube";
    case Solid::Shape::kTubeBend: return "tube_bend";
    case Solid::Shape::kMesh: return "mesh";
  }
  return "?";
}

TriangleMesh tessellate(const Solid& s, int n) {
  n = std::max(n, 8);
  TriangleMesh m;
  switch (s.shape) {
    case Solid::Shape::kBox: box(m, s); break;
    case Solid::Shape::kMesh: m = s.mesh; break;
    case Solid::Shape::kCylinder:
      revolve(m, s.from_m, s.to_m, {{0.0, s.radius_m}, {(s.to_m - s.from_m).norm(), s.radius_m}}, n);
      break;
    case Solid::Shape::kSphere:
    case Solid::Shape::kCapsule: {
      // Rings of a sphere's (or the capsule's two hemispheres') latitudes; the poles are the caps.
      const Eigen::Vector3d a = s.shape == Solid::Shape::kSphere ? s.center_m : s.from_m;
      const Eigen::Vector3d b = s.shape == Solid::Shape::kSphere ? Eigen::Vector3d(a + Eigen::Vector3d::UnitX() * 1e-9) : s.to_m;
      const double len = (b - a).norm();
      const int lat = n / 4;
      std::vector<std::pair<double, double>> profile;
      for (int k = 1; k <= lat; ++k) {  // the hemisphere at a, pole to equator
        const double th = kPi / 2 * (1.0 - static_cast<double>(k) / lat);
        profile.emplace_back(-s.radius_m * std::sin(th), s.radius_m * std::cos(th));
      }
      for (int k = 0; k < lat; ++k) {  // the one at b, equator to pole
        const double th = kPi / 2 * static_cast<double>(k) / lat;
        profile.emplace_back(len + s.radius_m * std::sin(th), s.radius_m * std::cos(th));
      }
      revolve(m, a, b, profile, n);
      break;
    }
    case Solid::Shape::kTube: {
      const Eigen::Vector3d t = (s.to_m - s.from_m).normalized();
      Ring r0{s.from_m, {}, {}};
      normals(t, r0.u, r0.v);
      Ring r1 = r0;
      r1.c = s.to_m;
      hollow(m, {r0, r1}, s.inner_radius_m, s.outerRadius(), n);
      break;
    }
    case Solid::Shape::kTubeBend: {
      const int along = std::max(4, static_cast<int>(std::ceil(s.angle_rad / (2 * kPi) * 2 * n)));
      const Eigen::Vector3d binormal = s.start_dir.cross(s.turn_dir);
      std::vector<Ring> rings;
      for (int k = 0; k <= along; ++k) {
        const double phi = s.angle_rad * k / along;
        const Eigen::Vector3d p = s.bendPoint(phi);
        rings.push_back({p, (p - s.bendCenter()).normalized(), binormal});
      }
      hollow(m, rings, s.inner_radius_m, s.outerRadius(), n);
      break;
    }
  }
  return m;
}

std::vector<ConvexBox> convexWallPieces(const Solid& s, int around, int along, double ring_length_m) {
  std::vector<ConvexBox> out;
  if (s.shape != Solid::Shape::kTube && s.shape != Solid::Shape::kTubeBend) return out;
  around = std::max(around, 8);
  const double ri = s.inner_radius_m, w = s.wall_m;
  const double half_width = (ri + w) * std::tan(kPi / around);  // staves meet at the outer face
  // One ring of staves round the centreline point p with tangent t and normal u, half length hl.
  auto ring = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& t, const Eigen::Vector3d& u, double hl) {
    const Eigen::Vector3d v = t.cross(u);
    for (int k = 0; k < around; ++k) {
      const double a = 2.0 * kPi * k / around;
      const Eigen::Vector3d d = std::cos(a) * u + std::sin(a) * v;
      ConvexBox b;
      b.center_m = p + (ri + 0.5 * w) * d;
      b.half_m = {hl, 0.5 * w, half_width};
      b.rotation.col(0) = t;
      b.rotation.col(1) = d;
      b.rotation.col(2) = t.cross(d);
      out.push_back(b);
    }
  };
  if (s.shape == Solid::Shape::kTube) {
    const double len = (s.to_m - s.from_m).norm();
    const Eigen::Vector3d t = (s.to_m - s.from_m) / len;
    Eigen::Vector3d u, v;
    normals(t, u, v);
    const int rings = ring_length_m > 0 ? std::max(1, static_cast<int>(std::ceil(len / ring_length_m))) : 1;
    for (int k = 0; k < rings; ++k) ring(s.from_m + (k + 0.5) * len / rings * t, t, u, 0.5 * len / rings);
    return out;
  }
  along = std::max(along, 2);
  const double dphi = s.angle_rad / along;
  const Eigen::Vector3d binormal = s.start_dir.cross(s.turn_dir);
  for (int k = 0; k < along; ++k) {
    const double phi = (k + 0.5) * dphi;
    const Eigen::Vector3d p = s.bendPoint(phi);
    // Long enough at the outer side of the bend to meet the next ring.
    ring(p, s.bendTangent(phi), binormal, (s.bend_radius_m + ri + w) * std::tan(0.5 * dphi));
  }
  return out;
}

}  // namespace cdhm::env
