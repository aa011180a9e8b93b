// Tests of core/can/candump: the can-utils log line, formatted and parsed.

#include "core/can/candump.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace cdhm::can {
namespace {

TEST(CanCandump, ProtocolExample) {
  const std::string line = "(1436509052.249713) can0 185#2700A0860100";
  const Result<CandumpRecord> record = parseCandumpLine(line);
  ASSERT_TRUE(record.ok()) << record.reason();
  EXPECT_EQ(record->seconds, 1436509052u);
  EXPECT_EQ(record->microseconds, 249713u);
  EXPECT_EQ(record->interface_name, "can0");
  EXPECT_EQ(record->frame, makeFrame(0x185, {0x27, 0x00, 0xA0, 0x86, 0x01, 0x00}));
  EXPECT_EQ(formatCandumpLine(*record), line);
  EXPECT_EQ(checkCandumpFormat(line), std::nullopt);
}

TEST(CanCandump, FormatsFixedWidthFields) {
  EXPECT_EQ(formatCandumpLine({1436509052, 249713, "can1", makeFrame(0x080, {})}),
            "(1436509052.249713) can1 080#");
  EXPECT_EQ(formatCandumpLine({5, 7, "vcan0", makeFrame(0x000, {0x01, 0x05})}),
            "(0000000005.000007) vcan0 000#0105");
  EXPECT_EQ(formatCandumpLine({9999999999, 999999, "can0", makeFrame(0x7FF, {0xab, 0x0c})}),
            "(9999999999.999999) can0 7FF#AB0C");
  // The longest line: a 15-character interface and 8 bytes.
  const std::string longest =
      formatCandumpLine({1, 2, "abcdefghijklmno", makeFrame(0x123, {1, 2, 3, 4, 5, 6, 7, 8})});
  EXPECT_EQ(longest.size(), kMaxCandumpLineLength);
  EXPECT_EQ(checkCandumpFormat(longest), std::nullopt);
}

TEST(CanCandump, FormatRefusesWhatTheFormatCannotHold) {
  const Frame frame = makeFrame(0x185, {1});
  Frame long_id = frame;
  long_id.id = 0x800;
  Frame long_dlc = frame;
  long_dlc.dlc = 9;
  const std::vector<CandumpRecord> records = {
      {kCandumpSecondsLimit, 0, "can0", frame},
      {0, kCandumpMicrosecondsLimit, "can0", frame},
      {0, 0, "", frame},
      {0, 0, "can 0", frame},
      {0, 0, "abcdefghijklmnop", frame},  // 16 characters
      {0, 0, "can0", long_id},
      {0, 0, "can0", long_dlc},
  };
  for (const CandumpRecord& record : records) EXPECT_EQ(formatCandumpLine(record), "");

  // A short buffer gets nothing, and nothing is written past it.
  std::array<char, 64> buffer;
  buffer.fill('~');
  const std::string line = "(0000000000.000000) can0 185#01";
  EXPECT_EQ(formatCandumpLine(std::span<char>(buffer.data(), line.size() - 1), 0, 0, "can0", frame),
            0u);
  EXPECT_EQ(formatCandumpLine(std::span<char>(buffer.data(), line.size()), 0, 0, "can0", frame),
            line.size());
  EXPECT_EQ(std::string(buffer.data(), line.size()), line);
  EXPECT_EQ(buffer[line.size()], '~');
}

TEST(CanCandump, ParseToleratesCaseAndLineEndsButStrictCheckDoesNot) {
  for (const char* line :
       {"(1436509052.249713) can0 185#2700a0860100", "(1436509052.249713) can0 185#2700A0860100\n",
        "(1436509052.249713) can0 185#2700A0860100\r\n",
        "(1436509052.249713) can0 1a5#2700A0860100"}) {
    SCOPED_TRACE(line);
    const Result<CandumpRecord> record = parseCandumpLine(line);
    ASSERT_TRUE(record.ok()) << record.reason();
    EXPECT_EQ(record->frame.dlc, 6);
    EXPECT_NE(checkCandumpFormat(line), std::nullopt);
  }
  EXPECT_EQ(checkCandumpFormat("(1436509052.249713) can0 185#2700a0860100"),
            "column 34: expected 'A', found 'a'");
  EXPECT_EQ(checkCandumpFormat("(1436509052.249713) can0 185#27\n"),
            "column 32: unexpected trailing characters");
}

TEST(CanCandump, RefusesMalformedLines) {
  struct Case {
    const char* line;
    ErrorKind kind;
  };
  constexpr ErrorKind kBad = ErrorKind::kMalformed, kNo = ErrorKind::kUnsupported;
  const std::vector<Case> cases = {
      {"", kBad},
      {"\n", kBad},
      {"1436509052.249713) can0 185#27", kBad},
      {"(143650905.249713) can0 185#27", kBad},    // 9-digit seconds
      {"(14365090521.249713) can0 185#27", kBad},  // 11-digit seconds
      {"(1436509052.24971) can0 185#27", kBad},    // 5-digit microseconds
      {"(1436509052.2497130) can0 185#27", kBad},  // 7-digit microseconds
      {"(1436509052,249713) can0 185#27", kBad},
      {"(1436509052.249713)can0 185#27", kBad},
      {"(1436509052.249713) can0185#27", kBad},
      {"(1436509052.249713)  can0 185#27", kBad},  // empty interface
      {"(1436509052.249713) can#0 185#27", kBad},
      {"(1436509052.249713) abcdefghijklmnop 185#27", kBad},
      {"(1436509052.249713) can0 185", kBad},
      {"(1436509052.249713) can0 185 27", kBad},
      {"(1436509052.249713) can0 18#27", kBad},
      {"(1436509052.249713) can0 0185#27", kBad},
      {"(1436509052.249713) can0 G85#27", kBad},
      {"(1436509052.249713) can0 185#2", kBad},
      {"(1436509052.249713) can0 185#270", kBad},
      {"(1436509052.249713) can0 185#2700A0860100AABBCC", kBad},  // 9 bytes
      {"(1436509052.249713) can0 185#27.00", kBad},
      {"(1436509052.249713) can0 185#27 00", kBad},
      {"(1436509052.249713) can0 185#2700 T", kBad},  // a direction suffix
      {"(1436509052.249713) can0 185#2700\n\n", kBad},
      {"(1436509052.249713) can0 800#", ErrorKind::kInvalidFrame},
      {"(1436509052.249713) can0 00000185#27", kNo},   // extended id
      {"(1436509052.249713) can0 185#R", kNo},         // remote frame
      {"(1436509052.249713) can0 185##0112233", kNo},  // CAN FD
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.line);
    const Result<CandumpRecord> record = parseCandumpLine(c.line);
    ASSERT_FALSE(record.ok());
    EXPECT_EQ(record.error().kind, c.kind) << record.reason();
    EXPECT_FALSE(record.reason().empty());
    EXPECT_NE(checkCandumpFormat(c.line), std::nullopt);
  }
}

