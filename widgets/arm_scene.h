#pragma once
// The 3D scene of the arm as plain vertex data (no GL calls): links, disks, cables coloured by
// elongation, a translucent target arm, the base and feed rail, a floor grid and the tip trail.
// Kinematics come from core/model; the GL widget only uploads and draws what this builds.

#include <QColor>
#include <QVector3D>
#include <deque>
#include <memory>
#include <utility>
#include <vector>

#include "core/env/clearance.h"
#include "core/env/environment.h"
#include "core/model/arm_model.h"
#include "core/model/kinematics.h"

namespace cdhm::widgets {

/// One vertex: position (m, base frame) and colour (RGBA 0..1).
struct SceneVertex {
  float x, y, z, r, g, b, a;
};

/// One vertex at `p` in colour `c`.
SceneVertex vertex(const Eigen::Vector3d& p, const QColor& c);

/// How the environment's solids look: translucent with a fixed light baked into each facet (the 3D
/// view), or opaque and unlit for a shader that lights them (the tip camera).
enum class EnvironmentLook { kTranslucentShaded, kOpaque };
/// The solids' triangles, one colour per solid (three alternate); `bounds` (if given) is extended
/// by their vertices.
std::vector<SceneVertex> environmentTriangles(const env::Environment& environment, EnvironmentLook look,
                                              Eigen::AlignedBox3d* bounds = nullptr);

/// Colour of a cable for its elongation against the safe band: slack (blue) → ok (green) →
/// over-stretched (red), with `band_m` the half-width of the safe band.
QColor elongationColor(double eps_m, double eps_desired_m, double band_m);

class ArmScene {
 public:
  explicit ArmScene(const model::ArmModel& model);

  /// Rebuilds the vertex arrays for measured angles, target angles, feed and elongations.
  void update(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, const Eigen::Ref<const Eigen::VectorXd>& target_rad,
              double feed_m, const Eigen::Ref<const Eigen::VectorXd>& eps_m, double band_m, int selected_joint);
  void clearTrail() { m_trail.clear(); }

  /// A path to draw with the arm (base frame): its polyline, its markers, the planned arm shapes
  /// along it (joint centres and tip, a few feeds: the swept shape) and one highlighted planned
  /// shape (the preview scrubber's); or the leader of steering and where the tip heads. Empty
  /// vectors draw nothing; taken at the next update().
  struct PathOverlay {
    std::vector<Eigen::Vector3d> polyline, markers;
    std::vector<std::vector<Eigen::Vector3d>> swept;
    std::vector<Eigen::Vector3d> preview;
    std::vector<Eigen::Vector3d> heading;  ///< where a steered tip is heading (drawn green)
    bool live = false;                     ///< a leader that grows while steering: not refitted
  };
  void setPathOverlay(PathOverlay overlay) { m_overlay = std::move(overlay); }
  const PathOverlay& pathOverlay() const { return m_overlay; }

  /// The place the arm works in (docs/environments.md), drawn translucent and shaded by facet;
  /// null: none. Taken at the next update().
  void setEnvironment(std::shared_ptr<const env::Environment> environment);
  const env::Environment* environment() const { return m_env.get(); }
  /// The bounds of the environment's solids (empty without one): the view frames them too.
  const Eigen::AlignedBox3d& environmentBounds() const { return m_env_bounds; }
  /// The clearance to draw (links coloured by theirs: grey beyond 50 mm above the margin, through
  /// orange to red at the margin; the line between the closest points); invalid: none.
  void setClearance(const env::ClearanceResult& clearance, double margin_m) {
    m_clearance = clearance;
    m_margin_m = margin_m;
  }

  /// The contact the observer shows now (design/observer.md): the link coloured (red unexpected,
  /// amber expected) and an arrow of the force onto it, its length growing with the force
  /// (kArrowMPerN, within kArrowMin_m..kArrowMax_m). link 0: none. Taken at the next update().
  struct ContactMark {
    int link = 0;
    Eigen::Vector3d point_m = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::UnitY();
    double force_N = 0;
    bool expected = false;
    bool operator==(const ContactMark&) const = default;
  };
  static constexpr double kArrowMPerN = 0.015, kArrowMin_m = 0.08, kArrowMax_m = 0.25;
  void setContact(const ContactMark& contact) { m_contact = contact; }
  const ContactMark& contact() const { return m_contact; }
  /// The arrow's tail and head (base frame) for the present contact; {0, 0} without one.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> contactArrow() const;
  static QColor contactColor(bool expected) { return expected ? QColor(255, 170, 40) : QColor(235, 40, 40); }

  const std::vector<SceneVertex>& triangles() const { return m_triangles; }  ///< opaque, then translucent
  const std::vector<SceneVertex>& lines() const { return m_lines; }
  /// Joint centres of the measured arm (for picking), base frame.
  const std::vector<Eigen::Vector3d>& jointCenters() const { return m_pose.joint_center; }
  const Eigen::Vector3d& tip() const { return m_pose.tip_m; }

 private:
  void addTube(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, const QColor& c);
  void addLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const QColor& c);
  void addCircle(const Eigen::Vector3d& centre, const Eigen::Matrix3d& R, double radius, const QColor& c);
  void addContactArrow();
  const model::ArmModel& m_arm;
  ContactMark m_contact;
  model::ArmPose m_pose, m_target_pose;
  std::vector<SceneVertex> m_triangles, m_lines;
  std::deque<Eigen::Vector3d> m_trail;
  PathOverlay m_overlay;
  std::shared_ptr<const env::Environment> m_env;
  std::vector<SceneVertex> m_env_triangles;  // built once per environment
  Eigen::AlignedBox3d m_env_bounds;
  env::ClearanceResult m_clearance;
  double m_margin_m = 0;
};

/// A link's colour for its clearance above the margin: `base` from 50 mm on, orange at the margin
/// plus a quarter of that, red at the margin and in it.
QColor clearanceColor(double clearance_m, double margin_m, const QColor& base);

}  // namespace cdhm::widgets
