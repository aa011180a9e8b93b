#include "core/can/candump.h"

#include <array>

namespace cdhm::can {

namespace {

constexpr char kHexDigits[] = "0123456789ABCDEF";

constexpr bool isDecimal(char c) { return c >= '0' && c <= '9'; }

// The value of a hex digit (either case), or −1.
constexpr int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

constexpr bool isInterfaceCharacter(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || isDecimal(c) || c == '_' || c == '.' ||
         c == '-';
}

// Writes `value` as exactly `width` decimal digits (zero-padded) ending at out[width − 1].
void writeDecimal(char* out, std::size_t width, std::uint64_t value) {
  for (std::size_t i = width; i > 0; --i) {
    out[i - 1] = static_cast<char>('0' + value % 10);
    value /= 10;
  }
}

// Reads exactly `width` decimal digits at line[pos]; nullopt if any is not a digit.
std::optional<std::uint64_t> readDecimal(std::string_view line, std::size_t pos,
                                         std::size_t width) {
  if (line.size() < pos + width) return std::nullopt;
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < width; ++i) {
    const char c = line[pos + i];
    if (!isDecimal(c)) return std::nullopt;
    value = value * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return value;
}

DecodeError malformed(std::string_view reason) {
  return DecodeError{ErrorKind::kMalformed, reason};
}

}  // namespace

bool isValidInterfaceName(std::string_view name) {
  if (name.empty() || name.size() > kMaxInterfaceNameLength) return false;
  for (char c : name) {
    if (!isInterfaceCharacter(c)) return false;
  }
  return true;
}

std::size_t formatCandumpLine(std::span<char> out, std::uint64_t seconds,
                              std::uint32_t microseconds, std::string_view interface_name,
                              const Frame& frame) {
  // Refuse what the fixed-width format cannot hold.
  if (seconds >= kCandumpSecondsLimit || microseconds >= kCandumpMicrosecondsLimit) return 0;
  if (!isValidInterfaceName(interface_name) || checkFrame(frame)) return 0;
  const std::size_t length =
      1 + 10 + 1 + 6 + 2 + interface_name.size() + 1 + 3 + 1 + 2u * frame.dlc;
  if (out.size() < length) return 0;

  // "(" seconds "." microseconds ") " interface " " id "#" data
  char* p = out.data();
  *p++ = '(';
  writeDecimal(p, 10, seconds);
  p += 10;
  *p++ = '.';
  writeDecimal(p, 6, microseconds);
  p += 6;
  *p++ = ')';
  *p++ = ' ';
  for (char c : interface_name) *p++ = c;
  *p++ = ' ';
  *p++ = kHexDigits[(frame.id >> 8) & 0xF];
  *p++ = kHexDigits[(frame.id >> 4) & 0xF];
  *p++ = kHexDigits[frame.id & 0xF];
  *p++ = '#';
  for (std::uint8_t i = 0; i < frame.dlc; ++i) {
    *p++ = kHexDigits[frame.data[i] >> 4];
    *p++ = kHexDigits[frame.data[i] & 0xF];
  }
  return length;
}

std::string formatCandumpLine(const CandumpRecord& record) {
  std::array<char, kMaxCandumpLineLength> buffer{};
  const std::size_t length = formatCandumpLine(buffer, record.seconds, record.microseconds,
                                               record.interface_name, record.frame);
  return std::string(buffer.data(), length);
}

Result<CandumpRecord> parseCandumpLine(std::string_view line) {
  // One line ending is tolerated.
  if (line.ends_with("\r\n")) {
    line.remove_suffix(2);
  } else if (line.ends_with('\n')) {
    line.remove_suffix(1);
  }

  // "(" 10 digits "." 6 digits ") "
  CandumpRecord record;
  if (line.empty() || line[0] != '(') return malformed("line must start with '(' and a timestamp");
  const std::optional<std::uint64_t> seconds = readDecimal(line, 1, 10);
  if (!seconds) return malformed("timestamp seconds must be exactly 10 digits");
  if (line.size() < 12 || line[11] != '.') {
    return malformed("timestamp must be 10 digits '.' 6 digits");
  }
  const std::optional<std::uint64_t> microseconds = readDecimal(line, 12, 6);
  if (!microseconds) return malformed("timestamp microseconds must be exactly 6 digits");
  if (line.size() < 20 || line[18] != ')' || line[19] != ' ') {
    return malformed("timestamp must be followed by ') ' (microseconds are exactly 6 digits)");
  }
  record.seconds = *seconds;
  record.microseconds = static_cast<std::uint32_t>(*microseconds);

  // The interface name, up to the next space.
  std::size_t pos = 20;
  const std::size_t interface_end = line.find(' ', pos);
  if (interface_end == std::string_view::npos) {
    return malformed("missing ' ' between the interface name and the frame");
  }
  const std::string_view interface_name = line.substr(pos, interface_end - pos);
  if (!isValidInterfaceName(interface_name)) {
    return malformed("interface name must be 1..15 characters of [A-Za-z0-9_.-]");
  }
  record.interface_name = std::string(interface_name);
  pos = interface_end + 1;

  // The identifier: exactly 3 hex digits, then '#'.
  const std::size_t hash = line.find('#', pos);
  if (hash == std::string_view::npos) return malformed("missing '#' between identifier and data");
  const std::string_view id_text = line.substr(pos, hash - pos);
  if (id_text.size() == 8) {
    return DecodeError{ErrorKind::kUnsupported, "extended (29-bit) identifiers are not supported"};
  }
  if (id_text.size() != 3) return malformed("identifier must be exactly 3 hex digits");
  std::uint32_t id = 0;
  for (char c : id_text) {
    const int digit = hexValue(c);
    if (digit < 0) return malformed("identifier must be hex digits");
    id = id * 16 + static_cast<std::uint32_t>(digit);
  }
  if (id > kMaxStandardId) return DecodeError{ErrorKind::kInvalidFrame, "identifier above 0x7FF"};
  record.frame.id = id;
  pos = hash + 1;

  // The data: hex pairs to the end of the line.
  const std::string_view data = line.substr(pos);
  if (!data.empty() && data[0] == '#') {
    return DecodeError{ErrorKind::kUnsupported, "CAN FD frames ('##') are not supported"};
  }
  if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    return DecodeError{ErrorKind::kUnsupported, "remote frames are not supported"};
  }
  std::size_t digits = 0;
  while (digits < data.size() && hexValue(data[digits]) >= 0) ++digits;
  if (digits < data.size()) {
    return malformed(data[digits] == ' ' || data[digits] == '\t'
                         ? "unexpected text after the data (no suffixes allowed)"
                         : "data must be hex digit pairs");
  }
  if (digits % 2 != 0) return malformed("data must be an even number of hex digits");
  if (digits > 2u * kMaxDataLength) return malformed("data longer than 8 bytes");
  record.frame.dlc = static_cast<std::uint8_t>(digits / 2);
  for (std::size_t i = 0; i < record.frame.dlc; ++i) {
    record.frame.data[i] =
        static_cast<std::uint8_t>(hexValue(data[2 * i]) * 16 + hexValue(data[2 * i + 1]));
  }
  return record;
}

std::optional<std::string> checkCandumpFormat(std::string_view line) {
  const Result<CandumpRecord> parsed = parseCandumpLine(line);
  if (!parsed.ok()) return std::string(parsed.reason());
  const std::string canonical = formatCandumpLine(*parsed);
  if (canonical == line) return std::nullopt;

  // Name the first column that differs (1-based).
  std::size_t column = 0;
  while (column < line.size() && column < canonical.size() && line[column] == canonical[column]) {
    ++column;
  }
  std::string reason = "column " + std::to_string(column + 1) + ": ";
  if (column >= canonical.size()) {
    reason += "unexpected trailing characters";
  } else if (column >= line.size()) {
    reason += "line ends early";
  } else {
    reason += "expected '";
    reason += canonical[column];
    reason += "', found '";
    reason += line[column] == '\n' ? std::string("\\n") : std::string(1, line[column]);
    reason += "'";
  }
  return reason;
}

}  // namespace cdhm::can
