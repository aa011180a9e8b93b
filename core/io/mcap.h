#pragma once
// MCAP (https://mcap.dev/spec, format version 0): a writer and a reader, written here from the
// public specification because no MCAP library is packaged in Debian and no third-party source is
// copied into the project (docs/mcap.md). Only the container: records, chunks compressed with zstd
// (Debian's libzstd), message indexes, the summary section (schemas, channels, chunk, attachment
// and metadata indexes, statistics), summary offsets, CRC32s (zlib). What the messages mean is the
// recording's (core/record/mcap_recording.h). No Qt.
//
// Writer: messages go into an in-memory chunk; a chunk is closed (compressed, written with its
// message indexes) when it holds `chunk_bytes` or on flush(), and the file is flushed to the
// operating system then: a process killed afterwards leaves every chunk written up to the last
// flush readable by a stream reader (ours included: a file without its footer reads as `cut`).
// Reader: the whole file in one linear pass, everything checked (lengths, opcodes, CRCs, the
// summary against the data); any fault is an io::InputError naming the file, the byte offset and
// what is wrong.

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace cdhm::io::mcap {

/// The largest file the reader takes (2 GiB), and the largest chunk it decompresses (256 MiB).
inline constexpr std::uint64_t kMaxFileBytes = std::uint64_t{2} << 30;
inline constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{256} << 20;

using KeyValues = std::map<std::string, std::string>;

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  KeyValues metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;  ///< ns
  std::string data;
};

struct Attachment {
  std::uint64_t log_time = 0, create_time = 0;
  std::string name, media_type, data;
};

struct Metadata {
  std::string name;
  KeyValues values;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

class Writer {
 public:
  struct Options {
    std::string profile;  ///< "" (no well-known profile: JSON messages with JSON schemas)
    std::string library = "cdhm";
    std::size_t chunk_bytes = 512 * 1024;  ///< an open chunk is closed once it holds this much
    int zstd_level = 3;
    bool compress = true;  ///< zstd; false: chunks stored uncompressed ("")
  };

  Writer() = default;
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Creates `path` and writes the magic and the header. False with error() naming the file.
  bool open(const std::string& path, const Options& options);
  bool isOpen() const { return m_file != nullptr; }

  /// Registers a schema (written into the chunk open now, and into the summary). Ids from 1.
  std::uint16_t addSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  /// Registers a channel on `schema_id` (0: none). Ids from 1.
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding, const KeyValues& metadata = {});
  /// One message into the open chunk. `channel_id` must be one addChannel returned.
  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
             std::string_view data);
  /// An attachment (never in a chunk: written to the data section at once).
  void attach(const Attachment& attachment);
  /// A metadata record (data section, at once).
  void addMetadata(const Metadata& metadata);

  /// Closes the open chunk and flushes the file to the operating system.
  bool flush();
  /// The open chunk, the data end, the summary (schemas, channels, statistics, chunk indexes,
  /// attachment and metadata indexes), the summary offsets, the footer and the closing magic.
  bool close();

  /// The first write error (file and reason), or empty.
  const std::string& error() const { return m_error; }
  std::uint64_t bytesWritten() const { return m_offset; }
  std::uint64_t messagesWritten() const { return m_stats.message_count; }
  /// The uncompressed bytes of the chunk open now.
  std::size_t openChunkBytes() const { return m_chunk.size(); }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, compressed, uncompressed;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  struct Placed {  // an attachment or metadata record, for its index
    std::uint64_t offset = 0, length = 0, log_time = 0, create_time = 0, data_size = 0;
    std::string name, media_type;
  };
  void put(const std::string& bytes);  // to the file, counted into the data-section CRC
  void closeChunk();
  std::string statisticsRecord();
  std::string chunkIndexRecord(const ChunkIndex& ci) const;
  std::FILE* m_file = nullptr;
  std::string m_path, m_error;
  Options m_options;
  std::uint64_t m_offset = 0;
  std::uint32_t m_data_crc = 0;
  std::vector<Schema> m_schemas;
  std::vector<Channel> m_channels;
  std::vector<std::uint32_t> m_sequence;  // per channel id
  // The open chunk: its records, times and per channel the (log_time, offset) of its messages.
  std::string m_chunk;
  std::uint64_t m_chunk_start = 0, m_chunk_end = 0;
  bool m_chunk_has_messages = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> m_chunk_index;
  std::vector<ChunkIndex> m_chunk_indexes;
  std::vector<Placed> m_attachments, m_metadata;
  Statistics m_stats;
};

/// A whole file as the reader found it.
struct File {
  std::string path;
  std::string profile, library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;  ///< in file order
  std::vector<Attachment> attachments;
  std::vector<Metadata> metadata;
  std::uint32_t chunks = 0;  ///< complete chunks read
  bool has_statistics = false;
  Statistics statistics;  ///< the summary's (has_statistics)
  /// False when the file ends before its footer (a writer killed or a copy cut short): everything
  /// up to the last complete record was read; `cut` says where and what was missing.
  bool complete = true;
  std::string cut;
  /// The channel on `topic`, or nullptr.
  const Channel* channel(std::string_view topic) const;
};

/// Reads and checks `bytes` as an MCAP file called `path` (for messages). A file cut short is
/// read up to its last complete record (File::complete false); any other fault throws
/// io::InputError(path, "byte N", what).
File parse(std::string_view bytes, const std::string& path);
/// Reads `path` (at most kMaxFileBytes) and parses it.
File readFile(const std::string& path);

}  // namespace cdhm::io::mcap
