#include <zstd.h>

#include <cstring>
#include <fstream>
#include <set>

#include "core/io/json_reader.h"
#include "core/io/mcap.h"
#include "core/io/mcap_format.h"

namespace cdhm::io::mcap {
using namespace detail;
namespace {

struct RawRecord {
  std::uint8_t op = 0;
  std::uint64_t offset = 0;  // of the opcode, in the file (or in the chunk's records)
  std::uint64_t length = 0;  // of the whole record
  std::string_view content;
};

const char* opName(std::uint8_t op) {
  switch (op) {
    case kHeader:
      return "header";
    case kFooter:
      return "footer";
    case kSchema:
      return "schema";
    case kChannel:
      return "channel";
    case kMessage:
      return "message";
    case kChunk:
      return "chunk";
    case kMessageIndex:
      return "message index";
    case kChunkIndex:
      return "chunk index";
    case kAttachment:
      return "attachment";
    case kAttachmentIndex:
      return "attachment index";
    case kStatistics:
      return "statistics";
    case kMetadata:
      return "metadata";
    case kMetadataIndex:
      return "metadata index";
    case kSummaryOffset:
      return "summary offset";
    case kDataEnd:
      return "data end";
    default:
      return "record";
  }
}

// The reader's state while it walks the file.
class Parser {
 public:
  Parser(std::string_view bytes, const std::string& path) : m_b(bytes), m_path(path) {
    m_f.path = path;
  }
  File run();

 private:
  [[noreturn]] void fail(std::uint64_t at, const std::string& why) const {
    throw InputError(m_path, "byte " + std::to_string(at), why);
  }
  // The record at `at` within `bytes` (whose first byte is `base` in the file); false when it runs
  // past the end (`cut_ok`: the file was cut there) — a fault otherwise.
  bool next(std::string_view bytes, std::uint64_t base, std::uint64_t& at, RawRecord& r,
            bool cut_ok, const char* where);
  void schema(const RawRecord& r);
  void channel(const RawRecord& r);
  void message(const RawRecord& r, std::uint64_t in_chunk_offset);
  void chunk(const RawRecord& r);
  void messageIndex(const RawRecord& r);
  void attachment(const RawRecord& r);
  void metadata(const RawRecord& r);
  void summary(std::uint64_t from, std::uint64_t to, std::uint64_t summary_start,
               std::uint64_t offsets_start);
  void chunkIndex(const RawRecord& r, Cursor& in, std::size_t index);
  void statistics(const RawRecord& r, Cursor& in);
  struct Placed {
    std::uint64_t offset, length;
  };
  void placed(const RawRecord& r, Cursor& in, const std::vector<Placed>& seen, std::size_t index,
              const char* what);
  void footer(std::uint64_t summary_from);

