#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/mcap/mcap.hpp"

namespace walk::mcap {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()) + ".mcap")).string();
}

std::vector<std::uint8_t> fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint64_t le(const std::vector<std::uint8_t>& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b[at + static_cast<std::size_t>(i)]) << (8 * i);
  return v;
}

TEST(Crc32, KnownCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()), 0xCBF43926u);
  // incremental == one shot
  const auto* p = reinterpret_cast<const std::uint8_t*>(s.data());
  EXPECT_EQ(crc32(p + 4, 5, crc32(p, 4)), 0xCBF43926u);
}

struct Written {
  std::vector<Message> messages;
  std::vector<std::uint64_t> end_offsets;  // file offset just after each message record
  std::uint64_t header_end = 0;
};

Written writeSmall(const std::string& path) {
  Written w;
  McapWriter writer;
  writer.open(path);
  w.header_end = writer.bytesWritten();
  const auto s1 = writer.addSchema("walk::msg::Vec3", "omgidl", "module walk { module msg { struct Vec3 { double x; }; }; };");
  const auto c1 = writer.addChannel(s1, "a/vec", "cdr", {{"dds.type_name", "walk::msg::Vec3"}});
  const auto c2 = writer.addChannel(0, "b/foreign", "cdr");
  for (std::uint32_t i = 0; i < 6; ++i) {
    Message m;
    m.channel_id = (i % 2 == 0) ? c1 : c2;
    m.sequence = i;
    m.log_time = 1'000'000'000ull * 1700000000ull + 1000ull * i;
    m.publish_time = m.log_time - 7;
    m.data.assign(4 + i, static_cast<std::uint8_t>(0xA0 + i));
    writer.write(m);
    w.messages.push_back(m);
    w.end_offsets.push_back(writer.bytesWritten());
  }
  writer.close();
  return w;
}

TEST(Mcap, RoundTrip) {
  const std::string path = tempPath("mcap_roundtrip");
  const Written w = writeSmall(path);
  const McapFile f = readMcap(path);
  EXPECT_FALSE(f.truncated) << f.truncation;
  EXPECT_TRUE(f.has_header);
  EXPECT_TRUE(f.has_data_end);
  EXPECT_TRUE(f.has_footer);
  EXPECT_TRUE(f.has_end_magic);
  EXPECT_EQ(f.library, "walk_mcap");
  ASSERT_EQ(f.schemas.size(), 1u);
  EXPECT_EQ(f.schemas.at(1).name, "walk::msg::Vec3");
  EXPECT_EQ(f.schemas.at(1).encoding, "omgidl");
  ASSERT_EQ(f.channels.size(), 2u);
  EXPECT_EQ(f.channels.at(1).topic, "a/vec");
  EXPECT_EQ(f.channels.at(1).metadata.at("dds.type_name"), "walk::msg::Vec3");
  EXPECT_EQ(f.channels.at(2).schema_id, 0);
  ASSERT_EQ(f.messages.size(), w.messages.size());
  for (std::size_t i = 0; i < w.messages.size(); ++i) {
    EXPECT_EQ(f.messages[i].channel_id, w.messages[i].channel_id);
    EXPECT_EQ(f.messages[i].sequence, w.messages[i].sequence);
    EXPECT_EQ(f.messages[i].log_time, w.messages[i].log_time);
    EXPECT_EQ(f.messages[i].publish_time, w.messages[i].publish_time);
    EXPECT_EQ(f.messages[i].data, w.messages[i].data);
  }
  ASSERT_TRUE(f.statistics.has_value());
  EXPECT_EQ(f.statistics->message_count, 6u);
  EXPECT_EQ(f.statistics->channel_message_counts.at(1), 3u);
  EXPECT_EQ(f.statistics->channel_message_counts.at(2), 3u);
  EXPECT_EQ(f.statistics->message_start_time, w.messages.front().log_time);
  EXPECT_EQ(f.statistics->message_end_time, w.messages.back().log_time);
  std::remove(path.c_str());
}

// The footer's offsets and summary CRC, checked by parsing the raw bytes independently.
TEST(Mcap, FooterPointsAtSummaryWithValidCrc) {
  const std::string path = tempPath("mcap_footer");
  writeSmall(path);
  const auto b = fileBytes(path);
  ASSERT_GT(b.size(), 8u + 29u + 8u);
  const std::size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], 0x02);
  EXPECT_EQ(le(b, footer + 1, 8), 20u);
  const std::uint64_t summary_start = le(b, footer + 9, 8);
  const std::uint64_t summary_offset_start = le(b, footer + 17, 8);
  const auto crc = static_cast<std::uint32_t>(le(b, footer + 25, 4));
  ASSERT_LT(summary_start, summary_offset_start);
  EXPECT_EQ(b[summary_start], 0x03);         // first summary record: a Schema
  EXPECT_EQ(b[summary_offset_start], 0x0E);  // Summary Offset records
  EXPECT_EQ(b[summary_start - 13], 0x0F);    // DataEnd just before the summary (9 + 4 bytes)
  EXPECT_EQ(crc, crc32(b.data() + summary_start, footer + 25 - summary_start));
  std::remove(path.c_str());
}

