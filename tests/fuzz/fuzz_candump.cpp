// The candump log line parser (core/can/candump.h) on untrusted text, and the fixed-buffer
// formatter on every buffer size.
//
// Input: one line (any bytes). Properties: nothing crashes or reads out of bounds; a refusal has a
// reason; an accepted line formats to the canonical form, which checkCandumpFormat accepts and
// which parses back to the same record; the span formatter never writes past its buffer and either
// writes the whole line or nothing.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "core/can/candump.h"
#include "tests/fuzz/fuzz_check.h"

using namespace cdhm::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  (void)isValidInterfaceName(line);
  const Result<CandumpRecord> record = parseCandumpLine(line);
  if (!record.ok()) {
    FUZZ_CHECK(!record.reason().empty(), "refused without a reason");
    return 0;
  }
  FUZZ_CHECK(isValidInterfaceName(record->interface_name), "accepted an invalid interface name");
  FUZZ_CHECK(record->frame.id <= kMaxStandardId && record->frame.dlc <= kMaxDataLength,
             "accepted an invalid frame");
  const std::string canonical = formatCandumpLine(*record);
  FUZZ_CHECK(!canonical.empty(), "an accepted record cannot be written");
  FUZZ_CHECK(canonical.size() <= kMaxCandumpLineLength, "line of %zu characters",
             canonical.size());
  const std::optional<std::string> problem = checkCandumpFormat(canonical);
  FUZZ_CHECK(!problem, "the canonical line is not canonical: %s", problem->c_str());
  const Result<CandumpRecord> again = parseCandumpLine(canonical);
  FUZZ_CHECK(again.ok() && *again == *record, "the canonical line does not parse back");

  // The real-time formatter into buffers of every length around the line's: all or nothing, and
  // never a byte past the end (the guard bytes stay as they were).
  for (std::size_t length = 0; length <= canonical.size() + 1; ++length) {
    std::array<char, kMaxCandumpLineLength + 8> buffer;
    buffer.fill('\x7F');
    const std::size_t written =
        formatCandumpLine(std::span<char>(buffer.data(), length), record->seconds,
                          record->microseconds, record->interface_name, record->frame);
    if (length < canonical.size()) {
      FUZZ_CHECK(written == 0, "wrote %zu characters into %zu", written, length);
    } else {
      FUZZ_CHECK(written == canonical.size() &&
                     std::memcmp(buffer.data(), canonical.data(), written) == 0,
                 "the span formatter and the string formatter differ");
    }
    for (std::size_t i = length; i < buffer.size(); ++i)
      FUZZ_CHECK(buffer[i] == '\x7F', "wrote past a buffer of %zu at %zu", length, i);
  }
  return 0;
}
