#include "common/mcap/mcap.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace walk::mcap {

const std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

namespace {

// --- CRC-32 ------------------------------------------------------------------------------------

std::array<std::uint32_t, 256> makeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t[i] = c;
  }
  return t;
}

// --- little-endian encoding --------------------------------------------------------------------

class Body {
 public:
  void u8(std::uint8_t v) { b_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b_.insert(b_.end(), s.begin(), s.end());
  }
  void bytes32(const std::uint8_t* d, std::size_t n) {
    u32(static_cast<std::uint32_t>(n));
    b_.insert(b_.end(), d, d + n);
  }
  void raw(const std::uint8_t* d, std::size_t n) { b_.insert(b_.end(), d, d + n); }
  void strMap(const std::map<std::string, std::string>& m) {
    Body inner;
    for (const auto& [k, v] : m) {
      inner.str(k);
      inner.str(v);
    }
    bytes32(inner.b_.data(), inner.b_.size());
  }
  std::vector<std::uint8_t>& data() { return b_; }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t> b_;
};

// --- bounded decoding of one record body ---------------------------------------------------------

class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n, std::uint64_t file_offset, const char* record)
      : p_(p), n_(n), off_(file_offset), record_(record) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str() {
    const std::uint32_t len = u32();
    need(len, "string");
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  std::vector<std::uint8_t> bytes32() {
    const std::uint32_t len = u32();
    return take(len, "byte array");
  }
  std::vector<std::uint8_t> take(std::uint64_t len, const char* what) {
    need(len, what);
    std::vector<std::uint8_t> v(p_ + pos_, p_ + pos_ + len);
    pos_ += len;
    return v;
  }
  std::vector<std::uint8_t> rest() { return take(n_ - pos_, "data"); }
  std::map<std::string, std::string> strMap() {
    const std::uint32_t len = u32();
    need(len, "map");
    Cursor inner(p_ + pos_, len, off_ + pos_, record_);
    pos_ += len;
    std::map<std::string, std::string> m;
    while (inner.pos_ < inner.n_) {
      std::string k = inner.str();
      m[k] = inner.str();
    }
    return m;
  }
  std::map<std::uint16_t, std::uint64_t> countMap() {
    const std::uint32_t len = u32();
    need(len, "map");
    Cursor inner(p_ + pos_, len, off_ + pos_, record_);
    pos_ += len;
    std::map<std::uint16_t, std::uint64_t> m;
    while (inner.pos_ < inner.n_) {
      const std::uint16_t k = inner.u16();
      m[k] = inner.u64();
    }
    return m;
  }
  std::size_t remaining() const { return n_ - pos_; }

 private:
  void need(std::uint64_t len, const char* what) const {
    if (len > n_ - pos_) {
      throw McapError(std::string("malformed ") + record_ + " record at offset " + std::to_string(off_) +
                      ": " + what + " of " + std::to_string(len) + " bytes exceeds the record (" +
                      std::to_string(n_ - pos_) + " bytes left)");
    }
  }
  std::uint64_t le(int n) {
    need(static_cast<std::uint64_t>(n), "field");
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p_[pos_ + i]) << (8 * i);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }

  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  std::uint64_t off_;
  const char* record_;
};

const char* opName(std::uint8_t op) {
  switch (static_cast<Opcode>(op)) {
    case Opcode::kHeader: return "Header";
    case Opcode::kFooter: return "Footer";
    case Opcode::kSchema: return "Schema";
    case Opcode::kChannel: return "Channel";
    case Opcode::kMessage: return "Message";
    case Opcode::kChunk: return "Chunk";
    case Opcode::kStatistics: return "Statistics";
    case Opcode::kDataEnd: return "DataEnd";
    default: return "record";
  }
}

}  // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  static const auto table = makeCrcTable();
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

// --- writer ----------------------------------------------------------------------------------------

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
  }
}

void McapWriter::open(const std::string& path, const WriterOptions& options) {
  close();
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw McapError("cannot create '" + path + "': " + std::strerror(errno));
  }
  path_ = path;
  options_ = options;
  offset_ = 0;
  schemas_.clear();
  channels_.clear();
  stats_ = Statistics{};
  writeBytes(kMagic, sizeof(kMagic));
  Body h;
  h.str(options_.profile);
  h.str(options_.library);
  writeRecord(Opcode::kHeader, h.data());
  flush();
}

