// walk-mcap-fuzz-seed DIR: writes small MCAP files into DIR as seeds for the MCAP fuzz target:
// a complete one (header, schema with the project IDL, channels, messages, summary, footer),
// the same cut inside a message, and one without the summary (a killed recorder).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "mcap/mcap.hpp"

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
  if (close) w.close();
  else w.flush();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: walk-mcap-fuzz-seed IDL_FILE DIR\n";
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
