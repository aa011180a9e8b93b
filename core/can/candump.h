#pragma once
// can-utils log lines, exactly as `candump -l` writes them and canplayer (2020.11) replays them:
//   (1436509052.249713) can0 185#2700A0860100
// 10-digit seconds, 6-digit microseconds, the interface name, 3 uppercase hex digits of the
// 11-bit id, '#', the data as uppercase hex pairs (none for an empty frame: `080#`), no suffixes.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/can/frame.h"
#include "core/can/result.h"

namespace cdhm::can {

/// Longest interface name (Linux IFNAMSIZ − 1).
inline constexpr std::size_t kMaxInterfaceNameLength = 15;
/// Longest line formatCandumpLine() writes (15-character interface, 8 data bytes), no newline.
inline constexpr std::size_t kMaxCandumpLineLength = 56;
/// Timestamps must fit the fixed-width fields: seconds < 10^10, microseconds < 10^6.
inline constexpr std::uint64_t kCandumpSecondsLimit = 10'000'000'000ull;
inline constexpr std::uint32_t kCandumpMicrosecondsLimit = 1'000'000u;

/// One log line: when, on which interface, which frame.
struct CandumpRecord {
  std::uint64_t seconds = 0;       ///< Unix time, whole seconds, < 10^10
  std::uint32_t microseconds = 0;  ///< 0..999999
  std::string interface_name;      ///< e.g. "can0": 1..15 characters of [A-Za-z0-9_.-]
  Frame frame;

  bool operator==(const CandumpRecord&) const = default;
};

/// True when `name` can appear in a log line: 1..15 characters of [A-Za-z0-9_.-].
bool isValidInterfaceName(std::string_view name);

/// Writes the line (no newline) into `out` and returns its length, or 0 when `out` is shorter
/// than the line or an argument cannot be written in the fixed format (seconds >= 10^10,
/// microseconds >= 10^6, invalid interface name, id > 0x7FF, dlc > 8). Never writes past `out`.
/// @note real-time safe: no allocation, no blocking.
std::size_t formatCandumpLine(std::span<char> out, std::uint64_t seconds,
                              std::uint32_t microseconds, std::string_view interface_name,
                              const Frame& frame);

/// The line for `record` (no newline); empty when the record cannot be written (see above).
std::string formatCandumpLine(const CandumpRecord& record);

/// Parses one line in the format above. Also accepted: lowercase hex digits and one trailing
/// "\n" or "\r\n" (what canplayer accepts too). Refused with a reason: anything else, including
/// extended ids, remote frames, CAN FD frames, odd hex digit counts and trailing text.
Result<CandumpRecord> parseCandumpLine(std::string_view line);

/// Empty when `line` is exactly the canonical form (parses, and formatting the result gives the
/// same characters); otherwise why not, e.g. "column 24: expected 'A', found 'a'". For tests.
std::optional<std::string> checkCandumpFormat(std::string_view line);

}  // namespace cdhm::can