TEST(CanCandump, RandomRoundTrips) {
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<std::uint64_t> seconds(0, kCandumpSecondsLimit - 1);
  std::uniform_int_distribution<std::uint32_t> micros(0, kCandumpMicrosecondsLimit - 1);
  std::uniform_int_distribution<int> id(0, kMaxStandardId), dlc(0, 8), byte(0, 255), name(0, 2);
  const std::array<const char*, 3> names = {"can0", "can3", "vcan_test-1.a"};
  for (int i = 0; i < 3000; ++i) {
    CandumpRecord record;
    record.seconds = seconds(rng);
    record.microseconds = micros(rng);
    record.interface_name = names[static_cast<std::size_t>(name(rng))];
    record.frame.id = static_cast<std::uint32_t>(id(rng));
    record.frame.dlc = static_cast<std::uint8_t>(dlc(rng));
    for (std::uint8_t b = 0; b < record.frame.dlc; ++b) {
      record.frame.data[b] = static_cast<std::uint8_t>(byte(rng));
    }
    const std::string line = formatCandumpLine(record);
    ASSERT_FALSE(line.empty());
    ASSERT_EQ(checkCandumpFormat(line), std::nullopt) << line;
    const Result<CandumpRecord> parsed = parseCandumpLine(line);
    ASSERT_TRUE(parsed.ok()) << parsed.reason();
    EXPECT_EQ(*parsed, record) << line;
  }
}

}  // namespace
}  // namespace cdhm::can
