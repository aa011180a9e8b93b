// Clearance with FCL against an independent computation (independent_distance.h), its closest
// points and names, and its cycle without allocation.
#include <gtest/gtest.h>

#include <random>

#include "core/env/clearance.h"
#include "core/env/environment_file.h"
#include "tests/core/env/independent_distance.h"
#include "tests/support/malloc_counter.h"
#include "tests/support/sanitizers.h"
#include "tests/support/test_arm.h"

namespace cdhm::env {
namespace {

const model::ArmModel& arm() { return cdhm::test::defaultArm(); }

Environment shipped(const char* name) {
  return loadEnvironment(cdhm::test::resourcePath(std::string("environments/") + name + ".json"));
}

// Random shapes of the arm within 20° a joint at a random feed.
Eigen::VectorXd randomAngles(std::mt19937& rng, double limit_deg = 20) {
  std::uniform_real_distribution<double> u(-limit_deg, limit_deg);
  Eigen::VectorXd q(arm().angles());
  for (int k = 0; k < q.size(); ++k) q[k] = u(rng) * M_PI / 180;
  return q;
}

// The independent least distance over every part and solid, with the part and solid.
struct Reference {
  double d = std::numeric_limits<double>::infinity();
  int part = -1, solid = -1;
};
Reference reference(const Environment& env, const ArmBody& body) {
  Reference r;
  for (int p = 0; p < body.parts; ++p)
    for (std::size_t s = 0; s < env.solids.size(); ++s) {
      const double d = test::capsuleToSolid(body.capsule[p], env.solids[s]);
      if (d < r.d) r = {d, p, static_cast<int>(s)};
    }
  return r;
}

void checkAgainstReference(const char* name, int configurations, double feed_max_m, double bend_deg) {
  const Environment env = shipped(name);
  Clearance clearance(env, arm());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> feed(0.0, feed_max_m);
  model::ArmPose pose;
  ArmBody body;
  ClearanceResult out;
  int compared = 0;
  double worst = 0;
  for (int k = 0; k < configurations; ++k) {
    const Eigen::VectorXd q = k == 0 ? Eigen::VectorXd::Zero(arm().angles()) : randomAngles(rng, bend_deg);
    clearance.compute(q, k == 0 ? 0.0 : feed(rng), pose, body, out);
    const Reference ref = reference(env, body);
    if (ref.d <= 0) continue;  // overlapping: FCL gives a depth, the samples 0
    ++compared;
    worst = std::max(worst, std::abs(out.distance_m - ref.d));
    EXPECT_NEAR(out.distance_m, ref.d, 5e-4) << name << " configuration " << k;
    // Where the two computations find nearly the same distance to two solids they may name either.
    if (std::abs(ref.d - out.distance_m) < 1e-4 && out.solid != ref.solid) {
      EXPECT_NEAR(test::capsuleToSolid(body.capsule[out.part], env.solids[out.solid]), ref.d, 5e-4);
    }
    // The closest points: on the solid's surface and the capsule's, that distance apart.
    EXPECT_NEAR((out.arm_point - out.solid_point).norm(), out.distance_m, 1e-5);
    EXPECT_NEAR(test::pointToSolid(env.solids[out.solid], out.solid_point), 0.0, 2e-4);
  }
  EXPECT_GT(compared, configurations / 2) << name;
  std::printf("%s: %d configurations compared, largest difference %.3f mm\n", name, compared, worst * 1e3);
}

// 200 random configurations each (50 under the sanitizers: the annulus alone took 26 s there).
constexpr int kConfigurations = static_cast<int>(::cdhm::test::sanitizedCount(200, 4));
TEST(Clearance, AgreesWithTheIndependentComputationInThePipeElbow) { checkAgainstReference("pipe-elbow", kConfigurations, 0.3, 0.6); }
TEST(Clearance, AgreesWithTheIndependentComputationInTheClutteredCell) { checkAgainstReference("cluttered-cell", kConfigurations, 0.6, 6.0); }
TEST(Clearance, AgreesWithTheIndependentComputationInTheEngineAnnulus) { checkAgainstReference("engine-annulus", kConfigurations, 0.2, 0.6); }

TEST(Clearance, TheStraightArmInThePipeHasItsBoreLessItsRadiusRound) {
  const Environment env = shipped("pipe-elbow");
  Clearance clearance(env, arm());
  model::ArmPose pose;
  ArmBody body;
  ClearanceResult out;
  clearance.compute(Eigen::VectorXd::Zero(arm().angles()), 0.0, pose, body, out);
  ASSERT_TRUE(out.valid);
  // 90 mm bore, 40 mm links: 50 mm to the inlet's wall (tessellated within 0.1 mm of the circle).
  EXPECT_NEAR(out.distance_m, 0.050, 1e-4);
  EXPECT_EQ(env.solids[out.solid].name, "inlet");
  EXPECT_GE(out.part, 8);  // only links 8..12 are in the inlet (from x = 1.3 m)
  EXPECT_EQ(out.parts, 13);
  EXPECT_EQ(partName(arm(), out.part).rfind("link ", 0), 0u);
  // A part outside the pipe is farther: the base tube.
  EXPECT_GT(out.part_distance_m[0], 0.05);
}

TEST(Clearance, AnOverlapIsNegative) {
  const Environment env = test::oneBall({1.0, 0.07, 0}, 0.05);
  Clearance clearance(env, arm());
  model::ArmPose pose;
  ArmBody body;
  ClearanceResult out;
  clearance.compute(Eigen::VectorXd::Zero(arm().angles()), 0.0, pose, body, out);
  EXPECT_NEAR(out.distance_m, 0.07 - 0.05 - 0.04, 1e-4);  // 20 mm deep
}

TEST(Clearance, ACycleAllocatesNothing) {
#ifndef CDHM_COUNT_MALLOC
  GTEST_SKIP() << "malloc is AddressSanitizer's here";
#else
  for (const char* name : {"pipe-elbow", "cluttered-cell", "engine-annulus"}) {
    const Environment env = shipped(name);
    Clearance clearance(env, arm());
    model::ArmPose pose;
    pose.resize(arm().joints());
    ArmBody body;
    ClearanceResult out;
    std::mt19937 rng(3);
    std::vector<Eigen::VectorXd> qs;
    for (int k = 0; k < 50; ++k) qs.push_back(randomAngles(rng, 1));
    clearance.compute(qs[0], 0.1, pose, body, out);
    g_mallocs = 0;
    g_count_malloc = true;
    for (const Eigen::VectorXd& q : qs) clearance.compute(q, 0.1, pose, body, out);
    g_count_malloc = false;
    EXPECT_EQ(g_mallocs.load(), 0) << name;
  }
#endif
}

}  // namespace
}  // namespace cdhm::env
