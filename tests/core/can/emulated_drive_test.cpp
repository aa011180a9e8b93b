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
    // Instant transitions: these tests check what each object and controlword does, not when;
    // the EPOS2's transient states have tests of their own (DriveTransients below).
    drive.setTransitionSyncs(0);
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
    const Epos2Config c{18000, 2000, 4000, -270000, 270000, 512, 3000, 400000, false, {}};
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
  const Epos2Config c{18000, 2000, 4000, -270000, 270000, 512, 3000, 400000, false, {}};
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
  EXPECT_EQ(abortOf(sdoDownload(kNode, {0x1800, 1, 4, 0x40000190})), sdo_abort::kValueRange);
  // A TPDO COB-ID without bit 30 (RTR allowed): refused, the drive answers no remote requests.
  EXPECT_EQ(abortOf(sdoDownload(kNode, {0x1800, 1, 4, 0x00000185})), sdo_abort::kValueRange);
  // 0x6007 outside 0..3.
  EXPECT_EQ(abortOf(sdoDownload(kNode, {0x6007, 0, 2, 7})), sdo_abort::kValueRange);
}

TEST_F(DriveTest, ComesOutOfTheBoxAsMaxonsEdsSays) {
  struct Case {
    std::uint16_t index;
    std::uint8_t sub;
    std::uint32_t value;
  };
  // maxon's EDS for the EPOS2 70/10, firmware 0x2122 (docs/can-objects.md).
  const std::vector<Case> cases = {
      {0x1005, 0, 0x80},
      {0x1016, 0, 2},          {0x1016, 1, 0},          {0x1016, 2, 0},
      {0x1400, 0, 2},          {0x1400, 1, 0x205},      {0x1400, 2, 0xFF},
      {0x1403, 1, 0x505},
      {0x1600, 0, 1},          {0x1600, 1, 0x60400010},
      {0x1601, 0, 2},          {0x1601, 2, 0x60600008},
      {0x1602, 0, 2},          {0x1602, 2, 0x607A0020},
      {0x1603, 0, 2},          {0x1603, 2, 0x60FF0020},
      {0x1800, 0, 3},          {0x1800, 1, 0x40000185}, {0x1800, 2, 0xFF}, {0x1800, 3, 10},
      {0x1801, 1, 0xC0000285}, {0x1802, 1, 0xC0000385}, {0x1803, 1, 0xC0000485},
      {0x1A00, 0, 1},          {0x1A00, 1, 0x60410010},
      {0x1A01, 2, 0x60610008}, {0x1A02, 2, 0x60640020}, {0x1A03, 2, 0x606C0020},
      {0x6007, 0, 3},
      {0x607F, 0, 25000},      {0x60C5, 0, 0xFFFFFFFF},
      {0x6410, 0, 5},          {0x6410, 3, 1},          {0x6410, 4, 25000}, {0x6410, 5, 40},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << std::hex << c.index << "." << int(c.sub));
    const SdoResponse r = sdo(sdoUpload(kNode, c.index, c.sub));
    ASSERT_EQ(r.kind, SdoResponseKind::kUploadData);
    EXPECT_EQ(r.value, c.value);
  }
  EXPECT_EQ(abortOf(sdoUpload(kNode, 0x1400, 3)), sdo_abort::kNoSubindex);  // RPDOs have no inhibit time
  EXPECT_EQ(abortOf(sdoUpload(kNode, 0x6410, 6)), sdo_abort::kNoSubindex);
  // What is written reads back, modelled or not.
  ASSERT_EQ(sdo(sdoDownload(kNode, {0x6410, 4, 4, 12000})).kind, SdoResponseKind::kDownloadAck);
  EXPECT_EQ(sdo(sdoUpload(kNode, 0x6410, 4)).value, 12000u);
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

