// Tests of core/can/epos2_config: the configuration sequence of one drive, frame by frame.

#include "core/can/epos2_config.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/can/sdo.h"
#include "tests/core/can/can_test_support.h"

namespace cdhm::can {
namespace {

using test::frameText;

Epos2Config exampleConfig() {
  Epos2Config config;
  config.max_following_error_counts = 2000;
  config.continuous_current_limit_mA = 1000;
  config.output_current_limit_mA = 2000;
  config.min_position_counts = -100000;
  config.max_position_counts = 100000;
  config.encoder_pulses = 512;
  config.max_profile_velocity_rpm = 3296;
  config.max_acceleration_rpm_s = 329590;
  return config;
}

TEST(CanEpos2Config, SequenceFrameByFrame) {
  // Written by hand from protocol.md and CiA 301 (not from the code): drive 5.
  const std::vector<std::string> expected = {
      "605#2305100080000000",  // 0x1005 = 0x80, SYNC COB-ID
      "605#2F606000FF000000",  // 0x6060 = −1, Position Mode
      // RPDO1 ← 0x2062, type 1
      "605#2300140105020080",  // 0x1400.1 = 0x80000205 (invalid)
      "605#2F00140201000000",  // 0x1400.2 = 1
      "605#2F00160000000000",  // 0x1600.0 = 0
      "605#2300160120006220",  // 0x1600.1 = 0x20620020
      "605#2F00160001000000",  // 0x1600.0 = 1
      "605#2300140105020000",  // 0x1400.1 = 0x205 (valid)
      // RPDO2 ← 0x6040, type 255
      "605#2301140105030080", "605#2F011402FF000000", "605#2F01160000000000",
      "605#2301160110004060",  // 0x60400010
      "605#2F01160001000000", "605#2301140105030000",
      // RPDO3, RPDO4 off
      "605#2302140105040080", "605#2303140105050080",
      // TPDO1 ← 0x6041 + 0x6064, type 1
      "605#23001801850100C0", "605#2F00180201000000", "605#2F001A0000000000",
      "605#23001A0110004160",  // 0x60410010
      "605#23001A0220006460",  // 0x60640020
      "605#23001A0310007860",  // 0x60780010: current actual
      "605#2F001A0003000000", "605#2300180185010040",  // valid, bit 30 (no RTR) kept
      // TPDO2..4 off
      "605#23011801850200C0", "605#23021801850300C0", "605#23031801850400C0",
      // Limits
      "605#23656000D0070000",  // 0x6065 = 2000
      "605#2B106401E8030000",  // 0x6410.1 = 1000 mA
      "605#2B106402D0070000",  // 0x6410.2 = 2000 mA
      "605#237D60016079FEFF",  // 0x607D.1 = −100000
      "605#237D6002A0860100",  // 0x607D.2 = 100000
      // Heartbeats
      "605#2B07600001000000",  // 0x6007 = 1: fault on a lost heartbeat
      "605#2B17100064000000",  // 0x1017 = 100 ms
      "605#2316100164007F00",  // 0x1016.1 = node 0x7F, 100 ms
      // The drive's own limits
      "605#2310220100020000",  // 0x2210.1 = 512 encoder pulses (U32)
      "605#237F6000E00C0000",  // 0x607F = 3296 rpm
      "605#23C5600076070500",  // 0x60C5 = 329590 rpm/s
  };
  const Result<std::vector<SdoWrite>> writes = epos2Configuration(5, exampleConfig());
  ASSERT_TRUE(writes.ok()) << writes.reason();
  ASSERT_EQ(writes->size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE(i);
    const Result<Frame> frame = encodeSdoRequest(sdoDownload(5, (*writes)[i]));
    ASSERT_TRUE(frame.ok()) << frame.reason();
    EXPECT_EQ(frameText(*frame), expected[i]);
  }
}

TEST(CanEpos2Config, TheFeedsHomingParametersFollowItsLimits) {
  // Written by hand from the EDS's object types: drive 37, method −4 (current threshold toward
  // the negative stop), 1200 rpm both ways, 12000 rpm/s, 5 mm (20480 counts) off the stop, home
  // position 20480, threshold 1500 mA.
  Epos2Config config = exampleConfig();
  config.has_homing = true;
  config.homing = {-4, 1200, 1200, 12000, 20480, 20480, 1500};
  const std::vector<std::string> expected = {
      "625#2F986000FC000000",  // 0x6098 = −4 (I8)
      "625#23996001B0040000",  // 0x6099.1 = 1200 rpm
      "625#23996002B0040000",  // 0x6099.2 = 1200 rpm
      "625#239A6000E02E0000",  // 0x609A = 12000 rpm/s
      "625#237C600000500000",  // 0x607C = 20480 counts
      "625#2381200000500000",  // 0x2081 = 20480 counts
      "625#2B802000DC050000",  // 0x2080 = 1500 mA (U16)
  };
  const Result<std::vector<SdoWrite>> writes = epos2Configuration(37, config);
  ASSERT_TRUE(writes.ok()) << writes.reason();
  ASSERT_GE(writes->size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE(i);
    const Result<Frame> frame = encodeSdoRequest(sdoDownload(37, (*writes)[writes->size() - expected.size() + i]));
    ASSERT_TRUE(frame.ok()) << frame.reason();
    EXPECT_EQ(frameText(*frame), expected[i]);
  }
  // A switch method writes no threshold; a method the EPOS2 has but this console does not use,
  // or a negative offset, is refused.
  config.homing.method = 17;
  ASSERT_TRUE(epos2Configuration(37, config).ok());
  EXPECT_NE(epos2Configuration(37, config)->back().index, 0x2080);
  config.homing.method = 7;
  EXPECT_FALSE(epos2Configuration(37, config).ok());
  config.homing.method = -4;
  config.homing.offset_counts = -1;
  EXPECT_FALSE(epos2Configuration(37, config).ok());
}

TEST(CanEpos2Config, MotorRpmOfAnArmFileSpeed) {
  // The paper-like cable motor: 9.0e6 counts/m, 2048 counts/rev: 10 mm/s = 43.9 rev/s.
  EXPECT_EQ(motorRpm(0.01, 2048 * 4.4 / 0.001, 2048), 2640u);
  EXPECT_EQ(motorRpm(0.01, 4096000, 2048), 1200u);
  EXPECT_EQ(motorRpm(0.0, 4096000, 2048), 0u);
}

TEST(CanEpos2Config, EveryWriteIsAcknowledgedByItsOwnAck) {
  const Result<std::vector<SdoWrite>> writes = epos2Configuration(37, exampleConfig());
  ASSERT_TRUE(writes.ok()) << writes.reason();
  for (const SdoWrite& write : *writes) {
    const SdoRequest request = sdoDownload(37, write);
    const Result<Frame> request_frame = encodeSdoRequest(request);
    ASSERT_TRUE(request_frame.ok());
    EXPECT_EQ(request_frame->id, 0x625u);
    const Frame ack = *encodeSdoResponse(sdoDownloadAck(37, write.index, write.subindex));
    EXPECT_TRUE(decodeSdoResponse(ack, request).ok());
  }
}

TEST(CanEpos2Config, FinalValuesForTheReadBack) {
  const Result<std::vector<SdoWrite>> writes = epos2Configuration(5, exampleConfig());
  ASSERT_TRUE(writes.ok()) << writes.reason();
  const std::vector<SdoWrite> objects = finalObjectValues(*writes);

  // Each object once.
  for (std::size_t i = 0; i < objects.size(); ++i) {
    for (std::size_t j = i + 1; j < objects.size(); ++j) {
      EXPECT_FALSE(objects[i].index == objects[j].index &&
                   objects[i].subindex == objects[j].subindex);
    }
  }
  auto find = [&](std::uint16_t index, std::uint8_t subindex) -> const SdoWrite* {
    for (const SdoWrite& object : objects) {
      if (object.index == index && object.subindex == subindex) return &object;
    }
    return nullptr;
  };
  struct Case {
    std::uint16_t index;
    std::uint8_t subindex;
    std::uint32_t value;
  };
  const std::vector<Case> cases = {
      {0x6060, 0, 0xFF},       {0x1400, 1, 0x205},      {0x1400, 2, 1},
      {0x1600, 0, 1},          {0x1600, 1, 0x20620020}, {0x1401, 1, 0x305},
      {0x1401, 2, 255},        {0x1601, 1, 0x60400010}, {0x1402, 1, 0x80000405},
      {0x1403, 1, 0x80000505}, {0x1800, 1, 0x40000185}, {0x1A00, 0, 3},
      {0x1A00, 2, 0x60640020}, {0x1A00, 3, 0x60780010}, {0x1801, 1, 0xC0000285}, {0x1803, 1, 0xC0000485},
      {0x6065, 0, 2000},       {0x607D, 1, 0xFFFE7960}, {0x1017, 0, 100},
      {0x1016, 1, 0x007F0064}, {0x1005, 0, 0x80},       {0x6007, 0, 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.index);
    const SdoWrite* object = find(c.index, c.subindex);
    ASSERT_NE(object, nullptr);
    EXPECT_EQ(object->value, c.value);
    EXPECT_TRUE(
        readBackMatches(*object, sdoUploadData(5, c.index, c.subindex, object->size, c.value)));
  }
}

TEST(CanEpos2Config, RefusesBadArguments) {
  EXPECT_FALSE(epos2Configuration(0, exampleConfig()).ok());
  EXPECT_FALSE(epos2Configuration(128, exampleConfig()).ok());
  Epos2Config config = exampleConfig();
  config.max_following_error_counts = 0;
  EXPECT_FALSE(epos2Configuration(5, config).ok());
  config = exampleConfig();
  config.continuous_current_limit_mA = 0;
  EXPECT_FALSE(epos2Configuration(5, config).ok());
  config = exampleConfig();
  config.output_current_limit_mA = 999;
  EXPECT_FALSE(epos2Configuration(5, config).ok());
  config = exampleConfig();
  config.min_position_counts = config.max_position_counts;
  const Result<std::vector<SdoWrite>> refused = epos2Configuration(5, config);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().kind, ErrorKind::kInvalidArgument);
  EXPECT_FALSE(refused.reason().empty());
}

TEST(CanEpos2Config, MappingEntryLayout) {
  EXPECT_EQ(pdoMappingEntry(0x2062, 0, 32), 0x20620020u);
  EXPECT_EQ(pdoMappingEntry(0x6041, 0, 16), 0x60410010u);
  EXPECT_EQ(pdoMappingEntry(0x1234, 0x56, 8), 0x12345608u);
}

}  // namespace
}  // namespace cdhm::can
