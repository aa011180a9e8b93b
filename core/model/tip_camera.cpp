#include "core/model/tip_camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/model/units.h"

namespace cdhm::model {

Eigen::Matrix3d rotationFromRpyDeg(double roll_deg, double pitch_deg, double yaw_deg) {
  return (Eigen::AngleAxisd(yaw_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kDegToRad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kDegToRad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

CameraView tipCameraView(const ArmPose& pose, const TipCamera& camera, bool upright) {
  const Eigen::Matrix3d& R_tip = pose.link_rotation.back();
  const Eigen::Matrix3d R = R_tip * camera.rotation;
  CameraView v;
  v.eye = pose.tip_m + R_tip * camera.position_m;
  v.forward = R.col(0).normalized();
  v.own_up = (R.col(2) - R.col(2).dot(v.forward) * v.forward).normalized();
  v.up = v.own_up;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d level = z - z.dot(v.forward) * v.forward;
  // Within 1° of vertical (|level| = sin of the angle to the vertical) no up is the upright one.
  if (level.norm() > std::sin(kDegToRad)) {
    const Eigen::Vector3d level_up = level.normalized();
    v.roll_rad = std::atan2(level_up.cross(v.own_up).dot(v.forward), level_up.dot(v.own_up));
    if (upright) {
      v.up = level_up;
      v.rolled_back = true;
    }
  }
  return v;
}

Heading headingOf(const Eigen::Vector3d& d) {
  const double n = d.norm();
  if (!(n > 0)) return {};
  return {std::atan2(d.y(), d.x()) / kDegToRad, std::asin(std::clamp(d.z() / n, -1.0, 1.0)) / kDegToRad};
}

}  // namespace cdhm::model
