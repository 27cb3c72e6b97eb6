#include "common/dds/status_publisher.hpp"

#include <unistd.h>

#include <utility>

namespace walk::dds {

StatusPublisher::StatusPublisher(Participant& participant, std::string who)
    : writer_(participant, topics::kStatus, TopicKind::kStatus), who_(std::move(who)) {}

bool StatusPublisher::publish(const std::string& state, std::uint64_t tick, double time, double latency_us) {
  walk::msg::ServiceStatus s;
  s.who(who_);
  if (state == status::kReady || state == status::kRunning) served_ = true;
  s.state(state == status::kDegraded && !served_ ? std::string(status::kStarting) : state);
  s.last_error(last_error_);
  s.tick(tick);
  s.time(time);
  s.pid(static_cast<std::uint64_t>(getpid()));
  s.latency_us(latency_us);
  return writer_.write(s);
}

bool StatusPublisher::publishError(const std::string& state, const std::string& error, std::uint64_t tick,
                                   double time) {
  last_error_ = error;
  return publish(state, tick, time, 0.0);
}

}  // namespace walk::dds
