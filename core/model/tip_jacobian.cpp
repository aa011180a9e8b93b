#include "core/model/tip_jacobian.h"

#include <Eigen/Geometry>
#include <stdexcept>

namespace cdhm::model {

void tipJacobians(const ArmModel& model, const ArmPose& pose, Eigen::Ref<Eigen::MatrixXd> position,
                  Eigen::Ref<Eigen::MatrixXd> direction) {
  const int n = model.joints();
  if (position.rows() != 3 || position.cols() != 2 * n + 1 || direction.rows() != 3 || direction.cols() != 2 * n)
    throw std::invalid_argument("tipJacobians: needs 3 × (2N + 1) and 3 × 2N matrices");
  if (static_cast<int>(pose.joint_center.size()) != n || static_cast<int>(pose.link_rotation.size()) != n + 1)
    throw std::invalid_argument("tipJacobians: the pose is not of this arm");
  const Eigen::Vector3d& tip = pose.tip_m;
  const Eigen::Vector3d d = pose.link_rotation[static_cast<std::size_t>(n)].col(0);
  for (int i = 1; i <= n; ++i) {
    const Eigen::Matrix3d& R_prev = pose.link_rotation[static_cast<std::size_t>(i - 1)];
    const Eigen::Matrix3d& R = pose.link_rotation[static_cast<std::size_t>(i)];
    const bool odd = i % 2 == 1;
    const Eigen::Vector3d w_alpha = odd ? Eigen::Vector3d(R_prev.col(2)) : Eigen::Vector3d(R.col(2));
    const Eigen::Vector3d w_beta = odd ? Eigen::Vector3d(-R.col(1)) : Eigen::Vector3d(-R_prev.col(1));
    const Eigen::Vector3d r = tip - pose.joint_center[static_cast<std::size_t>(i - 1)];
    position.col(2 * (i - 1)) = w_alpha.cross(r);
    position.col(2 * (i - 1) + 1) = w_beta.cross(r);
    direction.col(2 * (i - 1)) = w_alpha.cross(d);
    direction.col(2 * (i - 1) + 1) = w_beta.cross(d);
  }
  position.col(2 * n) = Eigen::Vector3d::UnitX();
}

}  // namespace cdhm::model
