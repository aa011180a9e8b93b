#include <zstd.h>

#include <cerrno>
#include <cstring>
#include <tuple>

#include "core/io/mcap.h"
#include "core/io/mcap_format.h"

namespace cdhm::io::mcap {
using namespace detail;

Writer::~Writer() {
  if (m_file) close();
}

bool Writer::open(const std::string& path, const Options& options) {
  m_path = path;
  m_options = options;
  m_error.clear();
  m_file = std::fopen(path.c_str(), "wb");
  if (!m_file) {
    m_error = path + ": cannot be written (" + std::strerror(errno) + ")";
    return false;
  }
  put(std::string(kMagic, 8));
  std::string c;
  putString(c, options.profile);
  putString(c, options.library);
  put(record(kHeader, c));
  return m_error.empty();
}

void Writer::put(const std::string& bytes) {
  if (!m_file || !m_error.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), m_file) != bytes.size()) {
    m_error = m_path + ": write failed (" + std::strerror(errno) + ")";
    return;
  }
  m_data_crc = crc32Of(m_data_crc, bytes);
  m_offset += bytes.size();
}

std::uint16_t Writer::addSchema(const std::string& name, const std::string& encoding,
                                const std::string& data) {
  Schema s{static_cast<std::uint16_t>(m_schemas.size() + 1), name, encoding, data};
  m_chunk += schemaRecord(s);
  m_schemas.push_back(std::move(s));
  return m_schemas.back().id;
}

std::uint16_t Writer::addChannel(std::uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding, const KeyValues& metadata) {
  Channel c{static_cast<std::uint16_t>(m_channels.size() + 1), schema_id, topic, message_encoding,
            metadata};
  m_chunk += channelRecord(c);
  m_channels.push_back(std::move(c));
  m_sequence.push_back(0);
  return m_channels.back().id;
}

void Writer::write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                   std::string_view data) {
  if (!m_file || channel_id == 0 || channel_id > m_channels.size()) return;
  const std::uint64_t offset = m_chunk.size();
  putU8(m_chunk, kMessage);
  putLe<std::uint64_t>(m_chunk, 2 + 4 + 8 + 8 + data.size());
  putLe<std::uint16_t>(m_chunk, channel_id);
  putLe<std::uint32_t>(m_chunk, m_sequence[channel_id - 1]++);
  putLe<std::uint64_t>(m_chunk, log_time);
  putLe<std::uint64_t>(m_chunk, publish_time);
  m_chunk.append(data);
  m_chunk_index[channel_id].emplace_back(log_time, offset);
  if (!m_chunk_has_messages || log_time < m_chunk_start) m_chunk_start = log_time;
  if (!m_chunk_has_messages || log_time > m_chunk_end) m_chunk_end = log_time;
  if (m_stats.message_count == 0 || log_time < m_stats.message_start_time)
    m_stats.message_start_time = log_time;
  if (m_stats.message_count == 0 || log_time > m_stats.message_end_time)
    m_stats.message_end_time = log_time;
  m_chunk_has_messages = true;
  ++m_stats.message_count;
  ++m_stats.channel_message_counts[channel_id];
  if (m_chunk.size() >= m_options.chunk_bytes) closeChunk();
}

void Writer::closeChunk() {
  if (m_chunk.empty() || !m_file) return;
  std::string packed;
  std::string compression;
  if (m_options.compress) {
    // A context kept for the writer's life would save its set-up per chunk; at ~1 chunk a second
    // ZSTD_compress's own is not worth the state.
    packed.resize(ZSTD_compressBound(m_chunk.size()));
    const std::size_t n = ZSTD_compress(packed.data(), packed.size(), m_chunk.data(),
                                        m_chunk.size(), m_options.zstd_level);
    if (ZSTD_isError(n)) {
      m_error = m_path + ": zstd: " + ZSTD_getErrorName(n);
      return;
    }
    packed.resize(n);
    compression = "zstd";
  } else {
    packed = m_chunk;
  }
  std::string c;
  putLe<std::uint64_t>(c, m_chunk_has_messages ? m_chunk_start : 0);
  putLe<std::uint64_t>(c, m_chunk_has_messages ? m_chunk_end : 0);
  putLe<std::uint64_t>(c, m_chunk.size());
  putLe<std::uint32_t>(c, crc32Of(0, m_chunk));
  putString(c, compression);
  putLe<std::uint64_t>(c, packed.size());
  c += packed;
  ChunkIndex ci{m_chunk_has_messages ? m_chunk_start : 0,
                m_chunk_has_messages ? m_chunk_end : 0,
                m_offset,
                0,
                0,
                packed.size(),
                m_chunk.size(),
                {}};
  std::string out = record(kChunk, c);
  ci.length = out.size();
  for (const auto& [channel, entries] : m_chunk_index) {
    std::string mi;
    putLe<std::uint16_t>(mi, channel);
    putLe<std::uint32_t>(mi, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      putLe<std::uint64_t>(mi, t);
      putLe<std::uint64_t>(mi, off);
    }
    const std::string rec = record(kMessageIndex, mi);
    ci.index_offsets[channel] = m_offset + out.size();
    ci.index_length += rec.size();
    out += rec;
  }
  put(out);
  m_chunk_indexes.push_back(std::move(ci));
  ++m_stats.chunk_count;
  m_chunk.clear();
  m_chunk_index.clear();
  m_chunk_has_messages = false;
}

