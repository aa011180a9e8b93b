#include "widgets/arm_scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace cdhm::widgets {
namespace {
constexpr int kTubeSides = 12;
constexpr size_t kTrailPoints = 600;
}  // namespace

SceneVertex vertex(const Eigen::Vector3d& p, const QColor& c) {
  return {float(p.x()), float(p.y()), float(p.z()), float(c.redF()), float(c.greenF()), float(c.blueF()), float(c.alphaF())};
}

QColor elongationColor(double eps_m, double eps_desired_m, double band_m) {
  // −1 (slack end of the band) … 0 (ε_d) … +1 (over-stretched end), clamped.
  const double x = std::clamp((eps_m - eps_desired_m) / std::max(band_m, 1e-9), -1.0, 1.0);
  if (x < 0) return QColor::fromRgbF(0.15f, float(0.8 + 0.2 * x), float(0.3 - 0.7 * x));  // toward blue
  return QColor::fromRgbF(float(0.15 + 0.85 * x), float(0.8 - 0.6 * x), 0.15f);            // toward red
}

QColor clearanceColor(double clearance_m, double margin_m, const QColor& base) {
  const double x = std::clamp((clearance_m - margin_m) / 0.05, 0.0, 1.0);  // 0 at the margin, 1 at 50 mm above
  const QColor orange(255, 150, 40), red(235, 40, 40);
  auto mix = [](const QColor& a, const QColor& b, double t) {
    return QColor::fromRgbF(float(a.redF() + (b.redF() - a.redF()) * t), float(a.greenF() + (b.greenF() - a.greenF()) * t),
                            float(a.blueF() + (b.blueF() - a.blueF()) * t), float(a.alphaF()));
  };
  return x < 0.25 ? mix(red, orange, x / 0.25) : mix(orange, base, (x - 0.25) / 0.75);
}

std::vector<SceneVertex> environmentTriangles(const env::Environment& environment, EnvironmentLook look, Eigen::AlignedBox3d* bounds) {
  std::vector<SceneVertex> out;
  const QColor colours[] = {QColor(120, 170, 190), QColor(170, 150, 120), QColor(140, 170, 130)};
  const bool view = look == EnvironmentLook::kTranslucentShaded;
  for (std::size_t k = 0; k < environment.solids.size(); ++k) {
    const env::TriangleMesh mesh = env::tessellate(environment.solids[k], 32);
    const QColor c = colours[k % 3];
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const Eigen::Vector3d& a = mesh.vertices[t[0]];
      const Eigen::Vector3d& b = mesh.vertices[t[1]];
      const Eigen::Vector3d& d = mesh.vertices[t[2]];
      const Eigen::Vector3d n = (b - a).cross(d - a).normalized();
      // In the view: lit by a light above and behind the viewer, both sides alike (the inside of a
      // pipe shows). For the camera its shader lights the facets from the lens.
      const float shade = view ? float(0.55 + 0.45 * std::abs(n.dot(Eigen::Vector3d(0.3, -0.4, 0.86)))) : 1.0f;
      const QColor sc = QColor::fromRgbF(float(c.redF()) * shade, float(c.greenF()) * shade, float(c.blueF()) * shade, view ? 80 / 255.0f : 1.0f);
      for (const Eigen::Vector3d* p : {&a, &b, &d}) out.push_back(vertex(*p, sc));
    }
    if (bounds)
      for (const Eigen::Vector3d& v : mesh.vertices) bounds->extend(v);
  }
  return out;
}

void ArmScene::setEnvironment(std::shared_ptr<const env::Environment> environment) {
  m_env = std::move(environment);
  m_env_triangles.clear();
  m_env_bounds.setEmpty();
  if (m_env) m_env_triangles = environmentTriangles(*m_env, EnvironmentLook::kTranslucentShaded, &m_env_bounds);
}

ArmScene::ArmScene(const model::ArmModel& model) : m_arm(model) {
  m_pose.resize(model.joints());
  m_target_pose.resize(model.joints());
}

void ArmScene::addLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const QColor& c) {
  m_lines.push_back(vertex(a, c));
  m_lines.push_back(vertex(b, c));
}

void ArmScene::addCircle(const Eigen::Vector3d& centre, const Eigen::Matrix3d& R, double radius, const QColor& c) {
  for (int k = 0; k < 24; ++k) {
    const double a0 = 2 * std::numbers::pi * k / 24, a1 = 2 * std::numbers::pi * (k + 1) / 24;
    addLine(centre + radius * (R * Eigen::Vector3d(0, std::cos(a0), std::sin(a0))),
            centre + radius * (R * Eigen::Vector3d(0, std::cos(a1), std::sin(a1))), c);
  }
}

