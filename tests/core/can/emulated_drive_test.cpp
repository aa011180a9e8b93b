// Tests of core/can/emulation/emulated_drive: the EPOS2-like drive behind cdhm-armsim. Frames are
// written as protocol.md writes them.

#include "core/can/emulation/emulated_drive.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/can/cob_id.h"
#include "core/can/drive_pdo.h"
#include "core/can/emcy.h"
#include "core/can/epos2_config.h"
#include "core/can/nmt.h"
#include "core/can/sdo.h"
#include "core/can/sdo_abort.h"
#include "tests/core/can/can_test_support.h"

namespace cdhm::can::emulation {
namespace {

using test::frameFromText;
using test::frameText;

constexpr std::uint8_t kNode = 5;

class DriveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    drive.setActualPosition(20000);
    drive.powerOn(0, out);
  }
  // Sends `f` at time `t_us`; returns what the drive answered, as text.
  std::vector<std::string> send(const Frame& f, std::int64_t t_us = 0) {
    out.clear();
    drive.receive(f, t_us, out);
    std::vector<std::string> s;
    for (const Frame& o : out) s.push_back(frameText(o));
    return s;
  }
  std::vector<std::string> send(const char* text) { return send(frameFromText(text)); }
  SdoResponse sdo(const SdoRequest& r) {
    out.clear();
    drive.receive(*encodeSdoRequest(r), 0, out);
    EXPECT_EQ(out.size(), 1u);
    const Result<SdoResponse> resp = decodeSdoResponse(out.at(0), r);
    EXPECT_TRUE(resp.ok()) << resp.reason();
    return resp.ok() ? *resp : SdoResponse{};
  }
  std::uint32_t abortOf(const SdoRequest& r) {
    const SdoResponse resp = sdo(r);
    EXPECT_EQ(resp.kind, SdoResponseKind::kAbort);
    return resp.abort_code;
  }
  void configure() {
    const Epos2Config c{18000, 2000, 4000, -270000, 270000};
    const auto writes = epos2Configuration(kNode, c);
    ASSERT_TRUE(writes.ok());
    for (const SdoWrite& w : *writes)
      ASSERT_EQ(sdo(sdoDownload(kNode, w)).kind, SdoResponseKind::kDownloadAck) << w.index;
  }
  void enable(std::int32_t preload) {
    send(encodeNmt(NmtCommand::kStart, kNode));
    send(encodePositionSetpoint(kNode, preload));
    send(encodeSync());
    for (std::uint16_t cw : {0x06, 0x07, 0x0F}) send(encodeControlword(kNode, cw));
  }
  std::uint16_t statuswordAtSync() {
    send(encodeSync());
    for (const Frame& f : out) {
      const Result<DriveFeedback> fb = decodeDriveFeedback(f);
      if (fb.ok()) return fb->statusword;
    }
    ADD_FAILURE() << "no TPDO1 at the SYNC";
    return 0;
  }

  EmulatedDrive drive{kNode};
  FrameOut out;
};

TEST_F(DriveTest, BootsUpPreOperationalAndSwitchOnDisabled) {
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(frameText(out[0]), "705#00");
  EXPECT_EQ(drive.nmtState(), NmtState::kPreOperational);
  EXPECT_EQ(drive.driveState(), DriveState::kSwitchOnDisabled);
  // Pre-operational: no PDO on SYNC.
  EXPECT_TRUE(send("080#").empty());
  // Reset communication: boot-up again.
  EXPECT_EQ(send("000#8205"), std::vector<std::string>{"705#00"});
  // Other nodes' NMT is not for it.
  EXPECT_TRUE(send("000#0106").empty());
  EXPECT_EQ(drive.nmtState(), NmtState::kPreOperational);
}

TEST_F(DriveTest, TakesTheConsolesConfigurationAndReadsEveryObjectBack) {
  const Epos2Config c{18000, 2000, 4000, -270000, 270000};
  const auto writes = epos2Configuration(kNode, c);
  ASSERT_TRUE(writes.ok());
  for (const SdoWrite& w : *writes) {
    const SdoResponse r = sdo(sdoDownload(kNode, w));
    ASSERT_EQ(r.kind, SdoResponseKind::kDownloadAck)
        << std::hex << w.index << ":" << int(w.subindex) << " abort " << r.abort_code;
  }
  for (const SdoWrite& w : finalObjectValues(*writes)) {
    const SdoResponse r = sdo(sdoUpload(kNode, w.index, w.subindex));
    EXPECT_TRUE(readBackMatches(w, r))
        << std::hex << w.index << ":" << int(w.subindex) << " = " << r.value;
  }
  EXPECT_EQ(drive.modeOfOperation(), -1);
}

