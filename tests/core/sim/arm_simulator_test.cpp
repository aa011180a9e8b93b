// The simulated arm as a whole: servos, encoders, potentiometers, determinism.

#include "core/sim/arm_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/support/test_arm.h"

namespace cdhm::sim {
namespace {

TEST(LeadscrewServo, MovesAtTheSpeedLimitWhenAskedForMore) {
  LeadscrewServo s(0.02, 0.01, -0.02, 0.02);
  s.reset(0.0);
  for (int k = 0; k < 200; ++k) s.step(0.01, 0.001);  // 10 mm away, 0.2 s
  EXPECT_NEAR(s.position(), 0.002, 1e-9);            // exactly 10 mm/s
  EXPECT_NEAR(s.velocity(), 0.01, 1e-9);
  for (int k = 0; k < 2000; ++k) s.step(0.01, 0.001);
  EXPECT_NEAR(s.position(), 0.01, 1e-6);  // then settles on the setpoint
  for (int k = 0; k < 10000; ++k) s.step(0.5, 0.001);
  EXPECT_EQ(s.position(), 0.02);  // and stops at the end of travel
}

TEST(ArmSimulator, MotorAskedFasterThanItsLimitMovesAtTheLimit) {
  ArmSimulator sim(test::defaultArm());
  const auto& arm = sim.model();
  Eigen::VectorXd m(arm.cables());
  sim.motorPositions(m);
  const Eigen::VectorXd start = m;
  Eigen::VectorXd sp = m;
  sp[0] += 0.005;  // 5 mm step on cable 1
  sim.setMotorSetpoints(sp);
  sim.advanceTo(0.2);
  sim.motorPositions(m);
  EXPECT_NEAR(m[0] - start[0], arm.motors.max_speed_m_s * 0.2, 2.0 / arm.motors.countsPerMetre());
}

TEST(ArmSimulator, SensorsAreQuantizedWithTheDocumentedNoise) {
  ArmSimulator sim(test::defaultArm());
  const auto& arm = sim.model();
  Eigen::VectorXi c(arm.angles());
  // Joint 3's α sensor at rest (weightless yaw stays 0): mean = offset, σ ≈ noise_counts.
  const int k = 4;
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int s = 0; s < n; ++s) {
    sim.sampleSensors(c);
    ASSERT_GE(c[k], 0);
    ASSERT_LE(c[k], arm.sensors.maxCount());
    sum += c[k];
    sum2 += double(c[k]) * c[k];
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double expected = sim.sensorTruth(k).offset_counts;
  EXPECT_NEAR(mean, expected, 0.1);
  // Rounding adds 1/12 count² of variance to the Gaussian noise.
  const double sigma = std::sqrt(arm.sensors.noise_counts * arm.sensors.noise_counts + 1.0 / 12.0);
  EXPECT_NEAR(sd, sigma, 0.1 * sigma);
  // Resolution: one count is 1/gain degrees, about 0.02° (Section IV.A).
  EXPECT_NEAR(1.0 / sim.sensorTruth(k).gain_counts_per_deg, 0.02, 0.001);
}

TEST(ArmSimulator, TensionModePretensionsEveryCable) {
  model::ArmModel arm = test::defaultArm();
  arm.sim.gravity_m_s2 = 0;
  ArmSimulator sim(arm);
  sim.setTensionMode(true, 40.0);
  sim.advanceTo(1.5);
  const Eigen::VectorXd& T = sim.physics().tensions();
  EXPECT_NEAR(T.minCoeff(), 40.0, 1.0);
  EXPECT_NEAR(T.maxCoeff(), 40.0, 1.0);
}

TEST(ArmSimulator, SameSeedSameRunBitForBit) {
  auto run = [](unsigned seed) {
    model::ArmModel arm = test::defaultArm();
    arm.sim.seed = seed;
    ArmSimulator sim(arm);
    Eigen::VectorXd sp(arm.cables());
    sim.motorPositions(sp);
    Eigen::VectorXi c(arm.angles());
    std::vector<int> counts;
    std::vector<double> angles;
    for (int cycle = 1; cycle <= 50; ++cycle) {
      sp[12] += 2e-5;  // cable 13 in, slowly
      sim.setMotorSetpoints(sp);
      sim.advanceTo(cycle * 0.01);
      sim.sampleSensors(c);
      counts.insert(counts.end(), c.data(), c.data() + c.size());
      angles.insert(angles.end(), sim.physics().angles().data(), sim.physics().angles().data() + arm.angles());
    }
    return std::make_pair(counts, angles);
  };
  const auto a = run(7), b = run(7), other = run(8);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, other.first);
}

}  // namespace
}  // namespace cdhm::sim
