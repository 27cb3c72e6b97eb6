#pragma once
// MCAP files (https://mcap.dev/spec), unchunked, written and read without external libraries.
// Records: opcode (u8), length (u64 LE), body. Times in ns (log time: reception, publish time:
// source timestamp, both since the Unix epoch).

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace walk::mcap {

/// Record opcodes of MCAP v0.
enum class Opcode : std::uint8_t {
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

/// The 8 magic bytes at both ends of a file.
extern const std::uint8_t kMagic[8];

/// A malformed file or an I/O failure; the message names the file offset where it applies.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Schema {
  std::uint16_t id = 0;
  std::string name;      ///< e.g. "walk::msg::PlantState"
  std::string encoding;  ///< e.g. "omgidl"
  std::vector<std::uint8_t> data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  ///< 0: no schema
  std::string topic;
  std::string message_encoding;  ///< e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      ///< [ns]
  std::uint64_t publish_time = 0;  ///< [ns]
  std::vector<std::uint8_t> data;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct WriterOptions {
  std::string profile;                                    ///< Header profile ("" = none)
  std::string library = "walk_mcap";                      ///< Header library
  std::chrono::milliseconds flush_period{100};            ///< longest time data stays in memory
  bool sync = true;                                       ///< fdatasync after each periodic flush
};

/// Writes an unchunked MCAP file: Magic, Header, then Schema/Channel/Message records as they
/// come; close() adds DataEnd, the summary (Schemas, Channels, Statistics, Summary Offsets),
/// Footer and Magic. Data reaches the disk at least every flush_period (checked on each write
/// and on maybeFlush()), so a killed process leaves a file readable up to its last complete
/// record. Not thread-safe.
class McapWriter {
 public:
  McapWriter() = default;
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Creates (truncates) `path` and writes the magic and header. Throws McapError.
  void open(const std::string& path, const WriterOptions& options = {});
  bool isOpen() const { return file_ != nullptr; }

  /// Adds a schema, returns its id (>= 1).
  std::uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Adds a channel, returns its id. schema_id 0 means no schema.
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  /// Writes one message; throws McapError on an unknown channel or an I/O error.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
             const std::uint8_t* data, std::size_t size);
  void write(const Message& m) { write(m.channel_id, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size()); }

  /// Flushes if flush_period has passed since the last flush.
  void maybeFlush();
  /// fflush, and fdatasync if options.sync.
  void flush();
  /// Writes DataEnd, summary, footer and closing magic, and closes the file. Idempotent.
  void close();

  std::uint64_t bytesWritten() const { return offset_; }
  std::uint64_t messageCount() const { return stats_.message_count; }
  const Statistics& statistics() const { return stats_; }

 private:
  void writeBytes(const void* data, std::size_t size);
  void writeRecord(Opcode op, const std::vector<std::uint8_t>& body);

  std::FILE* file_ = nullptr;
  std::string path_;
  WriterOptions options_;
  std::uint64_t offset_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics stats_;
  std::chrono::steady_clock::time_point last_flush_{};
  bool summary_crc_active_ = false;
  std::uint32_t summary_crc_ = 0;
};

/// What the reader found. A file cut short (killed recorder) reads up to its last complete
/// record with truncated = true and a reason.
struct McapFile {
  std::string profile;
  std::string library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;  ///< in file order
  std::optional<Statistics> statistics;
  bool has_header = false;
  bool has_data_end = false;
  bool has_footer = false;
  bool has_end_magic = false;
  bool truncated = false;       ///< the file ends inside a record or before the footer
  std::string truncation;       ///< why, with the offset
  std::uint64_t valid_bytes = 0;  ///< offset just after the last complete record
  std::vector<std::string> warnings;  ///< skipped records (e.g. compressed chunks), CRC mismatches

  /// Channel of a message, or nullptr.
  const Channel* channel(std::uint16_t id) const;
  /// Schema of a channel, or nullptr (schema id 0 or unknown).
  const Schema* schemaOf(const Channel& c) const;
};

/// Reads a whole file. Throws McapError if it is not MCAP (bad or missing leading magic) or a
/// complete record is malformed; a truncated tail is not an error.
McapFile readMcap(const std::string& path);
McapFile readMcapBytes(const std::vector<std::uint8_t>& bytes, const std::string& what = "buffer");

/// A recording in rosbag2's profile (header profile "ros2", walk-recorder --profile ros2) names
/// our topics and types as ROS 2 does: "/walk/plant/state", "walk_msgs/msg/PlantState". This
/// renames them to the plain names ("plant/state", "walk::msg::PlantState"), so that our tools
/// read both profiles alike; the payloads are the same CDR. Other files are left unchanged.
void usePlainNames(McapFile& f);

/// CRC-32 (IEEE 802.3, as zlib), continuing from `crc` (0 to start).
std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace walk::mcap