void ArmScene::addTube(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, const QColor& c) {
  const Eigen::Vector3d axis = b - a;
  if (axis.norm() < 1e-9) return;
  const Eigen::Vector3d u = axis.normalized();
  const Eigen::Vector3d any = std::abs(u.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d v = u.cross(any).normalized(), w = u.cross(v);
  for (int k = 0; k < kTubeSides; ++k) {
    const double a0 = 2 * std::numbers::pi * k / kTubeSides, a1 = 2 * std::numbers::pi * (k + 1) / kTubeSides;
    const Eigen::Vector3d n0 = std::cos(a0) * v + std::sin(a0) * w, n1 = std::cos(a1) * v + std::sin(a1) * w;
    // A little shading from the facet's normal, so the tube reads as round without lighting.
    const float shade = float(0.75 + 0.25 * (0.5 * (n0 + n1)).dot(Eigen::Vector3d(0.3, 0.4, 0.86)));
    const QColor s = QColor::fromRgbF(float(c.redF()) * shade, float(c.greenF()) * shade, float(c.blueF()) * shade, float(c.alphaF()));
    const Eigen::Vector3d p00 = a + radius * n0, p01 = a + radius * n1, p10 = b + radius * n0, p11 = b + radius * n1;
    for (const Eigen::Vector3d& p : {p00, p10, p11, p00, p11, p01}) m_triangles.push_back(vertex(p, s));
  }
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> ArmScene::contactArrow() const {
  if (m_contact.link <= 0 || m_contact.direction.norm() < 1e-9) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  // The force pushes on the link: the arrow comes from outside along it and ends on the tube's side.
  const Eigen::Vector3d u = m_contact.direction.normalized();
  const double length = std::clamp(kArrowMPerN * m_contact.force_N, kArrowMin_m, kArrowMax_m);
  const Eigen::Vector3d head = m_contact.point_m - u * m_arm.links.tube_outer_radius_m;
  return {head - u * length, head};
}

void ArmScene::addContactArrow() {
  const auto [tail, head] = contactArrow();
  if ((head - tail).norm() < 1e-9) return;
  const QColor c = contactColor(m_contact.expected);
  const Eigen::Vector3d u = (head - tail).normalized();
  const double cone = 0.04;  // the head: five tubes narrowing to the point
  addTube(tail, head - u * cone, 0.006, c);
  for (int k = 0; k < 5; ++k)
    addTube(head - u * cone * (1 - k / 5.0), head - u * cone * (1 - (k + 1) / 5.0), 0.017 * (1 - k / 5.0), c);
}

void ArmScene::update(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, const Eigen::Ref<const Eigen::VectorXd>& target_rad,
                      double feed_m, const Eigen::Ref<const Eigen::VectorXd>& eps_m, double band_m, int selected_joint) {
  m_triangles.clear();
  m_lines.clear();
  model::forwardKinematics(m_arm, angles_rad, feed_m, m_pose);
  model::forwardKinematics(m_arm, target_rad, feed_m, m_target_pose);
  const model::Geometry& g = m_arm.geometry;
  const double tube_r = m_arm.links.tube_outer_radius_m * 0.8;
  // Floor grid 0.25 m below the feed axis, and the feed rail.
  const QColor grid(90, 96, 110);
  const double z0 = -0.25;
  for (int k = -4; k <= 12; ++k) addLine({k * 0.25, -1.0, z0}, {k * 0.25, 1.0, z0}, grid);
  for (int k = -4; k <= 4; ++k) addLine({-1.0, k * 0.25, z0}, {3.0, k * 0.25, z0}, grid);
  addTube({m_arm.feed.travel_min_m - 0.3, 0, -0.12}, {m_arm.feed.travel_max_m + 0.1, 0, -0.12}, 0.015, QColor(120, 120, 130));
  // Actuation box on the feed, base tube.
  addTube({feed_m - 0.3, 0, 0}, {feed_m, 0, 0}, 0.09, QColor(70, 80, 100));
  // With an environment each part is coloured by its clearance (clearanceColor).
  const bool clear = m_clearance.valid;
  auto partColour = [&](int part, const QColor& base) {
    return clear && part < m_clearance.parts ? clearanceColor(m_clearance.part_distance_m[part], m_margin_m, base) : base;
  };
  addTube(m_pose.base_m, m_pose.proximal_disk[0], tube_r, partColour(0, QColor(150, 150, 160)));
  // Links: distal disk of joint i to the proximal disk of joint i+1 (or the tip).
  for (int i = 0; i < g.joints; ++i) {
    const Eigen::Vector3d end = i + 1 < g.joints ? m_pose.proximal_disk[i + 1] : m_pose.tip_m;
    QColor link = (i + 1 == selected_joint) ? QColor(255, 200, 60) : partColour(i + 1, QColor(185, 190, 200));
    if (i + 1 == m_contact.link) link = contactColor(m_contact.expected);
    addTube(m_pose.distal_disk[i], end, tube_r, link);
    // Connection block as a short fat tube, disks as circles.
    addTube(m_pose.proximal_disk[i], m_pose.joint_center[i], tube_r * 0.45, QColor(90, 90, 100));
    addTube(m_pose.joint_center[i], m_pose.distal_disk[i], tube_r * 0.45, QColor(90, 90, 100));
    addCircle(m_pose.proximal_disk[i], m_pose.link_rotation[i], g.hole_radius_m * 1.15, QColor(200, 200, 210));
    addCircle(m_pose.distal_disk[i], m_pose.link_rotation[i + 1], g.hole_radius_m * 1.15, QColor(200, 200, 210));
  }
  // Cables: through the hole of every disk up to the anchor, coloured by elongation.
  for (int j = 0; j < m_arm.cables(); ++j) {
    const QColor c = elongationColor(eps_m.size() > j ? eps_m[j] : 0.0, m_arm.controller.eps_desired_m, band_m);
    const Eigen::Vector3d d = m_arm.hole_offset_m.col(j);
    Eigen::Vector3d prev = m_pose.base_m + d;
    for (int i = 0; i < m_arm.cable_joint[j]; ++i) {
      const Eigen::Vector3d p = m_pose.proximal_disk[i] + m_pose.link_rotation[i] * d;
      const Eigen::Vector3d q = m_pose.distal_disk[i] + m_pose.link_rotation[i + 1] * d;
      addLine(prev, p, c);
      addLine(p, q, c);
      prev = q;
    }
  }
  // Tip trail.
  m_trail.push_back(m_pose.tip_m);
  if (m_trail.size() > kTrailPoints) m_trail.pop_front();
  for (size_t k = 1; k < m_trail.size(); ++k) addLine(m_trail[k - 1], m_trail[k], QColor(255, 140, 40));
  // The path, its markers, the swept shape and the previewed shape.
  const PathOverlay& o = m_overlay;
  for (size_t k = 1; k < o.polyline.size(); ++k) addLine(o.polyline[k - 1], o.polyline[k], QColor(230, 80, 200));
  const Eigen::Matrix3d facing = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (const Eigen::Vector3d& m : o.markers) {
    addCircle(m, facing, 0.018, QColor(255, 230, 60));
    addCircle(m, Eigen::Matrix3d::Identity(), 0.018, QColor(255, 230, 60));
  }
  for (const auto& shape : o.swept)
    for (size_t k = 1; k < shape.size(); ++k) addLine(shape[k - 1], shape[k], QColor(160, 120, 220, 110));
  for (size_t k = 1; k < o.preview.size(); ++k) addTube(o.preview[k - 1], o.preview[k], tube_r * 0.6, QColor(200, 120, 255, 90));
  for (size_t k = 1; k < o.heading.size(); ++k) addTube(o.heading[k - 1], o.heading[k], tube_r * 0.35, QColor(60, 220, 90));
  if (!o.heading.empty()) addCircle(o.heading.back(), Eigen::Matrix3d::Identity(), 0.012, QColor(60, 220, 90));
  // The closest points of the arm and the environment, joined.
  if (clear && m_clearance.solid >= 0) {
    const QColor c = clearanceColor(m_clearance.distance_m, m_margin_m, QColor(240, 240, 240));
    addLine(m_clearance.arm_point, m_clearance.solid_point, c);
    addCircle(m_clearance.solid_point, Eigen::Matrix3d::Identity(), 0.006, c);
  }
  addContactArrow();
  // Translucent last, after the opaque triangles: the environment, then the target arm.
  m_triangles.insert(m_triangles.end(), m_env_triangles.begin(), m_env_triangles.end());
  const QColor target(80, 170, 255, 70);
  for (int i = 0; i < g.joints; ++i) {
    const Eigen::Vector3d end = i + 1 < g.joints ? m_target_pose.proximal_disk[i + 1] : m_target_pose.tip_m;
    addTube(m_target_pose.proximal_disk[i], end, tube_r * 1.05, target);
  }
}

}  // namespace cdhm::widgets