void McapWriter::writeBytes(const void* data, std::size_t size) {
  if (file_ == nullptr) throw McapError("MCAP writer: file is not open");
  if (size != 0 && std::fwrite(data, 1, size, file_) != size) {
    throw McapError("write to '" + path_ + "' failed: " + std::strerror(errno));
  }
  if (summary_crc_active_) summary_crc_ = crc32(static_cast<const std::uint8_t*>(data), size, summary_crc_);
  offset_ += size;
}

void McapWriter::writeRecord(Opcode op, const std::vector<std::uint8_t>& body) {
  Body head;
  head.u8(static_cast<std::uint8_t>(op));
  head.u64(body.size());
  writeBytes(head.data().data(), head.data().size());
  writeBytes(body.data(), body.size());
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  Schema s;
  s.id = static_cast<std::uint16_t>(schemas_.size() + 1);
  s.name = name;
  s.encoding = encoding;
  s.data.assign(data.begin(), data.end());
  Body b;
  b.u16(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.bytes32(s.data.data(), s.data.size());
  writeRecord(Opcode::kSchema, b.data());
  schemas_.push_back(std::move(s));
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return schemas_.back().id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size()) {
    throw McapError("MCAP channel '" + topic + "': unknown schema id " + std::to_string(schema_id));
  }
  Channel c;
  c.id = static_cast<std::uint16_t>(channels_.size() + 1);
  c.schema_id = schema_id;
  c.topic = topic;
  c.message_encoding = message_encoding;
  c.metadata = metadata;
  Body b;
  b.u16(c.id);
  b.u16(c.schema_id);
  b.str(c.topic);
  b.str(c.message_encoding);
  b.strMap(c.metadata);
  writeRecord(Opcode::kChannel, b.data());
  channels_.push_back(std::move(c));
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  return channels_.back().id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                       std::uint64_t publish_time, const std::uint8_t* data, std::size_t size) {
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw McapError("MCAP message: unknown channel id " + std::to_string(channel_id));
  }
  Body b;
  b.u16(channel_id);
  b.u32(sequence);
  b.u64(log_time);
  b.u64(publish_time);
  b.raw(data, size);
  writeRecord(Opcode::kMessage, b.data());
  if (stats_.message_count == 0) {
    stats_.message_start_time = log_time;
    stats_.message_end_time = log_time;
  } else {
    stats_.message_start_time = std::min(stats_.message_start_time, log_time);
    stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  }
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  maybeFlush();
}

void McapWriter::maybeFlush() {
  if (file_ == nullptr) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_flush_ >= options_.flush_period) flush();
}

void McapWriter::flush() {
  if (file_ == nullptr) return;
  if (std::fflush(file_) != 0) throw McapError("flush of '" + path_ + "' failed: " + std::strerror(errno));
  if (options_.sync) ::fdatasync(fileno(file_));
  last_flush_ = std::chrono::steady_clock::now();
}

void McapWriter::close() {
  if (file_ == nullptr) return;
  Body de;
  de.u32(0);  // data section CRC not computed
  writeRecord(Opcode::kDataEnd, de.data());

  const std::uint64_t summary_start = offset_;
  summary_crc_ = 0;
  summary_crc_active_ = true;
  struct Group {
    Opcode op;
    std::uint64_t start;
    std::uint64_t length;
  };
  std::vector<Group> groups;
  if (!schemas_.empty()) {
    const std::uint64_t start = offset_;
    for (const auto& s : schemas_) {
      Body b;
      b.u16(s.id);
      b.str(s.name);
      b.str(s.encoding);
      b.bytes32(s.data.data(), s.data.size());
      writeRecord(Opcode::kSchema, b.data());
    }
    groups.push_back({Opcode::kSchema, start, offset_ - start});
  }
  if (!channels_.empty()) {
    const std::uint64_t start = offset_;
    for (const auto& c : channels_) {
      Body b;
      b.u16(c.id);
      b.u16(c.schema_id);
      b.str(c.topic);
      b.str(c.message_encoding);
      b.strMap(c.metadata);
      writeRecord(Opcode::kChannel, b.data());
    }
    groups.push_back({Opcode::kChannel, start, offset_ - start});
  }
  {
    const std::uint64_t start = offset_;
    Body b;
    b.u64(stats_.message_count);
    b.u16(stats_.schema_count);
    b.u32(stats_.channel_count);
    b.u32(stats_.attachment_count);
    b.u32(stats_.metadata_count);
    b.u32(stats_.chunk_count);
    b.u64(stats_.message_start_time);
    b.u64(stats_.message_end_time);
    Body counts;
    for (const auto& [id, n] : stats_.channel_message_counts) {
      counts.u16(id);
      counts.u64(n);
    }
    b.bytes32(counts.data().data(), counts.data().size());
    writeRecord(Opcode::kStatistics, b.data());
    groups.push_back({Opcode::kStatistics, start, offset_ - start});
  }
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    Body b;
    b.u8(static_cast<std::uint8_t>(g.op));
    b.u64(g.start);
    b.u64(g.length);
    writeRecord(Opcode::kSummaryOffset, b.data());
  }
  Body f;
  f.u8(static_cast<std::uint8_t>(Opcode::kFooter));
  f.u64(8 + 8 + 4);
  f.u64(summary_start);
  f.u64(summary_offset_start);
  writeBytes(f.data().data(), f.data().size());
  summary_crc_active_ = false;
  Body crc;
  crc.u32(summary_crc_);
  writeBytes(crc.data().data(), crc.data().size());
  writeBytes(kMagic, sizeof(kMagic));
  flush();
  std::fclose(file_);
  file_ = nullptr;
}

