#pragma once
// The arm as URDF (issue 17: `cdhm export-urdf`), for RViz2, Foxglove and any URDF tool. The chain
// is the simulated arm's (core/sim/mjcf_builder.cpp) and docs/kinematics.md's, joint for joint:
//   base_link ─feed (prismatic, x)→ link0 (the base tube on the carriage, frame at the box front
//   plate) ─alpha1/beta1→ link1 … link12 ─tip (fixed)→ tip ─tip_camera (fixed)→ tip_camera.
// Each universal joint is two revolute joints at its connection block through a massless cross
// link ("cross<i>"): odd i alpha (about z) then beta (about −y), even i beta then alpha, so that
// J_i = Rz(α)·Ry(−β) for odd and Ry(−β)·Rz(α) for even joints. Link i's frame is at the
// connection block of joint i, turned by R_i; its tube, mass and inertia come from the arm file.

#include <string>

#include "core/model/arm_model.h"

namespace cdhm::io {

/// The URDF document of `arm` (UTF-8 XML).
std::string armUrdf(const model::ArmModel& arm);

}  // namespace cdhm::io
