// Tests of core/can/drive_pdo and core/can/sensor_pdo: the per-SYNC process data.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/can/drive_pdo.h"
#include "core/can/sensor_pdo.h"
#include "tests/core/can/can_test_support.h"

namespace cdhm::can {
namespace {

using test::frameFromText;
using test::frameText;

TEST(CanDrivePdo, PositionSetpointFrames) {
  struct Case {
    const char* text;
    std::uint8_t node;
    std::int32_t counts;
  };
  const std::vector<Case> cases = {
      {"205#A0860100", 5, 100000},
      {"201#FFFFFFFF", 1, -1},
      {"225#00000080", 37, std::numeric_limits<std::int32_t>::min()},
      {"27F#FFFFFF7F", 127, std::numeric_limits<std::int32_t>::max()},
      {"20A#6079FEFF", 10, -100000},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    EXPECT_EQ(frameText(encodePositionSetpoint(c.node, c.counts)), c.text);
    const Result<PositionSetpoint> setpoint = decodePositionSetpoint(frameFromText(c.text));
    ASSERT_TRUE(setpoint.ok()) << setpoint.reason();
    EXPECT_EQ(*setpoint, (PositionSetpoint{c.node, c.counts}));
  }
}

TEST(CanDrivePdo, FeedbackOfProtocolExample) {
  // protocol.md's log line: drive 5, statusword 0x0027 (operation enabled), position 100000.
  const Result<DriveFeedback> feedback = decodeDriveFeedback(frameFromText("185#2700A0860100"));
  ASSERT_TRUE(feedback.ok()) << feedback.reason();
  EXPECT_EQ(*feedback, (DriveFeedback{5, 0x0027, 100000}));
  EXPECT_EQ(frameText(encodeDriveFeedback(5, 0x0027, 100000)), "185#2700A0860100");
  EXPECT_EQ(frameText(encodeDriveFeedback(0x25, 0x0437, -2)), "1A5#3704FEFFFFFF");
  // As the console maps it: the current actual (0x6078, I16 mA) after them.
  const Result<DriveFeedback> with = decodeDriveFeedback(frameFromText("185#2700A08601005A00"));
  ASSERT_TRUE(with.ok()) << with.reason();
  EXPECT_EQ(*with, (DriveFeedback{5, 0x0027, 100000, 90, true}));
  EXPECT_EQ(frameText(encodeDriveFeedbackWithCurrent(5, 0x0027, 100000, 90)), "185#2700A08601005A00");
  EXPECT_EQ(frameText(encodeDriveFeedbackWithCurrent(5, 0x0027, 100000, -3)), "185#2700A0860100FDFF");
}

TEST(CanDrivePdo, ControlwordFrames) {
  EXPECT_EQ(frameText(encodeControlword(5, 0x000F)), "305#0F00");
  EXPECT_EQ(frameText(encodeControlword(37, 0x0080)), "325#8000");
  const Result<ControlwordCommand> command = decodeControlword(frameFromText("305#0600"));
  ASSERT_TRUE(command.ok()) << command.reason();
  EXPECT_EQ(*command, (ControlwordCommand{5, 0x0006}));
}

TEST(CanDrivePdo, RefusesMalformedFrames) {
  struct Case {
    const char* text;
    ErrorKind setpoint, feedback, controlword;
  };
  constexpr ErrorKind kLen = ErrorKind::kWrongLength, kCob = ErrorKind::kWrongCobId;
  const std::vector<Case> cases = {
      {"205#A08601", kLen, kCob, kCob},          // 3 bytes
      {"205#A086010000", kLen, kCob, kCob},      // 5 bytes
      {"200#A0860100", kCob, kCob, kCob},        // node 0
      {"185#2700A08601", kCob, kLen, kCob},      // 5 bytes
      {"185#2700A086010000", kCob, kLen, kCob},  // 7 bytes (6 and 8 are a drive's)
      {"185#", kCob, kLen, kCob},
      {"305#0F", kCob, kCob, kLen},
      {"305#0F0000", kCob, kCob, kLen},
      {"385#0F00", kCob, kCob, kCob},  // TPDO3
      {"7FF#", kCob, kCob, kCob},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Frame frame = frameFromText(c.text);
    const Result<PositionSetpoint> setpoint = decodePositionSetpoint(frame);
    const Result<DriveFeedback> feedback = decodeDriveFeedback(frame);
    const Result<ControlwordCommand> controlword = decodeControlword(frame);
    ASSERT_FALSE(setpoint.ok());
    ASSERT_FALSE(feedback.ok());
    ASSERT_FALSE(controlword.ok());
    EXPECT_EQ(setpoint.error().kind, c.setpoint) << setpoint.reason();
    EXPECT_EQ(feedback.error().kind, c.feedback) << feedback.reason();
    EXPECT_EQ(controlword.error().kind, c.controlword) << controlword.reason();
  }
  Frame invalid = encodeDriveFeedback(5, 0, 0);
  invalid.id = 0x985;
  EXPECT_EQ(decodeDriveFeedback(invalid).error().kind, ErrorKind::kInvalidFrame);
}

TEST(CanDrivePdo, RandomRoundTrips) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> node(1, 127);
  std::uniform_int_distribution<std::int32_t> counts(std::numeric_limits<std::int32_t>::min(),
                                                     std::numeric_limits<std::int32_t>::max());
  std::uniform_int_distribution<int> word(0, 0xFFFF);
  for (int i = 0; i < 2000; ++i) {
    const auto n = static_cast<std::uint8_t>(node(rng));
    const std::int32_t position = counts(rng);
    const auto status = static_cast<std::uint16_t>(word(rng));
    EXPECT_EQ(*decodePositionSetpoint(encodePositionSetpoint(n, position)),
              (PositionSetpoint{n, position}));
    EXPECT_EQ(*decodeDriveFeedback(encodeDriveFeedback(n, status, position)),
              (DriveFeedback{n, status, position}));
    const auto current = static_cast<std::int16_t>(word(rng));
    EXPECT_EQ(*decodeDriveFeedback(encodeDriveFeedbackWithCurrent(n, status, position, current)),
              (DriveFeedback{n, status, position, current, true}));
    EXPECT_EQ(*decodeControlword(encodeControlword(n, status)), (ControlwordCommand{n, status}));
  }
}

TEST(CanSensorPdo, FourCountsPerBoard) {
  const Result<SensorCounts> sensor = decodeSensorCounts(frameFromText("1C1#FF0F000800040000"));
  ASSERT_TRUE(sensor.ok()) << sensor.reason();
  EXPECT_EQ(sensor->node, 0x41);
  EXPECT_EQ(sensor->counts, (std::array<std::uint16_t, 4>{4095, 2048, 1024, 0}));
  EXPECT_EQ(frameText(encodeSensorCounts(0x46, {1, 2, 3, 4095})), "1C6#010002000300FF0F");
}

TEST(CanSensorPdo, RefusesCountsAbove12Bits) {
  struct Case {
    const char* text;
    const char* channel;
  };
  const std::vector<Case> cases = {
      {"1C1#0010000000000000", "channel 1"},
      {"1C1#000000100000FFFF", "channel 2"},
      {"1C1#00000000FFFF0000", "channel 3"},
      {"1C1#000000000000FFFF", "channel 4"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Result<SensorCounts> sensor = decodeSensorCounts(frameFromText(c.text));
    ASSERT_FALSE(sensor.ok());
    EXPECT_EQ(sensor.error().kind, ErrorKind::kOutOfRange);
    EXPECT_NE(std::string(sensor.reason()).find(c.channel), std::string::npos) << sensor.reason();
  }
  // The encoder writes what it is given, so a simulator can produce the faulty frame.
  EXPECT_FALSE(decodeSensorCounts(encodeSensorCounts(0x41, {0, 0, 4096, 0})).ok());
}

TEST(CanSensorPdo, RefusesWrongLengthAndCobId) {
  EXPECT_EQ(decodeSensorCounts(frameFromText("1C1#2700A0860100")).error().kind,
            ErrorKind::kWrongLength);  // a drive's 6 bytes
  EXPECT_EQ(decodeSensorCounts(frameFromText("1C1#")).error().kind, ErrorKind::kWrongLength);
  EXPECT_EQ(decodeSensorCounts(frameFromText("2C1#FF0F000800040000")).error().kind,
            ErrorKind::kWrongCobId);
  EXPECT_EQ(decodeSensorCounts(frameFromText("180#FF0F000800040000")).error().kind,
            ErrorKind::kWrongCobId);
}

TEST(CanSensorPdo, RandomRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> node(1, 127);
  std::uniform_int_distribution<int> count(0, kMaxAdcCount);
  for (int i = 0; i < 2000; ++i) {
    SensorCounts expected;
    expected.node = static_cast<std::uint8_t>(node(rng));
    for (std::uint16_t& c : expected.counts) c = static_cast<std::uint16_t>(count(rng));
    const Result<SensorCounts> decoded =
        decodeSensorCounts(encodeSensorCounts(expected.node, expected.counts));
    ASSERT_TRUE(decoded.ok()) << decoded.reason();
    EXPECT_EQ(*decoded, expected);
  }
}

}  // namespace
}  // namespace cdhm::can
