#pragma once
// Type-erased DataWriter / DataReader owners behind Writer<T>, Reader<T>, RawReader (internal).

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "common/dds/participant.hpp"
#include "common/dds/topics.hpp"

namespace walk::dds {

/// QoS adjustments on top of a profile, for raw readers that must match a discovered writer.
struct EndpointQosOverride {
  bool set = false;
  bool reliable = true;
  bool transient_local = false;
  bool exclusive_ownership = false;
  bool expects_inline_qos = false;  ///< readers only
  int ownership_strength = 0;       ///< writers with exclusive ownership only
  int history_depth = 0;            ///< 0 keeps the profile's
  /// Readers: DEADLINE period [s], 0 = none. Without one an exclusive-ownership reader never
  /// replaces an owner that stopped writing (a killed primary MPC: its standby's samples are lost).
  double deadline_s = 0.0;
  /// Writers: ownership strength to use instead of the profile's, kept even when `set` is false.
  int strength = -1;                ///< -1 keeps the profile's
};

/// Metadata of a received sample. Times in ns since the Unix epoch; -1 if unknown.
struct SampleMeta {
  std::int64_t source_time_ns = -1;
  std::int64_t reception_time_ns = -1;
};

namespace detail {

class WriterBase {
 public:
  WriterBase(Participant& participant, const std::string& topic, const std::string& type_name,
             const std::function<eprosima::fastdds::dds::TopicDataType*()>& make, bool raw,
             TopicKind kind, const EndpointQosOverride& qos_override = {});
  ~WriterBase();
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  bool write(const void* sample);
  int matched() const;
  bool waitForMatched(int n, std::chrono::milliseconds timeout) const;
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) const;
  int discoveredRemoteReaders() const;
  bool secure() const;
  bool waitForDiscoveredReaders(std::chrono::milliseconds timeout) const;
  const std::string& topicName() const { return topic_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string topic_;
};

/// Receives samples on the DDS listener thread: scratch() is where the next one is deserialized,
/// commit() hands it over. Implementations only move it into a mailbox.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void* scratch() = 0;
  virtual void commit(const SampleMeta& meta) = 0;
};

class ReaderBase {
 public:
  ReaderBase(Participant& participant, const std::string& topic, const std::string& type_name,
             const std::function<eprosima::fastdds::dds::TopicDataType*()>& make, bool raw,
             TopicKind kind, SampleSink* sink, const EndpointQosOverride& qos_override = {});
  ~ReaderBase();
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  int matched() const;
  /// Matched writers whose liveliness is not lost (DDS LIVELINESS_CHANGED alive_count).
  int aliveWriters() const;
  bool waitForWriters(int n, std::chrono::milliseconds timeout) const;
  /// Samples the reader's DDS history refused (SampleRejectedStatus: history or resource limits
  /// full) since it was created. Loop-safe.
  std::uint64_t rejected() const;
  const std::string& topicName() const { return topic_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string topic_;
};

}  // namespace detail
}  // namespace walk::dds
