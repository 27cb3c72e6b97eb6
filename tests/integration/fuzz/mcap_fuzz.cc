// libFuzzer target: the MCAP reader on arbitrary bytes. It may only refuse the bytes with a
// McapError; a file cut short reads as truncated. Anything else (another exception, a crash, a
// sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "common/mcap/mcap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  try {
    const walk::mcap::McapFile f = walk::mcap::readMcapBytes(bytes, "fuzz");
    // What it reports must be consistent with the input.
    if (f.valid_bytes > size) {
      std::fprintf(stderr, "valid_bytes %llu beyond the input size %zu\n",
                   static_cast<unsigned long long>(f.valid_bytes), size);
      std::abort();
    }
    std::size_t payload = 0;
    for (const auto& m : f.messages) payload += m.data.size();
    if (payload > size) {
      std::fprintf(stderr, "%zu message bytes out of a %zu byte input\n", payload, size);
      std::abort();
    }
  } catch (const walk::mcap::McapError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "readMcapBytes threw something other than McapError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
