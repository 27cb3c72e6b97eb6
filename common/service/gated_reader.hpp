#pragma once
// GatedReader<T>: the reader of a control topic behind its flood gate (control_gate.hpp), for the
// services that take pushes and walk commands: what arrives enters the gate with its DDS reception
// time, a refusal that is news goes on system/status (degraded, "N <topic> samples refused ..."),
// and the settled samples come out in order.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/service/control_gate.hpp"

namespace walk::service {

template <class T>
class GatedReader {
 public:
  /// Setup-only. `status` must outlive it.
  GatedReader(dds::Participant& participant, const char* topic, std::size_t capacity, dds::StatusPublisher& status)
      : topic_(topic), reader_(participant, topic, capacity), status_(status) {}

  /// Takes what arrived into the gate and says a refusal that is news. Loop-safe.
  void poll() {
    dds::Received<T> r;
    while (reader_.take(r)) gate_.offer(std::move(r.data), arrivalTime(r.meta.reception_time_ns));
    if (floodNews(refused(), reported_)) status_.publishError(dds::status::kDegraded, floodMessage(reported_, topic_.c_str()));
  }
  /// The oldest settled sample, if any; call until nullopt.
  std::optional<T> release() { return gate_.release(gateClock()); }
  /// Refused by the gate or dropped by the reader's full queue.
  std::uint64_t refused() const { return gate_.counts().refused + reader_.dropped(); }

 private:
  std::string topic_;
  dds::Reader<T> reader_;
  dds::StatusPublisher& status_;
  ControlGate<T> gate_;
  std::uint64_t reported_ = 0;
};

}  // namespace walk::service