TEST_F(DriveTest, RefusesWhatAnEpos2Refuses) {
  // Unknown object, unknown subindex, read-only, wrong length.
  EXPECT_EQ(abortOf(sdoUpload(kNode, 0x2345, 0)), sdo_abort::kNoObject);
  EXPECT_EQ(abortOf(sdoUpload(kNode, 0x607D, 7)), sdo_abort::kNoSubindex);
  EXPECT_EQ(abortOf(sdoDownload(kNode, {0x6041, 0, 2, 0})), sdo_abort::kReadOnly);
  EXPECT_EQ(abortOf(sdoDownload(kNode, {0x6065, 0, 2, 100})), sdo_abort::kLengthMismatch);
  // Mapping a valid PDO, or its entries while sub 0 is not 0: CiA 301's procedure is required.
  EXPECT_EQ(abortOf(sdoDownload(kNode, {0x1600, 0, 1, 0})), sdo_abort::kUnsupportedAccess);
  EXPECT_EQ(sdo(sdoDownload(kNode, {0x1400, 1, 4, 0x80000205})).kind,
            SdoResponseKind::kDownloadAck);
  EXPECT_EQ(abortOf(sdoDownload(kNode, {0x1600, 1, 4, 0x20620020})), sdo_abort::kUnsupportedAccess);
  EXPECT_EQ(sdo(sdoDownload(kNode, {0x1600, 0, 1, 0})).kind, SdoResponseKind::kDownloadAck);
  EXPECT_EQ(abortOf(sdoDownload(kNode, {0x1600, 1, 4, 0x20620010})),
            sdo_abort::kCannotMap);  // wrong length
  EXPECT_EQ(abortOf(sdoDownload(kNode, {0x1600, 1, 4, 0x10000020})),
            sdo_abort::kCannotMap);  // not mappable
  // A valid PDO's COB-ID cannot change without invalidating it first.
  EXPECT_EQ(abortOf(sdoDownload(kNode, {0x1800, 1, 4, 0x00000190})), sdo_abort::kValueRange);
}

TEST_F(DriveTest, AppliesTheSetpointAtTheNextSyncAndReportsOnEverySync) {
  configure();
  enable(20000);
  ASSERT_TRUE(drive.motorEnabled());
  EXPECT_EQ(drive.demandCounts(), 20000);
  // RPDO1 is buffered until the SYNC; TPDO1 at that SYNC still reports the state before it.
  send(encodePositionSetpoint(kNode, 20500));
  EXPECT_EQ(drive.demandCounts(), 20000);
  const std::vector<std::string> at_sync = send("080#");
  ASSERT_EQ(at_sync.size(), 1u);
  const Result<DriveFeedback> fb = decodeDriveFeedback(frameFromText(at_sync[0].c_str()));
  ASSERT_TRUE(fb.ok()) << at_sync[0];
  EXPECT_EQ(fb->position_counts, 20000);
  EXPECT_EQ(fb->statusword & 0x6F, 0x27);
  EXPECT_EQ(drive.demandCounts(), 20500);
  EXPECT_EQ(drive.statusword() & 0x6F, 0x27);
}

TEST_F(DriveTest, EnablesThroughTheCia402States) {
  configure();
  send(encodeNmt(NmtCommand::kStart, kNode));
  send(encodePositionSetpoint(kNode, 20000));  // preloaded: enabling moves nothing
  EXPECT_EQ(statuswordAtSync() & 0x4F, 0x40);  // switch on disabled
  send(encodeControlword(kNode, 0x06));
  EXPECT_EQ(statuswordAtSync() & 0x6F, 0x21);
  send(encodeControlword(kNode, 0x07));
  EXPECT_EQ(statuswordAtSync() & 0x6F, 0x23);
  send(encodeControlword(kNode, 0x0F));
  EXPECT_EQ(statuswordAtSync() & 0x6F, 0x27);
  // Disable voltage: switch on disabled, the motor holds.
  send(encodeControlword(kNode, 0x00));
  EXPECT_EQ(statuswordAtSync() & 0x4F, 0x40);
  EXPECT_FALSE(drive.motorEnabled());
  EXPECT_EQ(drive.demandCounts(), drive.actualPosition());
}

