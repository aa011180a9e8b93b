#include "core/env/arm_body.h"

namespace cdhm::env {

int bodyParts(const model::ArmModel& arm) {
  return arm.joints() + 1 + (arm.geometry.end_effector_offset_m.norm() > 0 ? 1 : 0);
}

std::string partName(const model::ArmModel& arm, int part) {
  if (part == 0) return "base";
  if (part <= arm.joints()) return "link " + std::to_string(part);
  return "end effector";
}

void armBody(const model::ArmModel& arm, const model::ArmPose& pose, ArmBody& body) {
  const model::Geometry& g = arm.geometry;
  const double r = arm.links.tube_outer_radius_m;
  const int n = arm.joints();
  body.parts = bodyParts(arm);
  // The base tube from the box's front plate to the first proximal disk; link i from its distal
  // disk D_i to the next proximal disk P_{i+1} (its round ends cover the joints between).
  body.capsule[0] = {pose.base_m, pose.proximal_disk[0], r};
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d& d = pose.distal_disk[i - 1];
    const Eigen::Vector3d p = i < n ? pose.proximal_disk[i]
                                    : Eigen::Vector3d(d + g.tube_length_m * pose.link_rotation[n].col(0));
    body.capsule[i] = {d, p, r};
  }
  if (body.parts == n + 2) {
    const Eigen::Vector3d end = pose.distal_disk[n - 1] + g.tube_length_m * pose.link_rotation[n].col(0);
    body.capsule[n + 1] = {end, pose.tip_m, r};
  }
}

}  // namespace cdhm::env
