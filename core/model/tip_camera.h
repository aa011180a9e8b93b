#pragma once
// The camera at the tip (arm file section `camera`, docs/tip-camera.md): where it sits in the end
// effector's frame, where it looks and how wide, and the view it has for an arm pose. The image is
// kept upright when asked: the roll of the tip that the kinematics give (a universal-joint chain
// rolls its last link as it bends in two planes) is undone by turning the image's up toward the
// base frame's +z (against gravity, kinematics.md).

#include <Eigen/Core>

#include "core/model/arm_model.h"
#include "core/model/kinematics.h"

namespace cdhm::model {

/// Rotation of rpy_deg = [roll, pitch, yaw] (URDF's convention: Rz(yaw)·Ry(pitch)·Rx(roll)).
Eigen::Matrix3d rotationFromRpyDeg(double roll_deg, double pitch_deg, double yaw_deg);

/// What the camera sees from: base frame.
struct CameraView {
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitX();  ///< unit, where it looks
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();       ///< unit, the image's up, ⟂ forward
  /// The camera's own up (its frame's +z, rolling with the tip), unit, ⟂ forward.
  Eigen::Vector3d own_up = Eigen::Vector3d::UnitZ();
  /// The tip's roll: the angle from the upright up to `own_up` about `forward` (right-handed),
  /// whether or not it is undone; 0 looking vertically. The camera's own image is upright when
  /// turned by it: counter-clockwise on the screen for a positive roll.
  double roll_rad = 0;
  bool rolled_back = false;  ///< `up` is the upright one (false: the camera's own)
};

/// The view for `pose`: with `upright`, `up` is the base frame's +z made perpendicular to the line
/// of sight; looking within 1° of straight up or down, where no up is upright, the camera's own.
CameraView tipCameraView(const ArmPose& pose, const TipCamera& camera, bool upright);

/// Where the tip points, in the base frame, as the heading an operator reads: yaw about +z from
/// +x (toward +y positive) and pitch above the x–y plane, both in degrees.
struct Heading {
  double yaw_deg = 0, pitch_deg = 0;
};
Heading headingOf(const Eigen::Vector3d& direction);

}  // namespace cdhm::model