// --- reader ----------------------------------------------------------------------------------------

const Channel* McapFile::channel(std::uint16_t id) const {
  auto it = channels.find(id);
  return it == channels.end() ? nullptr : &it->second;
}

const Schema* McapFile::schemaOf(const Channel& c) const {
  if (c.schema_id == 0) return nullptr;
  auto it = schemas.find(c.schema_id);
  return it == schemas.end() ? nullptr : &it->second;
}

namespace {

/// Parses records in [p, p + n) located at file offset `base`; stops at the footer. Returns the
/// position after the last complete record; sets truncation info when a record is cut.
std::size_t parseRecords(const std::uint8_t* p, std::size_t n, std::uint64_t base, McapFile& out, bool in_chunk,
                         bool& saw_footer, std::size_t& footer_end) {
  std::size_t pos = 0;
  while (pos < n) {
    if (n - pos < 9) {
      if (!in_chunk) {
        out.truncated = true;
        out.truncation = "file ends inside a record header at offset " + std::to_string(base + pos) + " (" +
                         std::to_string(n - pos) + " of 9 bytes)";
      }
      return pos;
    }
    const std::uint8_t op = p[pos];
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(p[pos + 1 + i]) << (8 * i);
    if (len > n - pos - 9) {
      if (in_chunk) throw McapError("malformed Chunk: inner record exceeds the chunk");
      out.truncated = true;
      out.truncation = std::string("file ends inside a ") + opName(op) + " record at offset " +
                       std::to_string(base + pos) + " (" + std::to_string(n - pos - 9) + " of " +
                       std::to_string(len) + " body bytes)";
      return pos;
    }
    const std::uint8_t* body = p + pos + 9;
    const std::uint64_t rec_off = base + pos;
    Cursor c(body, static_cast<std::size_t>(len), rec_off, opName(op));
    switch (static_cast<Opcode>(op)) {
      case Opcode::kHeader:
        out.profile = c.str();
        out.library = c.str();
        out.has_header = true;
        break;
      case Opcode::kSchema: {
        Schema s;
        s.id = c.u16();
        s.name = c.str();
        s.encoding = c.str();
        s.data = c.bytes32();
        out.schemas.emplace(s.id, std::move(s));
        break;
      }
      case Opcode::kChannel: {
        Channel ch;
        ch.id = c.u16();
        ch.schema_id = c.u16();
        ch.topic = c.str();
        ch.message_encoding = c.str();
        ch.metadata = c.strMap();
        out.channels.emplace(ch.id, std::move(ch));
        break;
      }
      case Opcode::kMessage: {
        Message m;
        m.channel_id = c.u16();
        m.sequence = c.u32();
        m.log_time = c.u64();
        m.publish_time = c.u64();
        m.data = c.rest();
        out.messages.push_back(std::move(m));
        break;
      }
      case Opcode::kChunk: {
        // Chunks hold Schema, Channel and Message records only; refusing nesting also bounds
        // the recursion (a crafted file of nested chunks would overflow the stack).
        if (in_chunk)
          throw McapError("malformed Chunk: a Chunk at offset " + std::to_string(rec_off) + " of the records of another Chunk (chunks do not nest)");
        c.u64();
        c.u64();
        const std::uint64_t usize = c.u64();
        c.u32();
        const std::string compression = c.str();
        const std::uint64_t rlen = c.u64();
        const auto records = c.take(rlen, "chunk records");
        if (!compression.empty()) {
          out.warnings.push_back("Chunk at offset " + std::to_string(rec_off) + " skipped: compression '" +
                                 compression + "' not supported");
        } else {
          if (usize != records.size()) out.warnings.push_back("Chunk size mismatch at " + std::to_string(rec_off));
          bool f = false;
          std::size_t fe = 0;
          parseRecords(records.data(), records.size(), 0, out, true, f, fe);
        }
        break;
      }
      case Opcode::kStatistics: {
        Statistics s;
        s.message_count = c.u64();
        s.schema_count = c.u16();
        s.channel_count = c.u32();
        s.attachment_count = c.u32();
        s.metadata_count = c.u32();
        s.chunk_count = c.u32();
        s.message_start_time = c.u64();
        s.message_end_time = c.u64();
        s.channel_message_counts = c.countMap();
        out.statistics = std::move(s);
        break;
      }
      case Opcode::kDataEnd:
        out.has_data_end = true;
        break;
      case Opcode::kFooter:
        c.u64();
        c.u64();
        c.u32();
        out.has_footer = true;
        saw_footer = true;
        footer_end = pos + 9 + static_cast<std::size_t>(len);
        return footer_end;
      default:
        break;  // indexes, attachments, metadata, summary offsets: not needed here
    }
    pos += 9 + static_cast<std::size_t>(len);
    if (!in_chunk) out.valid_bytes = base + pos;
  }
  return pos;
}

}  // namespace

