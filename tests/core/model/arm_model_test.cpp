// Tests of the derived quantities and validation of core/model/arm_model.

#include "core/model/arm_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/support/test_arm.h"

namespace cdhm::model {
namespace {

TEST(ArmModel, HolesFollowTableI) {
  const ArmModel& arm = test::defaultArm();
  const double r = arm.geometry.hole_radius_m;
  ASSERT_EQ(arm.hole_offset_m.cols(), 36);
  // Hole 1 on top (+z); φ_j = (j−1)·π/18.
  EXPECT_NEAR((arm.hole_offset_m.col(0) - Eigen::Vector3d(0, 0, r)).norm(), 0, 1e-15);
  for (int j = 0; j < 36; ++j) {
    EXPECT_NEAR(arm.hole_angle_rad[j], j * std::numbers::pi / 18, 1e-15);
    EXPECT_NEAR(arm.hole_offset_m.col(j).norm(), r, 1e-15);
  }
  // Cable j on joint ((j−1) mod 12) + 1: joint 1 has cables 1, 13, 25.
  EXPECT_EQ(arm.cable_joint[0], 1);
  EXPECT_EQ(arm.cable_joint[12], 1);
  EXPECT_EQ(arm.cable_joint[24], 1);
  EXPECT_EQ(arm.cable_joint[11], 12);
  EXPECT_EQ(arm.jointCable(0, 1), 12);
}

TEST(ArmModel, StiffnessIsEaOverFreeLength) {
  const ArmModel& arm = test::defaultArm();
  for (int j = 0; j < 36; ++j) {
    EXPECT_GT(arm.cable_free_length_m[j], arm.cable.routing_length_m);
    EXPECT_NEAR(arm.cable_stiffness_N_m[j] * arm.cable_free_length_m[j], arm.cable.ea_N, 1e-6);
  }
  // Longer cables (more distal anchors) are softer.
  EXPECT_GT(arm.cable_stiffness_N_m[0], arm.cable_stiffness_N_m[11]);
}

TEST(ArmModel, ValidationNamesTheField) {
  ArmModel arm = test::defaultArm();
  EXPECT_TRUE(validate(arm).empty());
  arm.cable.ea_N = -5;
  const auto errors = validate(arm);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].field, "cables.ea_N");
}

// Regression (fuzz_arm_file): geometry.joints of 999999999 made the cables check compute
// 3 x joints in int, a signed overflow (undefined behaviour; the sanitize build aborts on it).
TEST(ArmModel, AJointCountFarOutOfRangeIsRefusedWithoutOverflow) {
  for (const int joints : {999999999, -999999999}) {
    Geometry g = test::defaultArm().geometry;
    g.joints = joints;
    const std::vector<ModelError> errors = validateGeometry(g);
    ASSERT_GE(errors.size(), 2u);
    EXPECT_EQ(errors[0].field, "geometry.joints");
    EXPECT_EQ(errors[1].field, "geometry.cables");
    EXPECT_NE(errors[1].reason.find(std::to_string(3LL * joints)), std::string::npos)
        << errors[1].reason;
  }
}

}  // namespace
}  // namespace cdhm::model
