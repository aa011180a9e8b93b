#pragma once
// The arm's body for clearance (shared/design/environment.md): each link a capsule on its
// centreline from disk to disk with the links' outer radius, the base tube, and the end effector
// when the arm file gives it a length. Built from the forward kinematics; allocation-free.

#include <Eigen/Core>
#include <array>
#include <string>

#include "core/model/arm_model.h"
#include "core/model/kinematics.h"

namespace cdhm::env {

/// One capsule of the body: the segment a → b, radius.
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius_m = 0;
};

/// The body's parts: [0] the base tube (link 0), [i] link i (1..N), [N+1] the end effector when it
/// has a length. The largest arm a file may describe has 64 joints.
struct ArmBody {
  static constexpr int kMaxParts = 66;
  int parts = 0;
  std::array<Capsule, kMaxParts> capsule{};
};

/// How many parts the body of `arm` has (N + 1, or N + 2 with an end effector of some length).
int bodyParts(const model::ArmModel& arm);

/// The part's name for messages and files: "base", "link 3", "end effector".
std::string partName(const model::ArmModel& arm, int part);

/// The body at `pose` (forwardKinematics of the same arm). @note real-time safe.
void armBody(const model::ArmModel& arm, const model::ArmPose& pose, ArmBody& body);

}  // namespace cdhm::env
