#pragma once
// Publishes a service's walk::msg::ServiceStatus on system/status.

#include <cstdint>
#include <string>

#include "common/dds/participant.hpp"
#include "common/dds/writer.hpp"

namespace walk::dds {

/// States of ServiceStatus::state.
namespace status {
inline constexpr const char* kStarting = "starting";
inline constexpr const char* kReady = "ready";
inline constexpr const char* kRunning = "running";
inline constexpr const char* kDegraded = "degraded";
inline constexpr const char* kDone = "done";
inline constexpr const char* kFailed = "failed";
}  // namespace status

/// One service's status writer (TRANSIENT_LOCAL, KEEP_LAST 1: late joiners see the latest).
/// Fills who and pid; keeps the last error until a new one is given.
///
/// The states go starting -> ready -> running | degraded -> done | failed: "degraded" is never
/// published before "ready" (a degraded before it goes out as "starting", with its last_error),
/// so a reader that sees only the latest sample (KEEP_LAST 1, a late match) may take
/// "degraded" for "ready and serving": a service that said ready and, a moment later, degraded
/// (walk-mpc counting a flood of malformed samples from before its start) otherwise replaced
/// its "ready" before its peers had it, and they waited for it until their startup timeout.
class StatusPublisher {
 public:
  /// Setup-only.
  StatusPublisher(Participant& participant, std::string who);

  /// Publishes state (one of status::k*), tick, time [s], latency [us]. Loop-safe.
  bool publish(const std::string& state, std::uint64_t tick = 0, double time = 0.0, double latency_us = 0.0);
  /// Records `error` as last_error and publishes `state` (degraded or failed).
  bool publishError(const std::string& state, const std::string& error, std::uint64_t tick = 0,
                    double time = 0.0);

  Writer<walk::msg::ServiceStatus>& writer() { return writer_; }

 private:
  Writer<walk::msg::ServiceStatus> writer_;
  std::string who_;
  std::string last_error_;
  bool served_ = false;  ///< ready or running published
};

}  // namespace walk::dds
