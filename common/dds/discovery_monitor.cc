#include "common/dds/discovery_monitor.hpp"

#include <map>
#include <utility>

namespace walk::dds {

std::vector<TopicSummary> DiscoveryMonitor::topics() const {
  std::map<std::pair<std::string, std::string>, TopicSummary> rows;
  for (const auto& e : participant_.endpoints()) {
    auto& row = rows[{e.topic, e.type_name}];
    row.topic = e.topic;
    row.type_name = e.type_name;
    (e.is_writer ? row.writers : row.readers) += 1;
  }
  std::vector<TopicSummary> out;
  for (auto& [k, v] : rows) out.push_back(std::move(v));
  return out;
}

bool DiscoveryMonitor::waitForTopic(const std::string& topic, int min_writers, int min_readers,
                                    std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint64_t gen = participant_.discoveryGeneration();
  while (true) {
    int w = 0;
    int r = 0;
    for (const auto& t : topics()) {
      if (t.topic == topic) {
        w += t.writers;
        r += t.readers;
      }
    }
    if (w >= min_writers && r >= min_readers) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    gen = participant_.waitDiscoveryChange(
        gen, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now));
  }
}

}  // namespace walk::dds
