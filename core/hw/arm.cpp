#include "core/hw/arm.h"

namespace cdhm::hw {

ArmReading::ArmReading(const model::ArmModel& arm)
    : angles_rad(Eigen::VectorXd::Zero(arm.angles())),
      sensor_counts(Eigen::VectorXi::Zero(arm.angles())),
      motor_m(Eigen::VectorXd::Zero(arm.cables())),
      tension_N(Eigen::VectorXd::Zero(arm.cables())),
      motor_current_A(Eigen::VectorXd::Zero(arm.cables())) {}

ArmCommand::ArmCommand(const model::ArmModel& arm) : motor_setpoint_m(Eigen::VectorXd::Zero(arm.cables())) {}

}  // namespace cdhm::hw
