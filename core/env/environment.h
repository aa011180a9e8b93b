#pragma once
// Where the arm goes: the solids of an environment file (shared/design/environment.md, the project's
// docs/environments.md), in the base frame B of kinematics.md, metres. Plain data; the file's
// loader is environment_file.h, the clearance to the arm's body clearance.h.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace cdhm::env {

/// A triangle mesh in the base frame (a `mesh` solid after its scale and pose, or any solid
/// tessellated for drawing and for the clearance of hollow shapes).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices, counter-clockwise seen from outside
};

/// One rigid, fixed obstacle.
struct Solid {
  enum class Shape { kBox, kCylinder, kSphere, kCapsule, kTube, kTubeBend, kMesh };
  std::string name;
  Shape shape = Shape::kBox;
  // box: centre and full size along the base axes (rotated by `rotation`, identity unless the file
  // gives rpy_deg).
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  // cylinder, capsule, tube: the axis from → to; sphere: center_m.
  Eigen::Vector3d from_m = Eigen::Vector3d::Zero(), to_m = Eigen::Vector3d::Zero();
  double radius_m = 0;  ///< cylinder, sphere, capsule
  // tube and tube_bend: the hollow; the wall lies between inner_radius_m and inner + wall.
  double inner_radius_m = 0, wall_m = 0;
  // tube_bend: the centreline starts at start_m heading start_dir and turns toward turn_dir by
  // angle_rad on a circle of bend_radius_m. Both directions unit; turn_dir made normal to start_dir.
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_dir = Eigen::Vector3d::UnitX(), turn_dir = Eigen::Vector3d::UnitY();
  double bend_radius_m = 0, angle_rad = 0;
  // mesh: the file it came from and its triangles in the base frame.
  std::string mesh_file;
  bool convex = false;  ///< the file says the mesh is convex: a contact surface in the simulated arm
  TriangleMesh mesh;

  double outerRadius() const { return inner_radius_m + wall_m; }
  /// tube_bend: the centre of the bend's circle, its centreline at angle φ and the tangent there.
  Eigen::Vector3d bendCenter() const { return start_m + bend_radius_m * turn_dir; }
  Eigen::Vector3d bendPoint(double phi) const;
  Eigen::Vector3d bendTangent(double phi) const;
  /// tube_bend: the end of its centreline (start of a tube that continues it) and the heading there.
  Eigen::Vector3d bendEnd() const { return bendPoint(angle_rad); }
  Eigen::Vector3d bendEndDir() const { return bendTangent(angle_rad); }
};

/// The solids of one environment file.
struct Environment {
  std::string name, notes;
  std::string source;     ///< the file it came from, for messages
  double margin_m = 0.02;  ///< the clearance kept between the arm and any solid
  std::vector<Solid> solids;

  /// The index of the solid called `name`, or −1.
  int find(const std::string& name) const;
  /// The bounding box of every solid (empty when there is none).
  Eigen::AlignedBox3d bounds() const;
};

/// What a simulated arm's physics touches: the known solids (the environment file's), then the
/// hidden ones (an experiment's `sim.hidden_obstacles`, the console's --sim-hidden) that nothing
/// else knows. Either may be null; null when both are.
std::shared_ptr<const Environment> physicsEnvironment(std::shared_ptr<const Environment> known,
                                                      std::shared_ptr<const Environment> hidden);

/// The shape's name as the file gives it ("box", "tube_bend", …).
const char* shapeName(Solid::Shape shape);

/// The solid's surface as triangles: exact for boxes and meshes; cylinders, spheres, capsules,
/// tubes and bends with `segments` around (and along a bend), so that the flat facets stay
/// within 0.1 mm of the true surface at the default for the shipped sizes (72 segments on a
/// 90 mm bore: 0.09 mm). A tube's surface is closed: inner and outer walls and both end rings.
TriangleMesh tessellate(const Solid& solid, int segments = 72);

/// A box of the simulator's convex decomposition: centre, half sizes and orientation.
struct ConvexBox {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// A hollow solid (tube, tube_bend) as boxes that tile its wall, for a physics engine that
/// collides only convex shapes: `around` staves round the bore, each the wall's thickness, whose
/// inner faces touch the bore's circle at their middles; a tube in rings of at most
/// `ring_length_m` (0: staves the tube's length), a bend in `along` rings. Empty for the other shapes.
std::vector<ConvexBox> convexWallPieces(const Solid& solid, int around = 32, int along = 24, double ring_length_m = 0);

}  // namespace cdhm::env
