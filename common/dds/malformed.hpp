#pragma once
// Samples that arrived but could not be deserialized (a foreign or broken writer: a wrong size,
// garbage CDR), counted per type in this process. Fast DDS drops such a sample; our type support
// counts it first, and never lets a deserializer's exception reach the DDS listener thread.

#include <cstdint>

namespace walk::dds {

/// Malformed samples of the type named `type_name` (MsgType<T>::kName, e.g.
/// "walk::msg::ComState") refused in this process so far (readers and decodeCdr). Loop-safe.
std::uint64_t malformedSamples(const char* type_name);

}  // namespace walk::dds
