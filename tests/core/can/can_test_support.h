#pragma once
// Test helpers: frames written in candump syntax (`185#2700A0860100`), as protocol.md writes them.

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "core/can/candump.h"
#include "core/can/frame.h"

namespace cdhm::can::test {

/// The frame written as `ID#DATA` (3 hex digits, '#', hex pairs). Fails the test on bad syntax.
inline Frame frameFromText(std::string_view text) {
  const std::string line = "(0000000000.000000) can0 " + std::string(text);
  const Result<CandumpRecord> parsed = parseCandumpLine(line);
  EXPECT_TRUE(parsed.ok()) << "bad frame text '" << text << "': " << parsed.reason();
  return parsed.ok() ? parsed->frame : Frame{};
}

/// The frame as `ID#DATA`, uppercase.
inline std::string frameText(const Frame& frame) {
  const std::string line = formatCandumpLine(CandumpRecord{0, 0, "can0", frame});
  return line.size() > 25 ? line.substr(25) : "<unformattable frame>";
}

}  // namespace cdhm::can::test
