#pragma once
// Writer<T>: RAII DataWriter of a generated topic type with the QoS profile of its topic kind.

#include <chrono>
#include <string>

#include "common/dds/endpoint.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/types.hpp"

namespace walk::dds {

/// Writes samples of T (a walk::msg type) on `topic`. Not copyable or movable; hold it by value
/// or unique_ptr. The participant must outlive it.
template <class T>
class Writer {
 public:
  /// Setup-only. `kind` defaults to the kind of our topic name (kindOfTopic()).
  Writer(Participant& participant, const std::string& topic, TopicKind kind)
      : base_(participant, topic, MsgType<T>::kName, &MsgType<T>::make, false, kind) {}
  Writer(Participant& participant, const std::string& topic)
      : Writer(participant, topic, kindOfTopic(topic)) {}
  /// Setup-only. An exclusive-ownership stream (kOwnedState) written with `strength`: among live
  /// writers the strongest one's samples are delivered.
  Writer(Participant& participant, const std::string& topic, int strength)
      : base_(participant, topic, MsgType<T>::kName, &MsgType<T>::make, false, kindOfTopic(topic),
              strengthOverride(strength)) {}

  /// Setup-only. The profile of kindOfTopic(topic) with `qos` applied on top (e.g. a shorter
  /// history for large samples).
  Writer(Participant& participant, const std::string& topic, const EndpointQosOverride& qos)
      : base_(participant, topic, MsgType<T>::kName, &MsgType<T>::make, false, kindOfTopic(topic), qos) {}

  /// Publishes one sample. Loop-safe (may block briefly on a full reliable history).
  bool write(const T& sample) { return base_.write(&sample); }

  /// Number of matched readers now.
  int matched() const { return base_.matched(); }
  /// Waits until at least `n` readers are matched; false on timeout.
  bool waitForMatched(int n, std::chrono::milliseconds timeout) const {
    return base_.waitForMatched(n, timeout);
  }
  /// Waits until every matched reliable reader acknowledged every sample written.
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) const {
    return base_.waitForAcknowledgments(timeout);
  }
  /// Remote readers of this topic that discovery has announced (matched or not yet).
  int discoveredRemoteReaders() const { return base_.discoveredRemoteReaders(); }
  /// Waits until this writer has matched every remote reader of its topic that discovery has
  /// announced. A reader's side may report the match before the writer's side does (with DDS
  /// Security each side completes its own token exchange), so a reader that is "ready" is not yet
  /// reached by every sample; call this before the first sample that must not be missed.
  bool waitForDiscoveredReaders(std::chrono::milliseconds timeout) const {
    return base_.waitForDiscoveredReaders(timeout);
  }
  /// Same as waitForMatched (the spelling of the design notes).
  bool wait_for_matched(int n, std::chrono::milliseconds timeout) const { return waitForMatched(n, timeout); }

  const std::string& topicName() const { return base_.topicName(); }

  /// The untyped writer (for helpers that take writers of any type).
  const detail::WriterBase& base() const { return base_; }

 private:
  static EndpointQosOverride strengthOverride(int strength) {
    EndpointQosOverride o;
    o.strength = strength;
    return o;
  }
  detail::WriterBase base_;
};

}  // namespace walk::dds
