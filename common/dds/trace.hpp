#pragma once
// A diagnostic of lost samples: WALK_DDS_TRACE=TOPIC,... makes the endpoints of those topics print
// each match and unmatch (with the peer's GUID), each sample taken (writer GUID, sequence number),
// lost or rejected, and each write; `participants` in the list prints every participant
// discovered or gone. One line per event on stderr: "walk_dds trace <unix time s> <what>: ...".

#include <sstream>
#include <string>

namespace walk::dds::detail {

/// Whether `what` (a topic, or "participants") is in WALK_DDS_TRACE. Read once per process.
bool traced(const std::string& what);

/// Prints one trace line to stderr.
void trace(const std::string& what, const std::string& line);

/// Anything with operator<< (a GUID, an instance handle) as text.
template <class T>
std::string text(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace walk::dds::detail
