// Tension over CAN in real time (issue 30): cdhm-armsim's drives map their current (0x6078) into
// TPDO1, the console's CanArm reads each cable's force from it, so the arm is pretensioned over
// virtualcan; an E-STOP after a 10° step then holds it. Checked against cdhm-armsim's truth
// (--truth: a row per SYNC, row k at SYNC k). tests/core/can/can_arm_tension_test.cpp does the
// same in simulated time; CdhmRunHardware.PretensionsFromTheDrivesCurrents… through `cdhm run`.

#include <gtest/gtest.h>

#include <QFile>
#include <QStringList>
#include <QTemporaryDir>
#include <cmath>
#include <numbers>
#include <vector>

#include "tests/integration/armsim_process.h"

namespace cdhm::test {
namespace {

// cdhm-armsim's truth file: the header's columns, then a row per SYNC (row 0 at power-on).
struct TruthFile {
  QStringList header;
  std::vector<std::vector<double>> rows;
};
TruthFile readTruth(const QString& path) {
  TruthFile t;
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly | QIODevice::Text)) << path.toStdString();
  t.header = QString::fromUtf8(f.readLine()).trimmed().split(',');
  while (!f.atEnd()) {
    const QStringList cells = QString::fromUtf8(f.readLine()).trimmed().split(',');
    if (cells.size() != t.header.size()) break;  // the last line, cut by the kill
    std::vector<double> row;
    for (const QString& c : cells) row.push_back(c.toDouble());
    t.rows.push_back(std::move(row));
  }
  return t;
}

TEST(CanTension, PretensionedOverVirtualcanAnEStopAfterATenDegreeStepHoldsEveryJointForTenSeconds) {
  QTemporaryDir dir;
  const QString truth_path = dir.path() + "/truth.csv";
  Armsim sim;
  ASSERT_TRUE(sim.start({"--truth", truth_path})) << sim.output().toStdString();
  Console console(sim.spec());
  std::string error;
  ASSERT_TRUE(console.start(error, false)) << error;
  ASSERT_TRUE(console.cycle->capabilities().measures_tension);
  ASSERT_TRUE(console.cycle->beginPretension());
  for (int k = 0; k < 1000 && console.cycle->state() == runtime::State::kPretensioning; ++k) console.step();
  ASSERT_EQ(console.cycle->state(), runtime::State::kReady) << console.cycle->lastFault().text.data();
  const std::uint64_t ready_sync = console.can_arm->syncCount();
  ASSERT_TRUE(console.cycle->start());
  Eigen::VectorXd desired = Eigen::VectorXd::Zero(console.arm.angles());
  desired[0] = 10.0 * std::numbers::pi / 180.0;
  console.cycle->setDesired(desired);
  for (int k = 0; k < 300; ++k) console.step();  // 3 s: the step settles
  console.cycle->emergencyStop();
  console.step();
  ASSERT_EQ(console.cycle->state(), runtime::State::kEStopped);
  const std::uint64_t stop_sync = console.can_arm->syncCount();
  for (int k = 0; k < 1010; ++k) console.step();  // 10 s and a little
  const std::uint64_t end_sync = console.can_arm->syncCount();
  EXPECT_FALSE(console.can_arm->fault().active()) << console.can_arm->fault().text.data();
  console.can_arm->disconnect();
  sim.stop();

  const TruthFile truth = readTruth(truth_path);
  const model::ArmModel& arm = console.arm;
  const int alpha1 = static_cast<int>(truth.header.indexOf("alpha_deg_1"));
  ASSERT_EQ(truth.header.indexOf("tension_N_1"), 1);
  ASSERT_GT(alpha1, 0);
  ASSERT_GE(truth.rows.size(), end_sync + 1) << "a truth row per SYNC";
  // Pretensioned: every joint's three cables at the target on average, within 10 %.
  const std::vector<double>& ready = truth.rows[ready_sync];
  for (int i = 0; i < arm.joints(); ++i) {
    double mean = 0;
    for (int local = 0; local < 3; ++local) mean += ready[static_cast<std::size_t>(1 + arm.jointCable(i, local))] / 3.0;
    EXPECT_NEAR(mean, arm.cable.pretension_N, 0.1 * arm.cable.pretension_N) << "joint " << i + 1;
  }
  // At the E-STOP α1 stood at 10°; for 10 s after it every joint moved less than 0.1°.
  const std::vector<double>& at_stop = truth.rows[stop_sync];
  EXPECT_NEAR(at_stop[static_cast<std::size_t>(alpha1)], 10.0, 0.3);
  double worst = 0;
  for (std::uint64_t k = stop_sync; k <= stop_sync + 1000; ++k)
    for (int a = 0; a < arm.angles(); ++a)
      worst = std::max(worst, std::abs(truth.rows[k][static_cast<std::size_t>(alpha1 + a)] - at_stop[static_cast<std::size_t>(alpha1 + a)]));
  EXPECT_LT(worst, 0.1);
  std::printf("over virtualcan: Ready at SYNC %llu; after the E-STOP every joint within %.4f deg for 10 s\n",
              static_cast<unsigned long long>(ready_sync), worst);
}

}  // namespace
}  // namespace cdhm::test
