#pragma once
// What is on the domain: topics, type names, writer and reader counts, from discovery.

#include <chrono>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"

namespace walk::dds {

/// One (topic, type name) pair seen on the domain with its remote endpoint counts.
struct TopicSummary {
  std::string topic;
  std::string type_name;
  int writers = 0;
  int readers = 0;
};

/// A view of a participant's discovery data (filled by the participant's listener, installed
/// with StatusMask::none() so readers keep their on_data_available). Counts only endpoints of
/// other participants. Thread-safe; all calls are cheap snapshots.
class DiscoveryMonitor {
 public:
  explicit DiscoveryMonitor(const Participant& participant) : participant_(participant) {}

  /// Topics sorted by name, one row per (topic, type name).
  std::vector<TopicSummary> topics() const;
  std::vector<DiscoveredEndpoint> endpoints() const { return participant_.endpoints(); }
  std::vector<DiscoveredParticipant> participants() const { return participant_.participants(); }
  /// Waits until `topic` has at least `min_writers` writers and `min_readers` readers.
  bool waitForTopic(const std::string& topic, int min_writers, int min_readers,
                    std::chrono::milliseconds timeout) const;

 private:
  const Participant& participant_;
};

}  // namespace walk::dds
