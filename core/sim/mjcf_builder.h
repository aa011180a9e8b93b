#pragma once
// The MuJoCo model of an arm, generated from its ArmModel (nothing about the arm is kept by hand
// in an XML file). Frames follow docs/kinematics.md; see docs/simulation.md.

#include <string>

#include "core/env/environment.h"
#include "core/model/arm_model.h"

namespace cdhm::sim {

/// What to put into the generated model.
struct MjcfOptions {
  /// Sites at every disk hole and one spatial tendon per cable through them. The tendons only
  /// measure (no stiffness, no limit): the cross-check of the kinematics uses them, the physics
  /// computes cable forces from the analytic path Jacobian (docs/simulation.md says why).
  bool cable_tendons = false;
  /// The solids the arm touches (docs/environments.md), or none: contacts are then off. Primitives
  /// are MuJoCo's own geoms; tubes and bends their walls' boxes (env::convexWallPieces); a mesh is
  /// a contact surface only when the file says it is convex, else it is left out of the physics.
  /// The links' capsules touch the solids (with friction), not each other.
  const env::Environment* environment = nullptr;
};

/// MJCF text of the arm. Bodies: "link0" (the base tube on the slide joint "feed", which moves
/// along x), "link1".."linkN". Hinges "alpha<i>" and "beta<i>" in the odd/even order of
/// kinematics.md; tendons "cable<j>" (1-based) when asked for.
std::string buildArmMjcf(const model::ArmModel& model, const MjcfOptions& options = {});

}  // namespace cdhm::sim
