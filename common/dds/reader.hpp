#pragma once
// Reader<T>: RAII DataReader of a generated topic type; samples go to a bounded mailbox.

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>

#include "common/dds/endpoint.hpp"
#include "common/dds/mailbox.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/types.hpp"

namespace walk::dds {

/// A received sample with its DDS timestamps.
template <class T>
struct Received {
  T data;
  SampleMeta meta;
};

/// Reads samples of T on `topic`. The DDS listener only moves each sample into a bounded queue
/// (capacity samples; the oldest is dropped when full) and a latest-value slot; the consumer
/// takes them. Not copyable or movable. The participant must outlive it.
template <class T>
class Reader : private detail::SampleSink {
 public:
  /// Setup-only. `kind` defaults to kindOfTopic(topic).
  Reader(Participant& participant, const std::string& topic, TopicKind kind, std::size_t capacity = 1024)
      : mailbox_(capacity, participant.options().spin_us),
        base_(participant, topic, MsgType<T>::kName, &MsgType<T>::make, false, kind, this) {}
  Reader(Participant& participant, const std::string& topic, std::size_t capacity = 1024)
      : Reader(participant, topic, kindOfTopic(topic), capacity) {}
  /// Setup-only. The profile of kindOfTopic(topic) with `qos` applied on top (e.g. a BEST_EFFORT
  /// VOLATILE reader that never holds a writer back: its writers do not wait for its acknowledgments).
  Reader(Participant& participant, const std::string& topic, const EndpointQosOverride& qos, std::size_t capacity)
      : mailbox_(capacity, participant.options().spin_us),
        base_(participant, topic, MsgType<T>::kName, &MsgType<T>::make, false, kindOfTopic(topic), this, qos) {}
  ~Reader() override = default;

  /// Pops the oldest queued sample; false if none. Loop-safe, non-blocking.
  bool take(T& out) {
    Received<T> r;
    if (!mailbox_.take(r)) return false;
    out = std::move(r.data);
    return true;
  }
  bool take(Received<T>& out) { return mailbox_.take(out); }

  /// Pops the oldest sample, waiting up to `timeout`; false on timeout. For lockstep loops.
  template <class Rep, class Period>
  bool waitForSample(T& out, std::chrono::duration<Rep, Period> timeout) {
    Received<T> r;
    if (!mailbox_.waitForSample(r, timeout)) return false;
    out = std::move(r.data);
    return true;
  }
  template <class Rep, class Period>
  bool waitForSample(Received<T>& out, std::chrono::duration<Rep, Period> timeout) {
    return mailbox_.waitForSample(out, timeout);
  }

  /// Waits until a sample is queued, without taking it.
  template <class Rep, class Period>
  bool waitFor(std::chrono::duration<Rep, Period> timeout) {
    return mailbox_.waitFor(timeout);
  }

  /// The last sample received, taken or not.
  std::optional<T> latest() const {
    auto r = mailbox_.latest();
    if (!r) return std::nullopt;
    return std::move(r->data);
  }

  std::size_t pending() const { return mailbox_.pending(); }
  std::uint64_t received() const { return mailbox_.received(); }
  /// Samples dropped because the queue was full.
  std::uint64_t dropped() const { return mailbox_.dropped(); }
  /// How long waitForSample polls before it sleeps [us] (the participant's spin_us).
  long spinMicroseconds() const { return mailbox_.spinMicroseconds(); }

  /// Number of matched writers now.
  int matched() const { return base_.matched(); }
  /// Matched writers whose liveliness is not lost: a writer that stopped asserting it for its
  /// lease (a dead or stopped process) no longer counts. Loop-safe.
  int aliveWriters() const { return base_.aliveWriters(); }
  /// Waits until at least `n` writers are matched; false on timeout.
  bool waitForWriters(int n, std::chrono::milliseconds timeout) const { return base_.waitForWriters(n, timeout); }
  /// Same as waitForWriters (the spelling of the design notes).
  bool wait_for_writers(int n, std::chrono::milliseconds timeout) const { return waitForWriters(n, timeout); }

  const std::string& topicName() const { return base_.topicName(); }

 private:
  void* scratch() override { return &scratch_; }
  void commit(const SampleMeta& meta) override {
    mailbox_.push(Received<T>{std::move(scratch_), meta});
    scratch_ = T();
  }

  Mailbox<Received<T>> mailbox_;
  T scratch_;
  detail::ReaderBase base_;  // last: destroyed first, so no callback sees a dead mailbox
};

}  // namespace walk::dds
