#include "core/sim/mjcf_builder.h"

#include <cmath>
#include <numbers>
#include <sstream>

namespace cdhm::sim {
namespace {

// Full precision, so that the model reproduces the kinematics to 1e-9 m and better.
std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string vec(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }

// Sites of the holes on one disk at `x_m` along the body's axis, for every cable anchored at
// `first_joint` or beyond.
void holeSites(std::ostringstream& out, const model::ArmModel& m, const std::string& disk,
               double x_m, int first_joint, const std::string& indent) {
  for (int j = 0; j < m.cables(); ++j) {
    if (m.cable_joint[j] < first_joint) continue;
    const Eigen::Vector3d d = m.hole_offset_m.col(j);
    out << indent << "<site name=\"" << disk << "_c" << j + 1 << "\" pos=\""
        << vec(x_m + d.x(), d.y(), d.z()) << "\" size=\"0.0005\"/>\n";
  }
}

std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

std::string v3(const Eigen::Vector3d& v) { return vec(v.x(), v.y(), v.z()); }

// The solids as static geoms of the world (contype 0, conaffinity 2: they touch the links only).
void environmentGeoms(std::ostringstream& out, const env::Environment& e) {
  const std::string touch = " contype=\"0\" conaffinity=\"2\" group=\"2\"";
  for (std::size_t k = 0; k < e.solids.size(); ++k) {
    const env::Solid& s = e.solids[k];
    const std::string name = " name=\"env" + std::to_string(k) + "\"";
    switch (s.shape) {
      case env::Solid::Shape::kBox:
        out << "    <geom" << name << " type=\"box\" pos=\"" << v3(s.center_m) << "\" quat=\"" << quat(s.rotation)
            << "\" size=\"" << v3(0.5 * s.size_m) << "\"" << touch << "/>\n";
        break;
      case env::Solid::Shape::kSphere:
        out << "    <geom" << name << " type=\"sphere\" pos=\"" << v3(s.center_m) << "\" size=\"" << num(s.radius_m) << "\""
            << touch << "/>\n";
        break;
      case env::Solid::Shape::kCylinder:
      case env::Solid::Shape::kCapsule:
        out << "    <geom" << name << " type=\"" << (s.shape == env::Solid::Shape::kCylinder ? "cylinder" : "capsule")
            << "\" fromto=\"" << v3(s.from_m) << " " << v3(s.to_m) << "\" size=\"" << num(s.radius_m) << "\"" << touch << "/>\n";
        break;
      case env::Solid::Shape::kTube:
      case env::Solid::Shape::kTubeBend: {
        // MuJoCo 2.2 has no midphase: a link is tested against every geom of the world, so the
        // walls get few pieces (24 staves round, a straight tube's as long as the tube, a bend in
        // 16 rings): the staves' corners stand 0.8 mm outside a 90 mm bore.
        const std::vector<env::ConvexBox> pieces = env::convexWallPieces(s, 24, 16, 0.0);
        for (std::size_t b = 0; b < pieces.size(); ++b)
          out << "    <geom name=\"env" << k << "_" << b << "\" type=\"box\" pos=\"" << v3(pieces[b].center_m) << "\" quat=\""
              << quat(pieces[b].rotation) << "\" size=\"" << v3(pieces[b].half_m) << "\"" << touch << "/>\n";
        break;
      }
      case env::Solid::Shape::kMesh:
        if (s.convex)
          out << "    <geom" << name << " type=\"mesh\" mesh=\"envmesh" << k << "\"" << touch << "/>\n";
        break;
    }
  }
}

// The convex meshes' vertices (MuJoCo collides a mesh by its convex hull).
void environmentAssets(std::ostringstream& out, const env::Environment& e) {
  bool any = false;
  for (std::size_t k = 0; k < e.solids.size(); ++k) {
    const env::Solid& s = e.solids[k];
    if (s.shape != env::Solid::Shape::kMesh || !s.convex) continue;
    if (!any) out << "  <asset>\n";
    any = true;
    out << "    <mesh name=\"envmesh" << k << "\" vertex=\"";
    for (const Eigen::Vector3d& v : s.mesh.vertices) out << v3(v) << " ";
    out << "\"/>\n";
  }
  if (any) out << "  </asset>\n";
}

}  // namespace

std::string buildArmMjcf(const model::ArmModel& m, const MjcfOptions& options) {
  const model::Geometry& g = m.geometry;
  const model::LinkParams& l = m.links;
  const double h = g.disk_height_m;
  const double limit_deg = g.joint_limit_rad * 180.0 / std::numbers::pi;
  std::ostringstream out;
  out << "<mujoco model=\"cdhm\">\n"
      << "  <compiler angle=\"degree\" autolimits=\"true\"/>\n"
      << "  <option timestep=\"" << num(m.sim.timestep_s) << "\" gravity=\"0 0 " << num(-m.sim.gravity_m_s2)
      << "\" integrator=\"Euler\">\n";
  // Without an environment contacts are off: the arm moves in free space; joint limits stay active.
  if (!options.environment) out << "    <flag contact=\"disable\"/>\n";
  out << "  </option>\n"
      << "  <default>\n"
      << "    <joint damping=\"" << num(l.joint_damping_N_m_s) << "\" frictionloss=\"" << num(l.joint_friction_N_m)
      << "\" range=\"" << num(-limit_deg) << " " << num(limit_deg) << "\"/>\n"
      // The links' geoms: contype 2 meets the solids' conaffinity 2; conaffinity 0, so not each other.
      << "    <geom contype=\"" << (options.environment ? 2 : 0) << "\" conaffinity=\"0\" group=\"1\"/>\n"
      << "  </default>\n";
  if (options.environment) environmentAssets(out, *options.environment);
  out << "  <worldbody>\n";
  if (options.environment) environmentGeoms(out, *options.environment);
  // Link 0: the base tube, on the linear actuator's slide. A large armature makes the slide
  // insensitive to the arm's reaction (a leadscrew is not back-drivable); the simulator moves it.
  std::string indent = "    ";
  out << indent << "<body name=\"link0\" pos=\"0 0 0\">\n";
  out << indent << "  <joint name=\"feed\" type=\"slide\" axis=\"1 0 0\" range=\"" << num(m.feed.travel_min_m)
      << " " << num(m.feed.travel_max_m) << "\" damping=\"0\" frictionloss=\"0\" armature=\"1e6\"/>\n";
  out << indent << "  <inertial pos=\"" << vec(g.base_tube_length_m / 2, 0, 0) << "\" mass=\""
      << num(l.base_mass_kg) << "\" diaginertia=\"0.01 0.01 0.01\"/>\n";
  out << indent << "  <geom type=\"capsule\" fromto=\"0 0 0 " << vec(g.base_tube_length_m, 0, 0)
      << "\" size=\"" << num(l.tube_outer_radius_m) << "\" mass=\"0\"/>\n";
  if (options.cable_tendons) holeSites(out, m, "p1", g.base_tube_length_m, 1, indent + "  ");
  // Links 1..N, each with its frame at the connection block of its joint.
  for (int i = 1; i <= g.joints; ++i) {
    indent += "  ";
    const double x0 = (i == 1) ? g.base_tube_length_m + h : g.linkPitch();
    out << indent << "<body name=\"link" << i << "\" pos=\"" << vec(x0, 0, 0) << "\">\n";
    // Odd joints: Rz(α)·Ry(−β), α first; even joints: Ry(−β)·Rz(α), β first. MuJoCo applies a
    // body's joints in order, each about its axis in the frame moved by the ones before.
    const std::string a = "<joint name=\"alpha" + std::to_string(i) + "\" type=\"hinge\" axis=\"0 0 1\"/>";
    const std::string b = "<joint name=\"beta" + std::to_string(i) + "\" type=\"hinge\" axis=\"0 -1 0\"/>";
    out << indent << "  " << (i % 2 == 1 ? a : b) << "\n" << indent << "  " << (i % 2 == 1 ? b : a) << "\n";
    out << indent << "  <inertial pos=\"" << vec(g.linkPitch() / 2, 0, 0) << "\" mass=\"" << num(l.mass_kg)
        << "\" diaginertia=\"" << vec(l.inertia_kg_m2.x(), l.inertia_kg_m2.y(), l.inertia_kg_m2.z()) << "\"/>\n";
    out << indent << "  <geom type=\"capsule\" fromto=\"" << vec(h, 0, 0) << " " << vec(h + g.tube_length_m, 0, 0)
        << "\" size=\"" << num(l.tube_outer_radius_m) << "\" mass=\"0\"/>\n";
    if (options.cable_tendons) {
      holeSites(out, m, "d" + std::to_string(i), h, i, indent + "  ");
      if (i < g.joints) holeSites(out, m, "p" + std::to_string(i + 1), h + g.tube_length_m, i + 1, indent + "  ");
    }
  }
  for (int i = g.joints; i >= 1; --i) {
    out << indent << "</body>\n";
    indent.resize(indent.size() - 2);
  }
  out << indent << "</body>\n";
  out << "  </worldbody>\n";
  if (options.cable_tendons) {
    // Cable j runs p1 → d1 → p2 → d2 → … → d_J(j) through its hole on every disk.
    out << "  <tendon>\n";
    for (int j = 0; j < m.cables(); ++j) {
      out << "    <spatial name=\"cable" << j + 1 << "\" width=\"0.0005\">\n";
      for (int i = 1; i <= m.cable_joint[j]; ++i) {
        out << "      <site site=\"p" << i << "_c" << j + 1 << "\"/>\n";
        out << "      <site site=\"d" << i << "_c" << j + 1 << "\"/>\n";
      }
      out << "    </spatial>\n";
    }
    out << "  </tendon>\n";
  }
  out << "</mujoco>\n";
  return out.str();
}

}  // namespace cdhm::sim
