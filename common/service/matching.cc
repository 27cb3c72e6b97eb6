#include "common/service/matching.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/dds/status_publisher.hpp"
#include "common/service/process.hpp"

namespace walk::service {

void FlowControl::afterWrite(const dds::detail::WriterBase& writer, std::uint64_t published) {
  if (!enabled_ || published % every_ != 0) return;
  const bool acked = writer.waitForAcknowledgments(std::chrono::milliseconds(timed_out_ ? 20 : 500));
  if (!acked && !timed_out_ && ++timeouts_ <= 3)
    std::fprintf(stderr,
                 "%s: flow control: not every reader of %s acknowledged within 0.5 s (one that died?); waiting "
                 "20 ms only until they do\n",
                 who_.c_str(), writer.topicName().c_str());
  timed_out_ = !acked;
}

void waitForPeers(const std::string& who, dds::Reader<msg::ServiceStatus>& status,
                  const std::vector<std::string>& require, double timeout_s,
                  const std::vector<const dds::detail::WriterBase*>& writers) {
  using namespace std::chrono;
  std::set<std::string> missing(require.begin(), require.end());
  const auto deadline = steady_clock::now() + duration<double>(timeout_s);
  while (!missing.empty()) {
    msg::ServiceStatus s;
    while (status.take(s)) {
      // Degraded is published only after ready (StatusPublisher), and may have replaced it.
      if (s.state() == dds::status::kReady || s.state() == dds::status::kRunning ||
          s.state() == dds::status::kDegraded)
        missing.erase(s.who());
      if (s.state() == dds::status::kFailed)
        throw std::runtime_error("peer " + s.who() + " failed before the start: " + s.last_error());
    }
    if (missing.empty()) break;
    if (stopRequested()) throw std::runtime_error("stopped while waiting for peers");
    if (steady_clock::now() > deadline) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      std::ostringstream os;
      os << "peers not ready after " << timeout_s << " s: " << list;
      throw std::runtime_error(os.str());
    }
    status.waitFor(milliseconds(50));
  }
  for (const auto* w : writers) {
    if (w->secure()) {
      requireMatchedReaders(who, *w, milliseconds(5000));
    } else if (!w->waitForDiscoveredReaders(milliseconds(5000))) {
      std::cerr << who << ": warning: '" << w->topicName() << "' matched " << w->matched() << " of "
                << w->discoveredRemoteReaders() << " discovered readers after 5 s; starting anyway" << std::endl;
    }
  }
}

bool requireMatchedReaders(const std::string& who, const dds::detail::WriterBase& writer,
                           std::chrono::milliseconds timeout) {
  (void)who;
  if (!writer.secure()) return writer.matched() >= writer.discoveredRemoteReaders();
  if (writer.waitForDiscoveredReaders(timeout)) return true;
  std::ostringstream os;
  os << "secure matching incomplete: '" << writer.topicName() << "' matched " << writer.matched() << " of "
     << writer.discoveredRemoteReaders() << " discovered readers after " << timeout.count() << " ms";
  throw std::runtime_error(os.str());
}

}  // namespace walk::service