  std::string_view m_b;
  const std::string& m_path;
  File m_f;
  // The chunk read last: where it is and its messages by offset within its records.
  struct ChunkSeen {
    std::uint64_t offset, length, compressed, uncompressed, start, end;
    std::string compression;
    std::map<std::uint64_t, std::pair<std::uint16_t, std::uint64_t>>
        messages;                                    // offset → channel, time
    std::map<std::uint16_t, std::uint64_t> indexes;  // channel → message index record offset
    std::uint64_t index_bytes = 0;
  };
  std::vector<ChunkSeen> m_chunks;
  bool m_after_chunk = false;  // message index records may follow only a chunk (or one another)
  std::vector<Placed> m_attachment_at, m_metadata_at;
};

bool Parser::next(std::string_view bytes, std::uint64_t base, std::uint64_t& at, RawRecord& r,
                  bool cut_ok, const char* where) {
  const std::uint64_t left = bytes.size() - at;
  if (left < 9) {
    if (cut_ok) return false;
    fail(base + at, std::string("a record's opcode and length run past the end of the ") + where);
  }
  r.op = static_cast<std::uint8_t>(bytes[static_cast<std::size_t>(at)]);
  Cursor len(bytes.substr(static_cast<std::size_t>(at + 1), 8), m_path, base + at + 1,
             opName(r.op));
  const std::uint64_t n = len.le<std::uint64_t>();
  if (n > left - 9) {
    if (cut_ok) return false;
    fail(base + at, std::string(opName(r.op)) + " record of " + std::to_string(n) +
                        " bytes runs past the end of the " + where);
  }
  r.offset = base + at;
  r.length = 9 + n;
  r.content = bytes.substr(static_cast<std::size_t>(at + 9), static_cast<std::size_t>(n));
  at += 9 + n;
  return true;
}

void Parser::schema(const RawRecord& r) {
  Cursor in(r.content, m_path, r.offset + 9, "schema");
  Schema s;
  s.id = in.le<std::uint16_t>();
  s.name = in.string();
  s.encoding = in.string();
  s.data = in.string();
  if (s.id == 0) return;  // invalid by the specification: ignored
  const auto it = m_f.schemas.find(s.id);
  if (it != m_f.schemas.end()) {
    if (it->second.name != s.name || it->second.encoding != s.encoding || it->second.data != s.data)
      fail(r.offset,
           "schema " + std::to_string(s.id) + " differs from an earlier schema of that id");
    return;
  }
  m_f.schemas[s.id] = std::move(s);
}

void Parser::channel(const RawRecord& r) {
  Cursor in(r.content, m_path, r.offset + 9, "channel");
  Channel c;
  c.id = in.le<std::uint16_t>();
  c.schema_id = in.le<std::uint16_t>();
  c.topic = in.string();
  c.message_encoding = in.string();
  c.metadata = in.keyValues();
  if (c.schema_id != 0 && !m_f.schemas.count(c.schema_id))
    fail(r.offset, "channel " + std::to_string(c.id) + " (" + c.topic + ") names schema " +
                       std::to_string(c.schema_id) + ", which no record before it defines");
  const auto it = m_f.channels.find(c.id);
  if (it != m_f.channels.end()) {
    if (it->second.topic != c.topic || it->second.schema_id != c.schema_id ||
        it->second.message_encoding != c.message_encoding || it->second.metadata != c.metadata)
      fail(r.offset,
           "channel " + std::to_string(c.id) + " differs from an earlier channel of that id");
    return;
  }
  m_f.channels[c.id] = std::move(c);
}

void Parser::message(const RawRecord& r, std::uint64_t in_chunk_offset) {
  Cursor in(r.content, m_path, r.offset + 9, "message");
  Message m;
  m.channel_id = in.le<std::uint16_t>();
  m.sequence = in.le<std::uint32_t>();
  m.log_time = in.le<std::uint64_t>();
  m.publish_time = in.le<std::uint64_t>();
  m.data = std::string(in.rest());
  if (!m_f.channels.count(m.channel_id))
    fail(r.offset, "a message on channel " + std::to_string(m.channel_id) +
                       ", which no record before it defines");
  if (!m_chunks.empty() && in_chunk_offset != UINT64_MAX)
    m_chunks.back().messages[in_chunk_offset] = {m.channel_id, m.log_time};
  m_f.messages.push_back(std::move(m));
}

void Parser::chunk(const RawRecord& r) {
  Cursor in(r.content, m_path, r.offset + 9, "chunk");
  ChunkSeen c;
  c.offset = r.offset;
  c.length = r.length;
  c.start = in.le<std::uint64_t>();
  c.end = in.le<std::uint64_t>();
  c.uncompressed = in.le<std::uint64_t>();
  const std::uint32_t crc = in.le<std::uint32_t>();
  c.compression = in.string();
  const std::uint64_t n = in.le<std::uint64_t>();
  const std::uint64_t data_at = in.offset();
  const std::string_view data = in.take(n);
  c.compressed = n;
  if (c.uncompressed > kMaxChunkBytes)
    fail(r.offset, "chunk of " + std::to_string(c.uncompressed) + " bytes uncompressed (at most " +
                       std::to_string(kMaxChunkBytes) + " read)");
  std::string plain;
  if (c.compression.empty()) {
    if (n != c.uncompressed)
      fail(r.offset, "uncompressed chunk of " + std::to_string(n) + " bytes says " +
                         std::to_string(c.uncompressed));
    plain = std::string(data);
  } else if (c.compression == "zstd") {
    plain.resize(static_cast<std::size_t>(c.uncompressed));
    const std::size_t got = ZSTD_decompress(plain.data(), plain.size(), data.data(), data.size());
    if (ZSTD_isError(got)) fail(data_at, std::string("chunk: zstd: ") + ZSTD_getErrorName(got));
    if (got != c.uncompressed)
      fail(data_at, "chunk: zstd gave " + std::to_string(got) + " bytes, the chunk says " +
                        std::to_string(c.uncompressed));
  } else {
    fail(r.offset, "chunk compression \"" + c.compression + "\" is not read here (zstd or none)");
  }
  if (crc != 0 && crc32Of(0, plain) != crc)
    fail(r.offset, "chunk: CRC32 of its records does not match");
  m_chunks.push_back(std::move(c));
  // Its records: schemas, channels, messages (private records skipped).
  std::uint64_t at = 0;
  RawRecord inner;
  while (at < plain.size()) {
    const std::uint64_t start = at;
    next(plain, 0, at, inner, false, "chunk");
    // Places inside the chunk are given as the chunk's offset plus the offset in its records.
    inner.offset = r.offset + start;
    switch (inner.op) {
      case kSchema:
        schema(inner);
        break;
      case kChannel:
        channel(inner);
        break;
      case kMessage:
        message(inner, start);
        break;
      default:
        if (inner.op < 0x80)
          fail(r.offset, std::string("chunk holds a ") + opName(inner.op) + " record (offset " +
                             std::to_string(start) + " in its records), which a chunk may not");
    }
  }
  ++m_f.chunks;
}

void Parser::messageIndex(const RawRecord& r) {
  if (!m_after_chunk || m_chunks.empty()) fail(r.offset, "message index not after a chunk");
  ChunkSeen& c = m_chunks.back();
  Cursor in(r.content, m_path, r.offset + 9, "message index");
  const std::uint16_t channel = in.le<std::uint16_t>();
  Cursor entries(in.take(in.le<std::uint32_t>()), m_path, in.offset(), "message index");
  while (!entries.done()) {
    const std::uint64_t t = entries.le<std::uint64_t>(), off = entries.le<std::uint64_t>();
    const auto it = c.messages.find(off);
    if (it == c.messages.end() || it->second.first != channel || it->second.second != t)
      fail(r.offset, "message index of channel " + std::to_string(channel) + ": (" +
                         std::to_string(t) + ", " + std::to_string(off) +
                         ") is no message of that channel and time in the chunk");
  }
  c.indexes[channel] = r.offset;
  c.index_bytes += r.length;
}

void Parser::attachment(const RawRecord& r) {
  Cursor in(r.content, m_path, r.offset + 9, "attachment");
  Attachment a;
  a.log_time = in.le<std::uint64_t>();
  a.create_time = in.le<std::uint64_t>();
  a.name = in.string();
  a.media_type = in.string();
  a.data = std::string(in.take(in.le<std::uint64_t>()));
  const std::uint64_t covered = in.offset() - (r.offset + 9);
  const std::uint32_t crc = in.le<std::uint32_t>();
  if (crc != 0 && crc32Of(0, r.content.substr(0, static_cast<std::size_t>(covered))) != crc)
    fail(r.offset, "attachment \"" + a.name + "\": CRC32 does not match");
  m_f.attachments.push_back(std::move(a));
  m_attachment_at.push_back({r.offset, r.length});
}

void Parser::metadata(const RawRecord& r) {
  Cursor in(r.content, m_path, r.offset + 9, "metadata");
  Metadata m;
  m.name = in.string();
  m.values = in.keyValues();
  m_f.metadata.push_back(std::move(m));
  m_metadata_at.push_back({r.offset, r.length});
}

void Parser::chunkIndex(const RawRecord& r, Cursor& in, std::size_t index) {
  const std::uint64_t start = in.le<std::uint64_t>(), end = in.le<std::uint64_t>();
  const std::uint64_t offset = in.le<std::uint64_t>(), length = in.le<std::uint64_t>();
  const auto offsets = in.u16u64Map();
  const std::uint64_t index_length = in.le<std::uint64_t>();
  const std::string compression = in.string();
  const std::uint64_t compressed = in.le<std::uint64_t>(), uncompressed = in.le<std::uint64_t>();
  if (index >= m_chunks.size())
    fail(r.offset, "chunk index for a chunk the data section does not have");
  const ChunkSeen& c = m_chunks[index];
  if (offset != c.offset || length != c.length || start != c.start || end != c.end ||
      compression != c.compression || compressed != c.compressed ||
      uncompressed != c.uncompressed || index_length != c.index_bytes || offsets != c.indexes)
    fail(r.offset, "chunk index does not describe the chunk at byte " + std::to_string(c.offset));
}

void Parser::statistics(const RawRecord& r, Cursor& in) {
  if (m_f.has_statistics) fail(r.offset, "a second statistics record");
  Statistics& s = m_f.statistics;
  s.message_count = in.le<std::uint64_t>();
  s.schema_count = in.le<std::uint16_t>();
  s.channel_count = in.le<std::uint32_t>();
  s.attachment_count = in.le<std::uint32_t>();
  s.metadata_count = in.le<std::uint32_t>();
  s.chunk_count = in.le<std::uint32_t>();
  s.message_start_time = in.le<std::uint64_t>();
  s.message_end_time = in.le<std::uint64_t>();
  s.channel_message_counts = in.u16u64Map();
  m_f.has_statistics = true;
  if (s.message_count != m_f.messages.size())
    fail(r.offset, "statistics: " + std::to_string(s.message_count) + " messages, the file has " +
                       std::to_string(m_f.messages.size()));
  if (s.chunk_count != m_f.chunks)
    fail(r.offset, "statistics: " + std::to_string(s.chunk_count) + " chunks, the file has " +
                       std::to_string(m_f.chunks));
  if (s.attachment_count != m_f.attachments.size() || s.metadata_count != m_f.metadata.size())
    fail(r.offset, "statistics: attachment or metadata count differs from the file's");
  if (!s.channel_message_counts.empty()) {
    std::map<std::uint16_t, std::uint64_t> counted;
    for (const Message& m : m_f.messages) ++counted[m.channel_id];
    for (const auto& [id, n] : s.channel_message_counts)
      if (counted[id] != n)
        fail(r.offset, "statistics: channel " + std::to_string(id) + " has " +
                           std::to_string(counted[id]) + " messages, the statistics say " +
                           std::to_string(n));
  }
}

// An attachment or metadata index: the `index`-th such record of the data section, where it is.
void Parser::placed(const RawRecord& r, Cursor& in, const std::vector<Placed>& seen,
                    std::size_t index, const char* what) {
  const std::uint64_t offset = in.le<std::uint64_t>(), length = in.le<std::uint64_t>();
  if (index >= seen.size() || seen[index].offset != offset || seen[index].length != length)
    fail(r.offset, std::string(what) + " index points at no " + what);
}

void Parser::summary(std::uint64_t from, std::uint64_t to, std::uint64_t summary_start,
                     std::uint64_t offsets_start) {
  if (summary_start != 0 && summary_start != from)
    fail(to, "footer: summary_start " + std::to_string(summary_start) +
                 " is not where the summary begins (" + std::to_string(from) + ")");
  if (summary_start == 0 && from != to)
    fail(to, "footer: summary_start 0 but a summary follows the data end");
  if (offsets_start != 0 && (offsets_start < from || offsets_start > to))
    fail(to, "footer: summary_offset_start " + std::to_string(offsets_start) +
                 " is outside the summary");
  std::uint64_t at = from;
  RawRecord r;
  std::set<std::uint8_t> groups_done;
  std::uint8_t group = 0;
  std::uint64_t group_start = 0;
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> groups;  // op → start, length
  std::size_t chunk_index = 0, attachment_index = 0, metadata_index = 0;
  const std::string_view all = m_b.substr(0, static_cast<std::size_t>(to));
  while (at < to) {
    next(all, 0, at, r, false, "summary");
    if (r.op != group) {
      if (group) groups[group] = {group_start, r.offset - group_start};
      if (r.op != kSummaryOffset && groups_done.count(r.op))
        fail(r.offset,
             std::string("summary: the ") + opName(r.op) + " records are not grouped together");
      groups_done.insert(r.op);
      group = r.op;
      group_start = r.offset;
    }
    if (offsets_start && (r.offset >= offsets_start) != (r.op == kSummaryOffset))
      fail(r.offset, std::string("summary: a ") + opName(r.op) +
                         " record on the wrong side of summary_offset_start");
    Cursor in(r.content, m_path, r.offset + 9, opName(r.op));
    switch (r.op) {
      case kSchema:
        schema(r);
        break;
      case kChannel:
        channel(r);
        break;
      case kChunkIndex:
        chunkIndex(r, in, chunk_index++);
        break;
      case kAttachmentIndex:
        placed(r, in, m_attachment_at, attachment_index++, "attachment");
        break;
      case kMetadataIndex:
        placed(r, in, m_metadata_at, metadata_index++, "metadata record");
        break;
      case kStatistics:
        statistics(r, in);
        break;
      case kSummaryOffset: {
        const std::uint8_t op = in.le<std::uint8_t>();
        const std::uint64_t start = in.le<std::uint64_t>(), length = in.le<std::uint64_t>();
        if (!groups.count(op) && op != group)
          fail(r.offset, "summary offset for a group the summary lacks");
        if (groups.count(op) && groups[op] != std::make_pair(start, length))
          fail(r.offset, std::string("summary offset of the ") + opName(op) +
                             " group is not where the group is");
        break;
      }
      default:
        if (r.op < 0x80) fail(r.offset, std::string("summary holds a ") + opName(r.op) + " record");
    }
  }
}

// The footer (its length, the summary's CRC) and the summary before it.
void Parser::footer(std::uint64_t summary_from) {
  const std::uint64_t size = m_b.size(), tail = 8 + kFooterRecordBytes;
  const std::uint64_t footer_at = size - tail;
  Cursor footer(m_b.substr(static_cast<std::size_t>(footer_at + 9), kFooterRecordBytes - 9), m_path,
                footer_at + 9, "footer");
  {
    Cursor len(m_b.substr(static_cast<std::size_t>(footer_at + 1), 8), m_path, footer_at + 1,
               "footer");
    if (len.le<std::uint64_t>() != kFooterRecordBytes - 9)
      fail(footer_at, "footer: its length is not 20");
  }
  const std::uint64_t summary_start = footer.le<std::uint64_t>(),
                      offsets_start = footer.le<std::uint64_t>();
  const std::uint32_t summary_crc = footer.le<std::uint32_t>();
  if (summary_crc != 0) {
    const std::uint64_t from = summary_start ? summary_start : footer_at;
    if (from > footer_at) fail(footer_at, "footer: summary_start past the footer");
    if (crc32Of(0, m_b.substr(static_cast<std::size_t>(from),
                              static_cast<std::size_t>(footer_at + 9 + 16 - from))) != summary_crc)
      fail(footer_at, "footer: the summary's CRC32 does not match");
  }
  summary(summary_from, footer_at, summary_start, offsets_start);
}

File Parser::run() {
  const std::uint64_t size = m_b.size();
  if (size < 8 || std::memcmp(m_b.data(), kMagic, 8) != 0)
    fail(0, size < 8 && std::memcmp(m_b.data(), kMagic, static_cast<std::size_t>(size)) == 0
                ? "cut short within the opening magic"
                : "not an MCAP file (no MCAP magic at its start)");
  // Complete: the closing magic with a footer record before it. Otherwise the file was cut.
  const std::uint64_t tail = 8 + kFooterRecordBytes;
  m_f.complete = size >= 8 + tail && std::memcmp(m_b.data() + size - 8, kMagic, 8) == 0 &&
                 static_cast<std::uint8_t>(m_b[static_cast<std::size_t>(size - tail)]) == kFooter;
  std::uint64_t at = 8;
  RawRecord r;
  if (!next(m_b, 0, at, r, !m_f.complete, "file")) {
    m_f.complete = false;
    m_f.cut = "cut short within its header";
    return std::move(m_f);
  }
  if (r.op != kHeader)
    fail(8, std::string("the first record is a ") + opName(r.op) + ", not the header");
  {
    Cursor in(r.content, m_path, r.offset + 9, "header");
    m_f.profile = in.string();
    m_f.library = in.string();
  }
  const std::uint64_t data_end_limit = m_f.complete ? size - tail : size;
  const std::string_view data = m_b.substr(0, static_cast<std::size_t>(data_end_limit));
  bool data_end = false;
  std::uint64_t summary_from = 0;
  while (at < data_end_limit) {
    const std::uint64_t start = at;
    if (!next(data, 0, at, r, !m_f.complete, "data section")) {
      m_f.cut = "cut short at byte " + std::to_string(start) + " of " + std::to_string(size) +
                " (its last record incomplete, no footer): " + std::to_string(m_f.chunks) +
                " complete chunks read";
      return std::move(m_f);
    }
    const bool after_chunk = m_after_chunk;
    m_after_chunk = false;
    switch (r.op) {
      case kSchema:
        schema(r);
        break;
      case kChannel:
        channel(r);
        break;
      case kMessage:
        message(r, UINT64_MAX);
        break;
      case kChunk:
        chunk(r);
        m_after_chunk = true;
        break;
      case kMessageIndex:
        m_after_chunk = after_chunk;
        messageIndex(r);
        m_after_chunk = true;
        break;
      case kAttachment:
        attachment(r);
        break;
      case kMetadata:
        metadata(r);
        break;
      case kDataEnd: {
        Cursor in(r.content, m_path, r.offset + 9, "data end");
        const std::uint32_t crc = in.le<std::uint32_t>();
        if (crc != 0 && crc32Of(0, m_b.substr(0, static_cast<std::size_t>(r.offset))) != crc)
          fail(r.offset, "data end: the data section's CRC32 does not match");
        data_end = true;
        summary_from = at;
        break;
      }
      default:  // the summary's and the file's own records may not be here; others are skipped
        if (r.op <= kDataEnd)
          fail(r.offset, std::string("a ") + opName(r.op) + " record in the data section");
    }
    if (data_end) break;
  }
  if (!data_end) {
    if (m_f.complete) fail(at, "no data end record before the footer");
    m_f.complete = false;
    m_f.cut = "cut short at byte " + std::to_string(size) +
              " (no data end, no footer): " + std::to_string(m_f.chunks) + " complete chunks read";
    return std::move(m_f);
  }
  if (!m_f.complete) {
    // A data end but no footer: a summary cut short. The data are whole; the summary is ignored.
    m_f.cut =
        "cut short in its summary at byte " + std::to_string(size) + ": the data are complete";
    return std::move(m_f);
  }
  footer(summary_from);
  return std::move(m_f);
}

}  // namespace

const Channel* File::channel(std::string_view topic) const {
  for (const auto& [id, c] : channels)
    if (c.topic == topic) return &c;
  return nullptr;
}

File parse(std::string_view bytes, const std::string& path) { return Parser(bytes, path).run(); }

File readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot be read");
  std::string bytes;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    bytes.append(buf, static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > kMaxFileBytes)
      throw InputError(path, "",
                       "larger than " + std::to_string(kMaxFileBytes >> 20) + " MiB (not read)");
  }
  return parse(bytes, path);
}

}  // namespace cdhm::io::mcap
