// walk-mcap-fuzz-seed IDL DIR: writes small MCAP files into DIR as seeds for the MCAP fuzz
// target: a complete one (header, schema with the project IDL, channels, messages, summary,
// footer), the same cut inside a message, one without the summary (a killed recorder), and one
// with a Chunk. The committed corpus seeds/mcap/ is its output; regressions/mcap/ holds inputs
// that crashed the reader once (nested-chunks.mcap: --nested DIR writes it).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/mcap/mcap.hpp"

namespace {

void writeSample(const std::string& path, const std::string& idl, int messages, bool close) {
  walk::mcap::McapWriter w;
  walk::mcap::WriterOptions o;
  o.profile = "walk";
  o.sync = false;
  w.open(path, o);
  const auto schema = w.addSchema("walk::msg::ComState", "omgidl", idl);
  const auto ch = w.addChannel(schema, "estimator/com_state", "cdr", {{"dds.reliability", "reliable"}});
  const auto raw = w.addChannel(0, "tool/chatter", "cdr");
  for (int i = 0; i < messages; ++i) {
    // CDR little endian encapsulation, then a u64 tick and a double.
    std::vector<std::uint8_t> cdr{0x00, 0x01, 0x00, 0x00};
    for (int b = 0; b < 8; ++b) cdr.push_back(b == 0 ? static_cast<std::uint8_t>(i) : 0);
    for (int b = 0; b < 8; ++b) cdr.push_back(b == 7 ? 0x3f : 0);
    w.write(i % 3 == 2 ? raw : ch, static_cast<std::uint32_t>(i), 1000000ull * i, 1000000ull * i, cdr.data(), cdr.size());
  }
  if (close) {
    w.close();
    return;
  }
  // What a killed recorder leaves: the bytes up to the last flush, no summary.
  w.flush();
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  w.close();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void put(std::vector<std::uint8_t>& b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::vector<std::uint8_t> record(std::uint8_t op, const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> r{op};
  put(r, body.size(), 8);
  r.insert(r.end(), body.begin(), body.end());
  return r;
}

void putStr(std::vector<std::uint8_t>& b, const std::string& s) {
  put(b, s.size(), 4);
  b.insert(b.end(), s.begin(), s.end());
}

// Magic, Header, one uncompressed Chunk with a Channel and two Messages, then DataEnd, Footer
// and magic: the chunk path of the reader, which our writer never takes.
void writeChunked(const std::string& path) {
  std::vector<std::uint8_t> inner;
  std::vector<std::uint8_t> ch;
  put(ch, 1, 2);
  put(ch, 0, 2);
  putStr(ch, "tool/chatter");
  putStr(ch, "cdr");
  put(ch, 0, 4);
  const auto chr = record(0x04, ch);
  inner.insert(inner.end(), chr.begin(), chr.end());
  for (int i = 0; i < 2; ++i) {
    std::vector<std::uint8_t> m;
    put(m, 1, 2);
    put(m, static_cast<std::uint64_t>(i), 4);
    put(m, 1000u * static_cast<std::uint64_t>(i), 8);
    put(m, 1000u * static_cast<std::uint64_t>(i), 8);
    for (std::uint8_t b : {0x00, 0x01, 0x00, 0x00, 0x2a, 0x00, 0x00, 0x00}) m.push_back(b);
    const auto mr = record(0x05, m);
    inner.insert(inner.end(), mr.begin(), mr.end());
  }
  std::vector<std::uint8_t> chunk;
  put(chunk, 0, 8);
  put(chunk, 1000, 8);
  put(chunk, inner.size(), 8);
  put(chunk, 0, 4);
  putStr(chunk, "");
  put(chunk, inner.size(), 8);
  chunk.insert(chunk.end(), inner.begin(), inner.end());
  std::vector<std::uint8_t> file(walk::mcap::kMagic, walk::mcap::kMagic + 8);
  std::vector<std::uint8_t> header;
  putStr(header, "");
  putStr(header, "seed");
  for (const auto& r : {record(0x01, header), record(0x06, chunk), record(0x0F, std::vector<std::uint8_t>(4, 0))}) {
    file.insert(file.end(), r.begin(), r.end());
  }
  std::vector<std::uint8_t> footer(20, 0);
  const auto fr = record(0x02, footer);
  file.insert(file.end(), fr.begin(), fr.end());
  file.insert(file.end(), walk::mcap::kMagic, walk::mcap::kMagic + 8);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
}

// Magic, Header, then `depth` Chunks each holding the next as its only record: what overflowed
// the reader's stack before chunks were refused inside chunks. Written outermost first: a Chunk
// record is 1 + 8 bytes of record header and 40 of fields before its records, so the one at
// nesting level L (innermost 1, empty) holds 49 (L - 1) bytes.
void writeNestedChunks(const std::string& path, int depth) {
  std::vector<std::uint8_t> file(walk::mcap::kMagic, walk::mcap::kMagic + 8);
  std::vector<std::uint8_t> header;
  putStr(header, "");
  putStr(header, "seed");
  const auto hr = record(0x01, header);
  file.insert(file.end(), hr.begin(), hr.end());
  for (int level = depth; level >= 1; --level) {
    const std::uint64_t inner = 49u * static_cast<std::uint64_t>(level - 1);
    file.push_back(0x06);
    put(file, 40 + inner, 8);
    put(file, 0, 8);
    put(file, 0, 8);
    put(file, inner, 8);
    put(file, 0, 4);
    putStr(file, "");
    put(file, inner, 8);
  }
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--nested") {
    writeNestedChunks(std::string(argv[2]) + "/nested-chunks.mcap", 20000);
    return 0;
  }
  if (argc != 3) {
    std::cerr << "usage: walk-mcap-fuzz-seed IDL_FILE DIR | --nested DIR\n";
    return 2;
  }
  std::ifstream f(argv[1]);
  if (!f) {
    std::cerr << "walk-mcap-fuzz-seed: cannot read " << argv[1] << "\n";
    return 2;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  // A short schema keeps the seeds small; the first 400 characters are enough structure.
  const std::string idl = ss.str().substr(0, 400);
  const std::string dir = argv[2];
  try {
    writeSample(dir + "/complete.mcap", idl, 6, true);
    writeSample(dir + "/unclosed.mcap", idl, 4, false);
    writeChunked(dir + "/chunked.mcap");
    std::ifstream in(dir + "/complete.mcap", std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream cut(dir + "/cut.mcap", std::ios::binary);
    cut.write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 2 / 3));
  } catch (const std::exception& e) {
    std::cerr << "walk-mcap-fuzz-seed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