McapFile readMcapBytes(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  McapFile out;
  const std::size_t n = bytes.size();
  const std::size_t head = std::min<std::size_t>(n, sizeof(kMagic));
  if (!std::equal(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(head), kMagic)) {
    throw McapError(what + " is not an MCAP file: bad magic at offset 0 (expected 89 4D 43 41 50 30 0D 0A)");
  }
  if (n < sizeof(kMagic)) {
    out.truncated = true;
    out.truncation = "file ends inside the leading magic (" + std::to_string(n) + " of 8 bytes)";
    return out;
  }
  out.valid_bytes = sizeof(kMagic);
  bool saw_footer = false;
  std::size_t footer_end = 0;
  parseRecords(bytes.data() + 8, n - 8, 8, out, false, saw_footer, footer_end);
  if (out.truncated) return out;
  if (!saw_footer) {
    out.truncated = true;
    out.truncation = "no Footer: the file ends after the record at offset " + std::to_string(out.valid_bytes) +
                     " (recording was not closed)";
    return out;
  }
  const std::size_t after = 8 + footer_end;
  out.valid_bytes = after;
  if (n - after >= 8 && std::equal(bytes.begin() + static_cast<std::ptrdiff_t>(after),
                                   bytes.begin() + static_cast<std::ptrdiff_t>(after + 8), kMagic)) {
    out.has_end_magic = true;
    out.valid_bytes = after + 8;
    if (n > after + 8) out.warnings.push_back(std::to_string(n - after - 8) + " bytes after the closing magic");
  } else {
    out.truncated = true;
    out.truncation = "closing magic missing or damaged at offset " + std::to_string(after);
  }
  if (!out.has_header) out.warnings.push_back("no Header record");
  return out;
}

void usePlainNames(McapFile& f) {
  if (f.profile != "ros2") return;
  const std::string type_prefix = "walk_msgs/msg/";
  const std::string topic_prefix = "/walk/";
  std::map<std::uint16_t, bool> ours;  // schema ids of walk_msgs types
  for (auto& [id, s] : f.schemas) {
    if (s.name.rfind(type_prefix, 0) != 0) continue;
    s.name = "walk::msg::" + s.name.substr(type_prefix.size());
    ours[id] = true;
  }
  for (auto& [id, c] : f.channels)
    if (ours.count(c.schema_id) && c.topic.rfind(topic_prefix, 0) == 0) c.topic = c.topic.substr(topic_prefix.size());
}

McapFile readMcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw McapError("cannot open '" + path + "': " + std::strerror(errno));
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return readMcapBytes(bytes, "'" + path + "'");
}

}  // namespace walk::mcap
