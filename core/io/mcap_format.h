#pragma once
// What the MCAP writer and reader share (mcap.h): the magic, the opcodes, the CRC and the
// little-endian serialization of the specification's types. Internal to core/io.

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/io/json_reader.h"
#include "core/io/mcap.h"

namespace cdhm::io::mcap::detail {

inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
inline constexpr std::size_t kFooterRecordBytes = 1 + 8 + 8 + 8 + 4;

inline std::uint32_t crc32Of(std::uint32_t crc, std::string_view bytes) {
  // zlib's crc32 is the CRC-32 (ISO-HDLC) the specification names; it takes at most uInt a call.
  while (!bytes.empty()) {
    const std::size_t n = std::min<std::size_t>(bytes.size(), 1u << 30);
    crc = static_cast<std::uint32_t>(
        ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(n)));
    bytes.remove_prefix(n);
  }
  return crc;
}

// ---- Serialization (little-endian, length-prefixed strings, maps and arrays) ----------------

inline void putU8(std::string& s, std::uint8_t v) { s.push_back(static_cast<char>(v)); }
template <typename T>
void putLe(std::string& s, T v) {
  for (std::size_t k = 0; k < sizeof(T); ++k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
}
inline void putString(std::string& s, std::string_view v) {
  putLe<std::uint32_t>(s, static_cast<std::uint32_t>(v.size()));
  s.append(v);
}
inline void putKeyValues(std::string& s, const KeyValues& m) {
  std::string body;
  for (const auto& [k, v] : m) {
    putString(body, k);
    putString(body, v);
  }
  putString(s, body);
}
inline std::string record(Op op, const std::string& content) {
  std::string r;
  r.reserve(9 + content.size());
  putU8(r, op);
  putLe<std::uint64_t>(r, content.size());
  r += content;
  return r;
}
inline std::string schemaRecord(const Schema& s) {
  std::string c;
  putLe<std::uint16_t>(c, s.id);
  putString(c, s.name);
  putString(c, s.encoding);
  putString(c, s.data);
  return record(kSchema, c);
}
inline std::string channelRecord(const Channel& ch) {
  std::string c;
  putLe<std::uint16_t>(c, ch.id);
  putLe<std::uint16_t>(c, ch.schema_id);
  putString(c, ch.topic);
  putString(c, ch.message_encoding);
  putKeyValues(c, ch.metadata);
  return record(kChannel, c);
}

// The reader's cursor over one record's content: every read that would run past its end throws
// io::InputError(path, "byte N", what).
class Cursor {
 public:
  Cursor(std::string_view bytes, const std::string& path, std::uint64_t base, const char* what)
      : m_b(bytes), m_path(path), m_base(base), m_what(what) {}
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(m_path, "byte " + std::to_string(m_base + m_at),
                     std::string(m_what) + ": " + why);
  }
  std::string_view take(std::uint64_t n) {
    if (n > m_b.size() - m_at) fail("a field runs past the end of the record");
    const std::string_view v = m_b.substr(m_at, static_cast<std::size_t>(n));
    m_at += static_cast<std::size_t>(n);
    return v;
  }
  template <typename T>
  T le() {
    const std::string_view v = take(sizeof(T));
    T out = 0;
    for (std::size_t k = 0; k < sizeof(T); ++k)
      out |= static_cast<T>(static_cast<T>(static_cast<unsigned char>(v[k])) << (8 * k));
    return out;
  }
  std::string string() {
    const std::uint32_t n = le<std::uint32_t>();
    return std::string(take(n));
  }
  KeyValues keyValues() {
    Cursor in(take(le<std::uint32_t>()), m_path, m_base + m_at, m_what);
    KeyValues m;
    while (!in.done()) {
      std::string k = in.string();
      m[std::move(k)] = in.string();
    }
    return m;
  }
  std::map<std::uint16_t, std::uint64_t> u16u64Map() {
    Cursor in(take(le<std::uint32_t>()), m_path, m_base + m_at, m_what);
    std::map<std::uint16_t, std::uint64_t> m;
    while (!in.done()) {
      const auto k = in.le<std::uint16_t>();
      m[k] = in.le<std::uint64_t>();
    }
    return m;
  }
  std::string_view rest() { return take(m_b.size() - m_at); }
  bool done() const { return m_at == m_b.size(); }
  std::uint64_t offset() const { return m_base + m_at; }

 private:
  std::string_view m_b;
  const std::string& m_path;
  std::uint64_t m_base;
  std::size_t m_at = 0;
  const char* m_what;
};

}  // namespace cdhm::io::mcap::detail
