// Tests of the derived quantities and validation of core/model/arm_model.

#include "core/model/arm_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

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

// forEachField is the one list of ControllerParams' numbers (the arm file, recordings and the
// replay read and write them through it): each member once, under names of its own.
TEST(ControllerFields, ListEveryNumberOnceUnderItsOwnNames) {
  ControllerParams p;
  int visited = 0;
  std::set<std::string> keys, file_keys;
  forEachField(p, [&](const ControllerField& f, double& v) {
    v = ++visited;
    keys.insert(f.key);
    file_keys.insert(f.file_key);
    EXPECT_GT(f.file_scale, 0) << f.key;
  });
  const std::set<double> values{p.rate_hz, p.k_theta_per_s, p.k_eps_per_s, p.ref_speed_m_s,
                                p.ref_accel_time_s, p.fb_filter_time_s, p.ff_friction,
                                p.ff_min_tension_N, p.ff_eps_band_m, p.dead_zone_alpha_rad,
                                p.dead_zone_beta_rad, p.eps_desired_m, p.soft_limit_rad,
                                p.max_speed_m_s};
  EXPECT_EQ(visited, 14);
  EXPECT_EQ(values.size(), 14u) << "a member visited twice or not at all";
  EXPECT_EQ(values.count(0.0), 0u) << "a member left at its default";
  EXPECT_EQ(keys.size(), 14u);
  EXPECT_EQ(file_keys.size(), 14u);
  // The degrees of the files become the struct's radians.
  forEachField(p, [&](const ControllerField& f, double&) {
    if (std::string(f.file_key).ends_with("_deg")) {
      EXPECT_DOUBLE_EQ(f.file_scale, std::numbers::pi / 180) << f.file_key;
    }
  });
}

}  // namespace
}  // namespace cdhm::model
