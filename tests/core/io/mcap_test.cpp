// The MCAP writer and reader (core/io/mcap.h) against each other and against files cut short or
// damaged. The independent reader (@mcap/core under Node) reads the recordings in
// tests/cli/mcap_node_test.cpp.

#include "core/io/mcap.h"

#include <gtest/gtest.h>

#include <QTemporaryDir>
#include <fstream>
#include <iterator>

#include "core/io/json_reader.h"

namespace cdhm::io::mcap {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct Written {
  std::string bytes;
  std::vector<std::size_t> messages_after_chunk;  // messages complete once each chunk is written
  std::vector<std::uint64_t> chunk_end_offset;    // file size after each chunk (and its indexes)
};

// Two schemas, three channels, 900 messages in chunks of ~4 kB, an attachment and metadata.
Written writeSample(const std::string& path, bool compress) {
  Writer w;
  Writer::Options o;
  o.chunk_bytes = SIZE_MAX;
  o.compress = compress;
  EXPECT_TRUE(w.open(path, o)) << w.error();
  const std::uint16_t s1 = w.addSchema("test.A", "jsonschema", R"({"type":"object"})");
  const std::uint16_t s2 = w.addSchema("test.B", "jsonschema", R"({"type":"object","title":"B"})");
  const std::uint16_t a = w.addChannel(s1, "/a", "json", {{"k", "v"}});
  const std::uint16_t b = w.addChannel(s2, "/b", "json");
  const std::uint16_t c = w.addChannel(0, "/c", "json");
  Written out;
  w.attach({5, 6, "arm.json", "application/json", R"({"name":"arm"})"});
  w.addMetadata({"cdhm.test", {{"x", "1"}, {"y", "two"}}});
  for (int k = 0; k < 900; ++k) {
    const std::uint16_t ch = k % 3 == 0 ? a : (k % 3 == 1 ? b : c);
    w.write(ch, 1000 + static_cast<std::uint64_t>(k) * 10, 2000 + static_cast<std::uint64_t>(k),
            "{\"k\":" + std::to_string(k) + ",\"pad\":\"" +
                std::string(static_cast<std::size_t>(k % 40), 'x') + "\"}");
    if (w.openChunkBytes() >= 4096) {
      EXPECT_TRUE(w.flush());
      out.messages_after_chunk.push_back(static_cast<std::size_t>(k) + 1);
      out.chunk_end_offset.push_back(w.bytesWritten());
    }
  }
  // The last chunk flushed too: close() then writes only the data end, summary and footer.
  EXPECT_TRUE(w.flush());
  out.messages_after_chunk.push_back(900);
  out.chunk_end_offset.push_back(w.bytesWritten());
  EXPECT_TRUE(w.close()) << w.error();
  out.bytes = slurp(path);
  return out;
}

TEST(Mcap, WhatIsWrittenReadsBackWithItsSummary) {
  QTemporaryDir dir;
  for (bool compress : {true, false}) {
    const std::string path = dir.filePath(compress ? "z.mcap" : "raw.mcap").toStdString();
    const Written wr = writeSample(path, compress);
    const File f = readFile(path);
    EXPECT_TRUE(f.complete) << f.cut;
    EXPECT_EQ(f.library, "cdhm");
    ASSERT_EQ(f.schemas.size(), 2u);
    EXPECT_EQ(f.schemas.at(2).name, "test.B");
    ASSERT_EQ(f.channels.size(), 3u);
    EXPECT_EQ(f.channel("/a")->metadata.at("k"), "v");
    EXPECT_EQ(f.channel("/c")->schema_id, 0);
    ASSERT_EQ(f.messages.size(), 900u);
    for (int k = 0; k < 900; ++k) {
      const Message& m = f.messages[static_cast<std::size_t>(k)];
      EXPECT_EQ(m.log_time, 1000 + static_cast<std::uint64_t>(k) * 10);
      EXPECT_EQ(m.publish_time, 2000 + static_cast<std::uint64_t>(k));
      EXPECT_EQ(m.sequence, static_cast<std::uint32_t>(k / 3));
      EXPECT_EQ(m.channel_id, k % 3 + 1);
      EXPECT_EQ(m.data.substr(0, 5 + std::to_string(k).size()), "{\"k\":" + std::to_string(k));
    }
    ASSERT_EQ(f.attachments.size(), 1u);
    EXPECT_EQ(f.attachments[0].data, R"({"name":"arm"})");
    EXPECT_EQ(f.attachments[0].create_time, 6u);
    ASSERT_EQ(f.metadata.size(), 1u);
    EXPECT_EQ(f.metadata[0].values.at("y"), "two");
    ASSERT_TRUE(f.has_statistics);
    EXPECT_EQ(f.statistics.message_count, 900u);
    EXPECT_EQ(f.statistics.chunk_count, wr.messages_after_chunk.size());
    EXPECT_EQ(f.chunks, wr.messages_after_chunk.size());
    EXPECT_EQ(f.statistics.channel_message_counts.at(2), 300u);
    EXPECT_EQ(f.statistics.message_start_time, 1000u);
    EXPECT_EQ(f.statistics.message_end_time, 1000u + 899 * 10);
  }
  EXPECT_LT(slurp(dir.filePath("z.mcap").toStdString()).size(),
            slurp(dir.filePath("raw.mcap").toStdString()).size() / 2);
}

// A writer killed at any byte: the reader gives every chunk written before the cut, and says so.
TEST(Mcap, AFileCutAnywhereYieldsEveryCompleteChunkBeforeTheCut) {
  QTemporaryDir dir;
  const std::string path = dir.filePath("cut.mcap").toStdString();
  const Written wr = writeSample(path, true);
  ASSERT_GE(wr.chunk_end_offset.size(), 5u);
  std::size_t checked = 0;
  for (std::size_t len = 8; len < wr.bytes.size();
       len += (len < 200 || len + 400 > wr.bytes.size() ? 1 : 37)) {
    const File f = parse(std::string_view(wr.bytes).substr(0, len), "cut.mcap");
    ASSERT_FALSE(f.complete) << len;
    ASSERT_FALSE(f.cut.empty());
    // Every chunk whose message indexes were written is read; the next one too once its chunk
    // record is whole (before its indexes): never part of a chunk.
    std::size_t expected = 0, next = wr.messages_after_chunk.front();
    for (std::size_t k = 0; k < wr.chunk_end_offset.size(); ++k) {
      if (wr.chunk_end_offset[k] > len) break;
      expected = wr.messages_after_chunk[k];
      next = k + 1 < wr.messages_after_chunk.size() ? wr.messages_after_chunk[k + 1] : expected;
    }
    ASSERT_TRUE(f.messages.size() == expected || f.messages.size() == next)
        << "cut at " << len << ": " << f.messages.size() << " messages, " << f.cut;
    if (len + 1 == wr.bytes.size()) {
      EXPECT_EQ(f.messages.size(), 900u);
    }
    ++checked;
  }
  EXPECT_GT(checked, 300u);
}

std::string expectRefused(std::string bytes, const char* contains) {
  try {
    parse(bytes, "bad.mcap");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.mcap");
    EXPECT_NE(std::string(e.what()).find(contains), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted; expected: " << contains;
  return {};
}

TEST(Mcap, DamagedFilesAreRefusedNamingTheByteAndWhatIsWrong) {
  QTemporaryDir dir;
  const std::string path = dir.filePath("d.mcap").toStdString();
  const Written wr = writeSample(path, true);
  const std::string& good = wr.bytes;
  expectRefused("not an mcap file at all", "not an MCAP file");
  // A byte of the first chunk's compressed records changed: zstd or the chunk's CRC refuses it.
  const std::size_t chunk_at = good.find('\x06', 8 + 9);
  ASSERT_NE(chunk_at, std::string::npos);
  std::string flipped = good;
  flipped[chunk_at + 200] = static_cast<char>(flipped[chunk_at + 200] ^ 0x5A);
  const std::string why = expectRefused(flipped, "chunk");
  EXPECT_NE(why.find("byte "), std::string::npos) << why;
  // The summary's statistics changed: its CRC refuses it.
  std::string summary = good;
  summary[good.size() - 8 - 29 - 40] ^= 0x01;
  expectRefused(summary, "CRC32");
  // A footer pointing the summary elsewhere.
  std::string footer = good;
  footer[good.size() - 8 - 20] ^= 0x01;
  expectRefused(footer, "footer");
  // The opening record not a header.
  std::string header = good;
  header[8] = '\x03';
  expectRefused(header, "not the header");
}

TEST(Mcap, AnEmptyFileIsValid) {
  QTemporaryDir dir;
  const std::string path = dir.filePath("e.mcap").toStdString();
  Writer w;
  ASSERT_TRUE(w.open(path, {}));
  ASSERT_TRUE(w.close());
  const File f = readFile(path);
  EXPECT_TRUE(f.complete);
  EXPECT_TRUE(f.messages.empty());
  EXPECT_EQ(f.statistics.message_count, 0u);
}

TEST(Mcap, AnUnwritablePathIsNamed) {
  Writer w;
  EXPECT_FALSE(w.open("/nonexistent-dir/x.mcap", {}));
  EXPECT_NE(w.error().find("/nonexistent-dir/x.mcap"), std::string::npos);
  try {
    readFile("/nonexistent-dir/x.mcap");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent-dir/x.mcap");
  }
}

}  // namespace
}  // namespace cdhm::io::mcap