TEST(Mcap, TruncatedAtEveryOffsetReadsCompletePrefix) {
  const std::string path = tempPath("mcap_trunc");
  const Written w = writeSmall(path);
  const auto full = fileBytes(path);
  const std::uint64_t data_end_offset = w.end_offsets.back();
  for (std::size_t cut = 0; cut < full.size(); ++cut) {
    std::vector<std::uint8_t> part(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut));
    McapFile f;
    ASSERT_NO_THROW(f = readMcapBytes(part)) << "cut at " << cut;
    std::size_t expected = 0;
    for (auto e : w.end_offsets) expected += (e <= cut) ? 1 : 0;
    ASSERT_EQ(f.messages.size(), expected) << "cut at " << cut;
    for (std::size_t i = 0; i < expected; ++i) ASSERT_EQ(f.messages[i].data, w.messages[i].data);
    EXPECT_TRUE(f.truncated) << "cut at " << cut;
    EXPECT_FALSE(f.truncation.empty());
    EXPECT_EQ(f.has_header, cut >= w.header_end) << "cut at " << cut;
    EXPECT_LE(f.valid_bytes, cut);
    if (cut > data_end_offset + 13) {
      EXPECT_TRUE(f.has_data_end);
    }
  }
  std::remove(path.c_str());
}

TEST(Mcap, BadMagicIsAClearError) {
  std::vector<std::uint8_t> bytes = {'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0, 0, 0};
  try {
    readMcapBytes(bytes, "zipfile");
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("bad magic"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("zipfile"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readMcap("/nonexistent/file.mcap"), McapError);
}

TEST(Mcap, MalformedCompleteRecordIsAnError) {
  const std::string path = tempPath("mcap_malformed");
  {
    McapWriter w;
    w.open(path);
    w.addSchema("x", "omgidl", "struct x { double a; };");
    w.close();
  }
  auto b = fileBytes(path);
  // Schema record right after the header: corrupt its name length to exceed the record.
  const std::size_t header_len = static_cast<std::size_t>(le(b, 9, 8));
  const std::size_t schema = 8 + 9 + header_len;
  ASSERT_EQ(b[schema], 0x03);
  b[schema + 9 + 2] = 0xFF;
  EXPECT_THROW(readMcapBytes(b), McapError);
  std::remove(path.c_str());
}

// The header of an uncompressed Chunk record whose records are `inner_size` bytes (MCAP spec:
// opcode, length, then start, end, uncompressed size, crc, compression, records length).
std::vector<std::uint8_t> chunkHeader(std::uint64_t inner_size) {
  std::vector<std::uint8_t> h{0x06};
  auto put = [&](std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) h.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  put(40 + inner_size, 8);
  put(0, 8);
  put(0, 8);
  put(inner_size, 8);
  put(0, 4);
  put(0, 4);  // compression "" (length 0)
  put(inner_size, 8);
  return h;
}

TEST(Mcap, NestedChunksAreAnErrorNotADeepRecursion) {
  // Found while fuzzing the reader: 30000 nested chunks (1.5 MB) overflowed the stack. One chunk
  // level is fine; a chunk inside a chunk is malformed.
  std::vector<std::uint8_t> one(kMagic, kMagic + 8);
  const auto c = chunkHeader(0);
  one.insert(one.end(), c.begin(), c.end());
  const McapFile f = readMcapBytes(one);
  EXPECT_TRUE(f.truncated);  // no footer
  EXPECT_TRUE(f.messages.empty());

  constexpr int kDepth = 30000;
  std::vector<std::vector<std::uint8_t>> headers;  // innermost first
  std::uint64_t size = 0;
  for (int d = 0; d < kDepth; ++d) {
    headers.push_back(chunkHeader(size));
    size += headers.back().size();
  }
  std::vector<std::uint8_t> nested(kMagic, kMagic + 8);
  for (auto it = headers.rbegin(); it != headers.rend(); ++it) nested.insert(nested.end(), it->begin(), it->end());
  try {
    readMcapBytes(nested, "nested");
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("chunks do not nest"), std::string::npos) << e.what();
  }
}

TEST(Mcap, PeriodicFlushMakesDataVisibleWhileOpen) {
  const std::string path = tempPath("mcap_flush");
  McapWriter w;
  WriterOptions opt;
  opt.flush_period = std::chrono::milliseconds(0);
  opt.sync = false;
  w.open(path, opt);
  const auto ch = w.addChannel(0, "t", "cdr");
  const std::vector<std::uint8_t> payload = {0, 1, 0, 0, 42};
  w.write(ch, 0, 10, 9, payload.data(), payload.size());
  // Read while the writer is still open, as after a SIGKILL.
  const McapFile f = readMcap(path);
  EXPECT_TRUE(f.truncated);
  EXPECT_FALSE(f.has_footer);
  ASSERT_EQ(f.messages.size(), 1u);
  EXPECT_EQ(f.messages[0].data, payload);
  w.close();
  std::remove(path.c_str());
}

}  // namespace
}  // namespace walk::mcap