void Writer::attach(const Attachment& a) {
  if (!m_file) return;
  std::string c;
  putLe<std::uint64_t>(c, a.log_time);
  putLe<std::uint64_t>(c, a.create_time);
  putString(c, a.name);
  putString(c, a.media_type);
  putLe<std::uint64_t>(c, a.data.size());
  c += a.data;
  putLe<std::uint32_t>(c, crc32Of(0, c));
  const std::string r = record(kAttachment, c);
  Placed p{m_offset, r.size(), a.log_time, a.create_time, a.data.size(), a.name, a.media_type};
  put(r);
  m_attachments.push_back(std::move(p));
  ++m_stats.attachment_count;
}

void Writer::addMetadata(const Metadata& m) {
  if (!m_file) return;
  std::string c;
  putString(c, m.name);
  putKeyValues(c, m.values);
  const std::string r = record(kMetadata, c);
  m_metadata.push_back({m_offset, r.size(), 0, 0, 0, m.name, {}});
  put(r);
  ++m_stats.metadata_count;
}

bool Writer::flush() {
  closeChunk();
  if (m_file && std::fflush(m_file) != 0 && m_error.empty())
    m_error = m_path + ": flush failed (" + std::strerror(errno) + ")";
  return m_error.empty();
}

std::string Writer::chunkIndexRecord(const ChunkIndex& ci) const {
  std::string c;
  putLe<std::uint64_t>(c, ci.start_time);
  putLe<std::uint64_t>(c, ci.end_time);
  putLe<std::uint64_t>(c, ci.offset);
  putLe<std::uint64_t>(c, ci.length);
  std::string offsets;
  for (const auto& [id, off] : ci.index_offsets) {
    putLe<std::uint16_t>(offsets, id);
    putLe<std::uint64_t>(offsets, off);
  }
  putString(c, offsets);
  putLe<std::uint64_t>(c, ci.index_length);
  putString(c, m_options.compress ? "zstd" : "");
  putLe<std::uint64_t>(c, ci.compressed);
  putLe<std::uint64_t>(c, ci.uncompressed);
  return record(kChunkIndex, c);
}

std::string Writer::statisticsRecord() {
  m_stats.schema_count = static_cast<std::uint16_t>(m_schemas.size());
  m_stats.channel_count = static_cast<std::uint32_t>(m_channels.size());
  std::string c;
  putLe<std::uint64_t>(c, m_stats.message_count);
  putLe<std::uint16_t>(c, m_stats.schema_count);
  putLe<std::uint32_t>(c, m_stats.channel_count);
  putLe<std::uint32_t>(c, m_stats.attachment_count);
  putLe<std::uint32_t>(c, m_stats.metadata_count);
  putLe<std::uint32_t>(c, m_stats.chunk_count);
  putLe<std::uint64_t>(c, m_stats.message_start_time);
  putLe<std::uint64_t>(c, m_stats.message_end_time);
  std::string counts;
  for (const auto& [id, n] : m_stats.channel_message_counts) {
    putLe<std::uint16_t>(counts, id);
    putLe<std::uint64_t>(counts, n);
  }
  putString(c, counts);
  return record(kStatistics, c);
}

bool Writer::close() {
  if (!m_file) return m_error.empty();
  closeChunk();
  {
    std::string c;
    putLe<std::uint32_t>(c, m_data_crc);
    put(record(kDataEnd, c));
  }
  // The summary, grouped by opcode, each group's place kept for the summary offsets.
  const std::uint64_t summary_start = m_offset;
  std::string summary;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](std::uint8_t op, const std::string& bytes) {
    if (bytes.empty()) return;
    groups.emplace_back(op, summary_start + summary.size(), bytes.size());
    summary += bytes;
  };
  std::string g;
  for (const Schema& s : m_schemas) g += schemaRecord(s);
  group(kSchema, g);
  g.clear();
  for (const Channel& ch : m_channels) g += channelRecord(ch);
  group(kChannel, g);
  g.clear();
  group(kStatistics, statisticsRecord());
  for (const ChunkIndex& ci : m_chunk_indexes) g += chunkIndexRecord(ci);
  group(kChunkIndex, g);
  g.clear();
  for (const Placed& p : m_attachments) {
    std::string c;
    putLe<std::uint64_t>(c, p.offset);
    putLe<std::uint64_t>(c, p.length);
    putLe<std::uint64_t>(c, p.log_time);
    putLe<std::uint64_t>(c, p.create_time);
    putLe<std::uint64_t>(c, p.data_size);
    putString(c, p.name);
    putString(c, p.media_type);
    g += record(kAttachmentIndex, c);
  }
  group(kAttachmentIndex, g);
  g.clear();
  for (const Placed& p : m_metadata) {
    std::string c;
    putLe<std::uint64_t>(c, p.offset);
    putLe<std::uint64_t>(c, p.length);
    putString(c, p.name);
    g += record(kMetadataIndex, c);
  }
  group(kMetadataIndex, g);
  const std::uint64_t offsets_start = summary_start + summary.size();
  for (const auto& [op, start, length] : groups) {
    std::string c;
    putU8(c, op);
    putLe<std::uint64_t>(c, start);
    putLe<std::uint64_t>(c, length);
    summary += record(kSummaryOffset, c);
  }
  // The footer; its CRC covers the summary and the footer up to summary_offset_start.
  std::string footer;
  putU8(footer, kFooter);
  putLe<std::uint64_t>(footer, 20);
  putLe<std::uint64_t>(footer, summary.empty() ? 0 : summary_start);
  putLe<std::uint64_t>(footer, groups.empty() ? 0 : offsets_start);
  putLe<std::uint32_t>(footer, crc32Of(crc32Of(0, summary), footer));
  put(summary);
  put(footer);
  put(std::string(kMagic, 8));
  if (std::fclose(m_file) != 0 && m_error.empty())
    m_error = m_path + ": close failed (" + std::strerror(errno) + ")";
  m_file = nullptr;
  return m_error.empty();
}

}  // namespace cdhm::io::mcap