TEST_F(DriveTest, EnablingWithoutPreloadIsAJumpThatFaultsWithEmcy8611) {
  configure();
  send(encodeNmt(NmtCommand::kStart, kNode));
  for (std::uint16_t cw : {0x06, 0x07, 0x0F}) send(encodeControlword(kNode, cw));
  // The setpoint is still 0, 20000 counts from the motor: the servo would jump.
  EXPECT_EQ(drive.demandCounts(), 0);
  const std::vector<std::string> at_sync = send("080#");
  ASSERT_EQ(at_sync.size(), 2u);
  const Result<Emergency> e = decodeEmergency(frameFromText(at_sync[0].c_str()));
  ASSERT_TRUE(e.ok()) << at_sync[0];
  EXPECT_EQ(e->error_code, emcy_code::kFollowingError);
  EXPECT_EQ(drive.driveState(), DriveState::kFault);
  EXPECT_TRUE(drive.statusword() & statusword::kFollowingError);
  EXPECT_FALSE(drive.motorEnabled());
  // Fault reset: 0x00, then the rising edge of bit 7; EMCY 0x0000 says the error is gone.
  send(encodeControlword(kNode, 0x00));
  const std::vector<std::string> reset = send(encodeControlword(kNode, 0x80));
  EXPECT_EQ(reset, std::vector<std::string>{"085#0000000000000000"});
  EXPECT_EQ(drive.driveState(), DriveState::kSwitchOnDisabled);
}

TEST_F(DriveTest, EnablingWithThePreloadedPositionMovesNothing) {
  configure();
  enable(20000);
  EXPECT_EQ(drive.demandCounts(), 20000);
  EXPECT_EQ(statuswordAtSync() & 0x6F, 0x27);
  EXPECT_EQ(drive.lastEmergencyCode(), 0);
}

TEST_F(DriveTest, ProducesHeartbeatsAndFaultsWhenTheConsolesStop) {
  configure();
  out.clear();
  drive.tick(0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(frameText(out[0]), "705#7F");
  out.clear();
  drive.tick(99'000, out);
  EXPECT_TRUE(out.empty());
  drive.tick(100'000, out);
  EXPECT_EQ(out.size(), 1u);
  // The consumer arms at the console's first heartbeat and faults 100 ms after its last one.
  enable(20000);
  send(frameFromText("77F#05"), 200'000);
  out.clear();
  drive.tick(300'000, out);  // exactly 100 ms: not yet
  EXPECT_EQ(drive.driveState(), DriveState::kOperationEnabled);
  out.clear();
  drive.tick(301'000, out);
  ASSERT_FALSE(out.empty());
  const Result<Emergency> e = decodeEmergency(out.back());
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->error_code, emcy_code::kHeartbeatLost);
  EXPECT_EQ(drive.driveState(), DriveState::kFault);
  EXPECT_FALSE(drive.motorEnabled());
}

TEST_F(DriveTest, StrayFramesOnRpdo3CommandTheAxisUntilTheConsoleInvalidatesIt) {
  send(encodeNmt(NmtCommand::kStart, kNode));
  // Factory defaults: RPDO3 (0x405) maps controlword + setpoint, and is valid.
  send("405#0600204E0000");
  EXPECT_EQ(drive.driveState(), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(drive.setpointCounts(), 20000);
  // Configured: RPDO3 invalid, the same frame does nothing.
  drive.powerOn(0, out);
  configure();
  send(encodeNmt(NmtCommand::kStart, kNode));
  send("405#0600204E0000");
  EXPECT_EQ(drive.driveState(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(drive.setpointCounts(), 0);
}

TEST_F(DriveTest, ASetpointBeyondTheSoftwareLimitsFaultsWithEmcyFF09) {
  configure();
  enable(20000);
  send(encodePositionSetpoint(kNode, 300000));
  const std::vector<std::string> at_sync = send("080#");
  ASSERT_EQ(at_sync.size(), 2u);
  EXPECT_EQ(at_sync[1].substr(0, 8), "085#09FF");
  EXPECT_EQ(drive.driveState(), DriveState::kFault);
}

TEST_F(DriveTest, PowerOffIsSilence) {
  drive.powerOff();
  EXPECT_TRUE(send("000#0105").empty());
  out.clear();
  drive.tick(1'000'000, out);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace cdhm::can::emulation
