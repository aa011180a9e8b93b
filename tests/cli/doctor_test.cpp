// `cdhm doctor` (issue 33) says the truth about this machine: each finding checked here against the
// machine itself, independently of the doctor's code; bad input is a finding, not a crash.

#include <pthread.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <thread>

#include "tests/support/edited_arm.h"
#include "tests/support/run_program.h"

namespace {

using cdhm::test::runProgram;

bool socketCanHere() {
  const int s = ::socket(29 /* PF_CAN */, SOCK_RAW, 1 /* CAN_RAW */);
  if (s < 0) return false;
  ::close(s);
  return true;
}

bool realtimeAllowedHere() {
  bool ok = false;
  std::thread t([&] {
    sched_param p{};
    p.sched_priority = 10;
    ok = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
  });
  t.join();
  return ok;
}

cdhm::test::ProgramResult doctor(const QStringList& args, const QStringList& env = {}) {
  cdhm::test::RunOptions o;
  o.env = env;
  return runProgram("cdhm", QStringList{"doctor"} + args, o);
}

TEST(CdhmDoctor, TheSimulatedArmNeedsItsArmFileAndRealTimeIsSaidAsItIs) {
  const auto r = doctor({}, {"DISPLAY="});
  const QString out = QString::fromUtf8(r.out);
  EXPECT_EQ(r.code, 0) << r.describe("cdhm doctor");
  EXPECT_TRUE(out.contains(QRegularExpression(R"(ok +arm file +\S+sjtu-cdhm12.json: .*12 joints, 36 cables, 4 CAN buses)"))) << out.toStdString();
  EXPECT_EQ(out.contains(QRegularExpression(R"(ok +real-time +SCHED_FIFO allowed)")), realtimeAllowedHere()) << out.toStdString();
  EXPECT_TRUE(out.contains(QRegularExpression(R"(advice +display +none \(DISPLAY unset\))"))) << out.toStdString();
  EXPECT_TRUE(out.contains("everything this mode needs is there")) << out.toStdString();
}

TEST(CdhmDoctor, SocketCanIsFoundOrNotAsTheKernelHasIt) {
  const auto r = doctor({"--can", "socketcan"});
  const QString out = QString::fromUtf8(r.out);
  if (socketCanHere()) {
    EXPECT_TRUE(out.contains(QRegularExpression(R"(ok +SocketCAN +in the kernel)"))) << out.toStdString();
  } else {
    EXPECT_EQ(r.code, 1) << r.describe("cdhm doctor --can socketcan");
    EXPECT_TRUE(out.contains(QRegularExpression(R"(MISSING +SocketCAN +this kernel has no SocketCAN.*modprobe can)"))) << out.toStdString();
  }
  // On a real arm SCHED_FIFO is needed, not advised.
  if (!realtimeAllowedHere()) {
    EXPECT_TRUE(out.contains(QRegularExpression(R"(MISSING +real-time)"))) << out.toStdString();
  }
}

TEST(CdhmDoctor, BadCanSpecsAndArmFilesAreFindingsNotCrashes) {
  QTemporaryDir dir;
  const auto unknown = doctor({"--can", "nosuchplugin:can0"});
  EXPECT_EQ(unknown.code, 1) << unknown.describe("cdhm doctor --can nosuchplugin:can0");
  EXPECT_TRUE(QString::fromUtf8(unknown.out).contains(QRegularExpression(R"(MISSING +CAN +no Qt CAN plugin "nosuchplugin")")))
      << unknown.out.toStdString();
  const auto malformed = doctor({"--can", "virtualcan:can0,can1,can2,can3,can4"});
  EXPECT_EQ(malformed.code, 1);
  EXPECT_TRUE(QString::fromUtf8(malformed.out).contains(QRegularExpression(R"(MISSING +CAN +--can virtualcan:can0,can1,can2,can3,can4: )")))
      << malformed.out.toStdString();
  const auto missing = doctor({"--arm", dir.path() + "/none.json", "--can", "virtualcan:can0,can1"});
  EXPECT_EQ(missing.code, 1);
  const QString out = QString::fromUtf8(missing.out);
  EXPECT_TRUE(out.contains(QRegularExpression(R"(MISSING +arm file +\S+none.json: cannot be read)"))) << out.toStdString();
  EXPECT_TRUE(out.contains(QRegularExpression(R"(MISSING +CAN +not checked: the arm file did not load)"))) << out.toStdString();
  const auto bad_option = doctor({"--nonsense"});
  EXPECT_EQ(bad_option.code, 2) << "an unknown option is a usage error";
}

// Feasible: the buses' worst-case load at the arm file's rate within 70 % (two virtualcan channels
// carry the four buses: 49 % at 100 Hz, 98 % at 200 Hz).
TEST(CdhmDoctor, ARateTheBusesCannotCarryIsMissing) {
  QTemporaryDir dir;
  const QString path = dir.path() + "/fast.json";
  ASSERT_TRUE(cdhm::test::writeEditedArm(path, [](QJsonObject& arm) { cdhm::test::setArmField(arm, "controller", "rate_hz", 200); }));
  const auto ok = doctor({"--can", "virtualcan:can0,can1"});
  EXPECT_TRUE(QString::fromUtf8(ok.out).contains(QRegularExpression(R"(ok +bus load +worst-case 49\.1 % at 100 Hz)"))) << ok.out.toStdString();
  const auto fast = doctor({"--arm", path, "--can", "virtualcan:can0,can1"});
  EXPECT_EQ(fast.code, 1) << fast.describe("cdhm doctor");
  EXPECT_TRUE(QString::fromUtf8(fast.out).contains(QRegularExpression(R"(MISSING +bus load +worst-case 9\d\.\d % at 200 Hz)"))) << fast.out.toStdString();
}

TEST(CdhmDoctor, ADisplayNobodyServesIsSaid) {
  const auto r = doctor({}, {"DISPLAY=:4711"});
  EXPECT_TRUE(QString::fromUtf8(r.out).contains(QRegularExpression(R"(advice +display +DISPLAY=:4711 but no X server listens there)")))
      << r.out.toStdString();
  EXPECT_EQ(r.code, 0) << "the display is advice: cdhm runs without one";
}

}  // namespace
