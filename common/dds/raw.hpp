#pragma once
// Raw access to any topic: serialized payloads in and out, no compile-time type needed.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/endpoint.hpp"
#include "common/dds/mailbox.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/topics.hpp"

namespace walk::dds {

/// A serialized sample exactly as on the wire: CDR with its 4-byte encapsulation header.
struct RawSample {
  std::vector<std::uint8_t> payload;
  SampleMeta meta;  ///< source timestamp (writer clock) and reception time, ns since the epoch
};

/// What a raw reader must match: the topic, its type name and the writers' QoS kinds.
struct RawTopic {
  std::string topic;
  std::string type_name;
  bool keyed = false;
  bool exclusive_ownership = false;
  bool reliable = true;          ///< all writers RELIABLE (else the reader is BEST_EFFORT)
  bool transient_local = false;  ///< all writers TRANSIENT_LOCAL (else the reader is VOLATILE)
  /// The longest DEADLINE the writers offer [s], 0 if one offers none. An exclusive-ownership
  /// reader needs one to replace an owner that stopped (a killed primary MPC): it gets this one.
  double deadline_s = 0.0;
};

/// The RawTopic that matches every writer of `topic` (of its first type name) in `endpoints`:
/// the weakest reliability and durability among them. nullopt if no writer is known.
std::optional<RawTopic> rawTopicFor(const std::vector<DiscoveredEndpoint>& endpoints, const std::string& topic);

/// `t` read BEST_EFFORT and VOLATILE: a reader that never holds a writer back (lockstep flow
/// control and reliable repairs wait for reliable readers only) and asks for no kept history.
inline RawTopic passiveTopic(RawTopic t) {
  t.reliable = false;
  t.transient_local = false;
  return t;
}

/// Subscribes to any topic by name and type name with a pass-through type support that copies
/// the serialized payload. A participant that uses a type name raw cannot use it typed too.
/// Not copyable or movable; the participant must outlive it.
class RawReader : private detail::SampleSink {
 public:
  /// Setup-only.
  /// `history_depth`: samples the DDS reader holds before the mailbox takes them; a late
  /// joiner's replay of a longer writer history loses its oldest samples beyond it.
  RawReader(Participant& participant, const RawTopic& topic, std::size_t capacity = 20000, int history_depth = 1000);
  ~RawReader() override;

  /// Pops the oldest sample; false if none. Non-blocking.
  bool take(RawSample& out) { return mailbox_.take(out); }
  template <class Rep, class Period>
  bool waitForSample(RawSample& out, std::chrono::duration<Rep, Period> timeout) {
    return mailbox_.waitForSample(out, timeout);
  }
  std::size_t pending() const { return mailbox_.pending(); }
  std::uint64_t received() const { return mailbox_.received(); }
  std::uint64_t dropped() const { return mailbox_.dropped(); }
  /// Samples refused by the DDS history (see detail::ReaderBase::rejected). Loop-safe.
  std::uint64_t rejected() const { return base_->rejected(); }
  int matched() const;
  bool waitForWriters(int n, std::chrono::milliseconds timeout) const;
  const RawTopic& topic() const { return topic_; }

 private:
  void* scratch() override { return &scratch_; }
  void commit(const SampleMeta& meta) override;

  RawTopic topic_;
  Mailbox<RawSample> mailbox_;
  std::vector<std::uint8_t> scratch_;
  std::unique_ptr<detail::ReaderBase> base_;
};

/// QoS of a RawWriter beyond its profile, to stand in for foreign writers in tests.
struct RawWriterOptions {
  TopicKind kind = TopicKind::kState;
  bool keyed = false;                ///< WITH_KEY topic (all samples are one instance: the key is unknown)
  bool exclusive_ownership = false;
  int ownership_strength = 0;
  bool best_effort = false;
};

/// Publishes serialized payloads (encapsulation header included) under any type name, e.g. to
/// stand in for a foreign application. Not copyable or movable.
class RawWriter {
 public:
  RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
            TopicKind kind = TopicKind::kState);
  RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
            const RawWriterOptions& options);
  bool write(const std::vector<std::uint8_t>& payload);
  int matched() const { return base_.matched(); }
  bool waitForMatched(int n, std::chrono::milliseconds timeout) const { return base_.waitForMatched(n, timeout); }
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) const {
    return base_.waitForAcknowledgments(timeout);
  }

 private:
  detail::WriterBase base_;
};

}  // namespace walk::dds
