#pragma once
// Clearance every cycle (shared/design/environment.md): the least distance between the arm's body
// (arm_body.h) and every solid of an environment, with the two closest points, the part and the
// solid. Computed with FCL (the Flexible Collision Library, Debian's libfcl, the one MoveIt
// uses): primitives as FCL's shapes, meshes as triangle meshes in OBB/RSS bounding-volume trees,
// all in one dynamic AABB tree (the broad phase) built once. FCL has no hollow shapes: tubes and
// bends are measured exactly by hollow_distance.h (which says why not as meshes in FCL), each
// skipped when its bounds are farther than the nearest solid found so far.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <memory>

#include "core/env/arm_body.h"
#include "core/env/environment.h"

namespace cdhm::env {

/// One cycle's clearance. Fixed size: copying it never allocates.
struct ClearanceResult {
  bool valid = false;  ///< false: no environment (the rest means nothing)
  /// The least distance, m; negative when a part overlaps a solid: FCL's penetration depth (for a
  /// tessellated solid, a tube, a bend or a mesh, the depth past its nearest facets).
  double distance_m = std::numeric_limits<double>::infinity();
  int part = -1;   ///< arm_body.h's part
  int solid = -1;  ///< index into Environment::solids
  Eigen::Vector3d arm_point = Eigen::Vector3d::Zero(), solid_point = Eigen::Vector3d::Zero();
  int parts = 0;
  std::array<double, ArmBody::kMaxParts> part_distance_m{};  ///< each part's least distance
  std::array<int, ArmBody::kMaxParts> part_solid{};          ///< and the solid it is to
};

/// The environment's solids in FCL, built once. compute() is real-time safe while no part
/// overlaps a solid (FCL's collision test for the depth allocates its contact list; a run that
/// reaches it has already touched). Not thread-safe: one owner calls compute().
class Clearance {
 public:
  /// `segments`: tessellation of tubes and bends round their bore (environment.h's tessellate).
  Clearance(const Environment& environment, const model::ArmModel& arm, int segments = 72);
  ~Clearance();
  Clearance(const Clearance&) = delete;
  Clearance& operator=(const Clearance&) = delete;

  /// The clearance of `body`. @note real-time safe (see the class comment).
  void compute(const ArmBody& body, ClearanceResult& out);
  /// FK of (angles, feed), the body, then compute(); `pose` and `body` are the caller's scratch.
  void compute(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m, model::ArmPose& pose,
               ArmBody& body, ClearanceResult& out);

  const Environment& environment() const { return m_env; }
  const model::ArmModel& arm() const { return m_arm; }

 private:
  struct Impl;
  const Environment m_env;
  const model::ArmModel& m_arm;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace cdhm::env
