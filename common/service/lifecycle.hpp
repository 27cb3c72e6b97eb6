#pragma once
// The one lifecycle of a service process on system/status (DESIGN.md, "Topics"): starting (the
// StatusPublisher's first sample), ready once its peers are there, running in its loop, done
// after a stop, or failed with the reason when anything throws. walk-launch and the plants read
// these states; a service that dies without saying failed is found by its exit instead.

#include <chrono>
#include <functional>
#include <string>

#include "common/dds/status_publisher.hpp"

namespace walk::service {

/// Runs `body`; if it throws, publishes failed with the exception's message (waiting up to
/// `ack` for the readers to have it), then rethrows (runMain turns it into the exit code).
void publishFailure(dds::StatusPublisher& status, const std::function<void()>& body,
                    std::chrono::milliseconds ack = std::chrono::milliseconds(300));

/// A service's loop, for runService.
struct ServiceLoop {
  /// Waits for the peers the service needs before it is ready; false after the startup timeout.
  /// Empty: nothing to wait for.
  std::function<bool()> wait_for_peers;
  /// The failure when wait_for_peers returned false (published as failed and thrown).
  std::string missing_peers;
  /// One pass of the loop: a bounded wait for samples and their handling.
  std::function<void()> step;
  /// After the loop, before done: the service's summary on stderr. Optional.
  std::function<void()> on_done;
};

/// wait_for_peers, ready, step until a stop is requested, on_done, done; all inside
/// publishFailure, so every way out of it is a state on system/status.
void runService(dds::StatusPublisher& status, const ServiceLoop& loop);

}  // namespace walk::service
