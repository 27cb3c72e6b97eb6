#pragma once
// Between processes: waiting for the peers before tick 0, secure matching, and the lockstep flow
// control that keeps a slow reader (the recorder) within the writers' history.

#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/dds/reader.hpp"
#include "common/dds/writer.hpp"
#include "walk_types.h"

namespace walk::service {

/// With DDS Security on, makes sure `writer` reaches every remote reader of its topic that
/// discovery has announced: a reader's side may report the match before the writer's side does
/// (each side finishes its own token exchange), and Fast DDS 2.9.1 occasionally never finishes
/// one. Waits up to `timeout`, then throws std::runtime_error "secure matching incomplete: ..."
/// naming the topic and the counts (walk-launch --secure restarts a run that fails so before the
/// walk got going). Without security it does not wait (an unsecured late match is repaired by
/// the reliable protocol) and returns whether every discovered reader is matched now. `who` is
/// the service, for messages.
bool requireMatchedReaders(const std::string& who, const dds::detail::WriterBase& writer,
                           std::chrono::milliseconds timeout);

/// Lockstep flow control of one writer: every `every` samples, wait until every reader has
/// acknowledged everything written, so no reader (the recorder) falls further behind than the
/// writers' history. A reader that died (SIGKILL) stays matched until discovery drops it (its
/// lease, 20 s) and never acknowledges: after one wait timed out (0.5 s) the next ones wait 20 ms
/// only, until one succeeds again; the first few timeouts are logged. Off: no waits (real time).
class FlowControl {
 public:
  FlowControl(std::string who, std::uint64_t every) : who_(std::move(who)), every_(every) {}
  void setEnabled(bool on) { enabled_ = on; }
  /// After the `published`-th sample was written on `writer`. Loop-safe (waits only every
  /// `every` samples; logs only on a timeout).
  void afterWrite(const dds::detail::WriterBase& writer, std::uint64_t published);

 private:
  std::string who_;
  std::uint64_t every_;
  bool enabled_ = true;
  bool timed_out_ = false;  ///< the last wait timed out
  int timeouts_ = 0;        ///< 0.5 s waits that timed out
};

/// Before tick 0 of a plant: waits until every service of `require` said ready (or running, or
/// degraded, which StatusPublisher publishes only after ready) on
/// `status`, then requireMatchedReaders(5 s) for each writer of `writers`. Throws
/// std::runtime_error if a peer reports failed, a stop is requested, or `require` is not ready
/// within `timeout_s`, naming the missing services.
void waitForPeers(const std::string& who, dds::Reader<msg::ServiceStatus>& status,
                  const std::vector<std::string>& require, double timeout_s,
                  const std::vector<const dds::detail::WriterBase*>& writers);

}  // namespace walk::service
