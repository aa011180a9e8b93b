// `cdhm can-map` (issue 31): an arm file's `can` section for its number of joints, within the
// bus-load budget, and one that loads; the shipped arm's own section for 12 joints on 4 buses.

#include <gtest/gtest.h>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <set>

#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "tests/support/edited_arm.h"
#include "tests/support/run_program.h"

namespace {

using cdhm::test::runProgram;

QJsonObject shippedCan() {
  QFile f(QString::fromStdString(cdhm::test::resourcePath("arms/sjtu-cdhm12.json")));
  EXPECT_TRUE(f.open(QIODevice::ReadOnly));
  return QJsonDocument::fromJson(f.readAll()).object()["can"].toObject();
}

TEST(CanMap, TwelveJointsOnFourBusesIsTheShippedArmsOwnSection) {
  const auto r = runProgram("cdhm", {"can-map", "--buses", "4"});
  ASSERT_EQ(r.code, 0) << r.describe();
  const QJsonObject printed = QJsonDocument::fromJson(r.out).object();
  EXPECT_EQ(printed, shippedCan()) << r.out.toStdString();
  // Each bus's load on standard error: 25.0, 25.0, 23.6, 25.9 % (the arm file's notes: 25-26 %).
  EXPECT_NE(r.err.indexOf("can3: 10 drives, 1 boards: 25.9 % at 100 Hz"), -1) << r.describe();
}

// The 24-joint arm of docs/arms.md, its file still carrying the 12-joint section (which the loader
// refuses for it): can-map prints the fewest buses within 70 %, and the file with that section loads.
TEST(CanMap, ATwentyFourJointArmGetsASectionThatLoadsWithEveryCableOnceWithinTheBudget) {
  QTemporaryDir dir;
  const QString path = dir.filePath("light-24.json");
  auto light24 = [](QJsonObject& root) {
    const QJsonValue can = root["can"];
    cdhm::test::makeFamilyArm(root, 24, 0.045, 0.04);
    cdhm::test::setArmField(root, "cables", "pretension_N", 30);
    root["can"] = can;
  };
  ASSERT_TRUE(cdhm::test::writeEditedArm(path, light24));
  EXPECT_THROW(cdhm::io::loadArmFileWithBusMap(path.toStdString()), cdhm::io::InputError);
  const auto r = runProgram("cdhm", {"can-map", "--arm", path});
  ASSERT_EQ(r.code, 0) << r.describe();
  // 72 cable drives and the feed over 3 buses: 24 + 4 boards, 24 + 4, 25 + 4, the worst 65.7 %.
  EXPECT_NE(r.err.indexOf("can2: 25 drives, 4 boards: 65.7 % at 100 Hz"), -1) << r.describe();
  const QJsonObject printed = QJsonDocument::fromJson(r.out).object();
  ASSERT_TRUE(cdhm::test::writeEditedArm(path, [&](QJsonObject& root) {
    light24(root);
    root["can"] = printed;
  }));
  const cdhm::io::ArmFile loaded = cdhm::io::loadArmFileWithBusMap(path.toStdString());
  ASSERT_TRUE(loaded.bus_map.has_value());
  const cdhm::model::BusMap& map = *loaded.bus_map;
  EXPECT_EQ(map.buses.size(), 3u);
  std::set<int> cables;
  for (const auto& d : map.drives) cables.insert(d.cable);
  EXPECT_EQ(cables.size(), 73u);  // 72 cables and the feed, each once
  EXPECT_EQ(map.boards.size(), 12u);
}

TEST(CanMap, TooFewBusesIsRefusedSayingHowManyItTakes) {
  QTemporaryDir dir;
  const QString path = dir.filePath("thirty-six.json");
  ASSERT_TRUE(cdhm::test::writeEditedArm(path, [](QJsonObject& root) {
    cdhm::test::makeFamilyArm(root, 36, 0.02, 0.04);
    cdhm::test::setArmField(root, "cables", "pretension_N", 20);
    cdhm::test::setArmField(root, "controller", "ff_min_tension_N", 6);
  }));
  const auto r = runProgram("cdhm", {"can-map", "--arm", path, "--buses", "3"});
  EXPECT_EQ(r.code, 2) << r.describe();
  EXPECT_TRUE(r.out.isEmpty()) << r.describe();
  EXPECT_NE(r.err.indexOf("--buses: 3 buses carry up to 96.9 % at 100 Hz, above the 70 % limit: it takes 5 buses"), -1)
      << r.describe();
  const auto zero = runProgram("cdhm", {"can-map", "--buses", "0"});
  EXPECT_EQ(zero.code, 2) << zero.describe();
  EXPECT_NE(zero.err.indexOf("--buses: must be a whole number from 1 to 16, not '0'"), -1) << zero.describe();
}

}  // namespace