TEST_F(DriveTest, StrayFramesOnRpdo3CommandTheDriveUntilTheConsoleInvalidatesIt) {
  send(encodeNmt(NmtCommand::kStart, kNode));
  // Factory defaults: RPDO3 (0x405) maps the controlword and 0x607A, and is valid.
  send("405#0600204E0000");
  EXPECT_EQ(drive.driveState(), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(sdo(sdoUpload(kNode, 0x607A, 0)).value, 20000u);
  // Configured: RPDO3 invalid, the same frame does nothing.
  drive.powerOn(0, out);
  configure();
  send(encodeNmt(NmtCommand::kStart, kNode));
  send("405#0600204E0000");
  EXPECT_EQ(drive.driveState(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(sdo(sdoUpload(kNode, 0x607A, 0)).value, 0u);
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

// The EPOS2's transient states, 0x6007 and the limits at enable, with the default timing.
class DriveTransients : public DriveTest {
 protected:
  void SetUp() override {
    DriveTest::SetUp();
    drive.setTransitionSyncs(5);
    configure();
    send(encodeNmt(NmtCommand::kStart, kNode));
    send(encodePositionSetpoint(kNode, 20000));  // preloaded
  }
  // The statuswords of the next `n` SYNCs.
  std::vector<std::uint16_t> syncs(int n) {
    std::vector<std::uint16_t> sw;
    for (int k = 0; k < n; ++k) sw.push_back(statuswordAtSync());
    return sw;
  }
  void enableFully() {
    for (std::uint16_t cw : {0x06, 0x07, 0x0F}) {
      send(encodeControlword(kNode, cw));
      syncs(5);
    }
    ASSERT_EQ(drive.driveState(), DriveState::kOperationEnabled);
  }
};

TEST_F(DriveTransients, EachEnablingStepTakesFiveSyncsAndEnableOperationPassesRefreshAndMeasureInit) {
  EXPECT_EQ(drive.transitionSyncs(), 5);
  send(encodeControlword(kNode, 0x06));
  std::vector<std::uint16_t> sw = syncs(5);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(sw[k] & 0x4F, 0x40) << "SYNC " << k + 1;  // still switch on disabled
  EXPECT_EQ(sw[4] & 0x6F, 0x21);
  send(encodeControlword(kNode, 0x07));
  sw = syncs(5);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(sw[k] & 0x6F, 0x21) << "SYNC " << k + 1;
  EXPECT_EQ(sw[4] & 0x6F, 0x23);
  send(encodeControlword(kNode, 0x0F));
  sw = syncs(4);
  EXPECT_FALSE(drive.motorEnabled()) << "enabled before its transient ended";
  sw.push_back(statuswordAtSync());
  const std::uint16_t remote = statusword::kRemote;
  EXPECT_EQ(sw[0] & ~remote, epos2_status::kRefresh);
  EXPECT_EQ(sw[1] & ~remote, epos2_status::kRefresh);
  EXPECT_EQ(sw[2] & ~remote, epos2_status::kMeasureInit);
  EXPECT_EQ(sw[3] & ~remote, epos2_status::kMeasureInit);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(sw[k] & 0x6F, 0x23) << "SYNC " << k + 1 << ": the transient reads as switched on";
  EXPECT_EQ(sw[4] & 0x6F, 0x27);
  EXPECT_TRUE(drive.motorEnabled());
  EXPECT_EQ(drive.demandCounts(), 20000);
  // Asking again on the way does not restart the wait; disabling is at once.
  send(encodeControlword(kNode, 0x00));
  EXPECT_EQ(drive.driveState(), DriveState::kSwitchOnDisabled);
  EXPECT_FALSE(drive.motorEnabled());
}

TEST_F(DriveTransients, AFaultResetTakesItsSyncsToo) {
  drive.raiseError(emcy_code::kOverCurrent, out);
  ASSERT_EQ(drive.driveState(), DriveState::kFault);
  send(encodeControlword(kNode, 0x00));
  send(encodeControlword(kNode, 0x80));
  EXPECT_TRUE(drive.inTransition());
  const std::vector<std::uint16_t> sw = syncs(5);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(sw[k] & 0x4F, 0x08) << "SYNC " << k + 1;
  EXPECT_EQ(sw[4] & 0x4F, 0x40);
  EXPECT_EQ(drive.lastEmergencyCode(), emcy_code::kNoError);
}

TEST_F(DriveTransients, ALostHeartbeatDoesWhat0x6007Says) {
  struct Case {
    std::int16_t option;
    DriveState after;
  };
  for (const Case c : {Case{0, DriveState::kOperationEnabled}, Case{1, DriveState::kFault},
                       Case{2, DriveState::kSwitchOnDisabled}, Case{3, DriveState::kQuickStopActive}}) {
    SCOPED_TRACE(c.option);
    drive.powerOn(0, out);
    SetUp();
    EXPECT_EQ(sdo(sdoUpload(kNode, epos2_object::kAbortConnectionOption, 0)).value, 1u);  // after configure()
    ASSERT_EQ(sdo(sdoDownload(kNode, {epos2_object::kAbortConnectionOption, 0, 2, static_cast<std::uint32_t>(c.option)})).kind,
              SdoResponseKind::kDownloadAck);
    enableFully();
    send(frameFromText("77F#05"), 1'000'000);
    out.clear();
    drive.tick(1'101'000, out);
    ASSERT_FALSE(out.empty());
    const Result<Emergency> e = decodeEmergency(out.back());
    ASSERT_TRUE(e.ok());
    EXPECT_EQ(e->error_code, emcy_code::kHeartbeatLost);
    EXPECT_EQ(drive.driveState(), c.after);
    EXPECT_EQ(drive.motorEnabled(), c.after == DriveState::kOperationEnabled);
  }
  // Quick Stop Active: a shutdown is no way out, disable voltage is.
  send(encodeControlword(kNode, 0x06));
  EXPECT_EQ(drive.driveState(), DriveState::kQuickStopActive);
  send(encodeControlword(kNode, 0x00));
  EXPECT_EQ(drive.driveState(), DriveState::kSwitchOnDisabled);
  // Values outside 0..3 are refused.
  EXPECT_EQ(abortOf(sdoDownload(kNode, {epos2_object::kAbortConnectionOption, 0, 2, 4})), sdo_abort::kValueRange);
}

TEST_F(DriveTransients, EnablingOutsideTheSoftwareLimitsFaultsWithEmcyFF09) {
  drive.setActualPosition(280000);  // the configured limits are ±270000
  send(encodePositionSetpoint(kNode, 280000));
  for (std::uint16_t cw : {0x06, 0x07}) {
    send(encodeControlword(kNode, cw));
    syncs(5);
  }
  send(encodeControlword(kNode, 0x0F));
  syncs(5);
  EXPECT_EQ(drive.driveState(), DriveState::kFault);
  EXPECT_EQ(drive.lastEmergencyCode(), emcy_code::kSoftwarePositionLimit);
  EXPECT_FALSE(drive.motorEnabled());
}

}  // namespace
}  // namespace cdhm::can::emulation
