#include "common/dds/endpoint.hpp"

#include "common/dds/naming.hpp"
#include "common/dds/trace.hpp"

#include <chrono>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

namespace walk::dds::detail {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace {

template <class Pred>
bool pollUntil(Pred pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

eprosima::fastrtps::Duration_t toDuration(std::chrono::milliseconds ms) {
  const auto s = ms.count() / 1000;
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(s), static_cast<uint32_t>((ms.count() % 1000) * 1000000));
}

/// The participant's deadline of the exclusive-ownership streams (mpc/com_plan) in place of the
/// QoS file's (writers 50 ms, the controllers' readers 100 ms), one value for writers and readers
/// alike (walk-launch --realtime sets it: a hot standby then takes over after that much silence
/// of the primary) [s]; 0: the QoS file's.
double ownedDeadlineOverride(const Participant& participant) {
  return participant.options().owned_deadline_ms * 1e-3;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

struct WriterBase::Impl : public fdds::DataWriterListener {
  std::string topic;
  bool traced = false;  // WALK_DDS_TRACE names the topic: read once, write() is in the 1 kHz loops
  void on_publication_matched(fdds::DataWriter* w, const fdds::PublicationMatchedStatus& st) override {
    trace(topic, "writer " + text(w->guid()) + (st.current_count_change > 0 ? " matched reader " : " unmatched reader ") +
                     text(st.last_subscription_handle) + ", now " + std::to_string(st.current_count));
  }
  Participant* participant = nullptr;
  fdds::DataWriter* writer = nullptr;
};

WriterBase::WriterBase(Participant& participant, const std::string& topic, const std::string& type_name,
                       const std::function<fdds::TopicDataType*()>& make, bool raw, TopicKind kind,
                       const EndpointQosOverride& ov)
    : impl_(std::make_unique<Impl>()), topic_(topic) {
  impl_->participant = &participant;
  fdds::Topic* t = participant.topic(topic, type_name, make, raw);
  fdds::Publisher* pub = participant.publisher();
  fdds::DataWriterQos qos;
  const char* profile = writerProfile(kind);
  if (pub->get_datawriter_qos_from_profile(profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(std::string("walk_dds: data_writer profile '") + profile +
                             "' missing in the QoS file");
  }
  qos.endpoint().history_memory_policy = frtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  if (ov.set) {
    qos.reliability().kind = ov.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    qos.durability().kind = ov.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    qos.ownership().kind = ov.exclusive_ownership ? fdds::EXCLUSIVE_OWNERSHIP_QOS : fdds::SHARED_OWNERSHIP_QOS;
    qos.ownership_strength().value = static_cast<uint32_t>(ov.ownership_strength);
    if (ov.history_depth > 0) {
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = ov.history_depth;
    }
  }
  if (ov.strength >= 0) qos.ownership_strength().value = static_cast<uint32_t>(ov.strength);
  if (kind == TopicKind::kOwnedState && !ov.set)
    if (const double d = ownedDeadlineOverride(participant); d > 0.0) qos.deadline().period = eprosima::fastrtps::Duration_t(d);
  // ROS 2 readers are SHARED: a writer they must match cannot be EXCLUSIVE (no hot standby then).
  if (naming() == Naming::kRos2) qos.ownership().kind = fdds::SHARED_OWNERSHIP_QOS;
  impl_->topic = topic;
  impl_->traced = traced(topic);
  impl_->writer = pub->create_datawriter(t, qos, impl_->traced ? impl_.get() : nullptr,
                                         impl_->traced ? fdds::StatusMask::publication_matched() : fdds::StatusMask::none());
  if (impl_->writer == nullptr) {
    throw std::runtime_error("walk_dds: cannot create writer on '" + topic + "'");
  }
}

namespace {
// How long the writers of one process may wait, in all, at their deletion for their readers'
// acknowledgments: from the first deletion that waits on.
constexpr std::chrono::milliseconds kExitAckBudget{3000};
std::mutex g_exit_mutex;
std::optional<std::chrono::steady_clock::time_point> g_exit_deadline;
}  // namespace

WriterBase::~WriterBase() {
  if (impl_->writer == nullptr) return;
  // What a reliable writer wrote last may still be on its way to a slow reader (a recorder behind
  // on a loaded machine): deleting the writer would drop it. Wait for the acknowledgments first,
  // within the process's budget, so that a dead reader costs at most that once.
  if (impl_->writer->get_qos().reliability().kind == fdds::RELIABLE_RELIABILITY_QOS && matched() > 0) {
    std::chrono::milliseconds left{0};
    {
      std::lock_guard<std::mutex> lock(g_exit_mutex);
      const auto now = std::chrono::steady_clock::now();
      if (!g_exit_deadline) g_exit_deadline = now + kExitAckBudget;
      left = std::chrono::duration_cast<std::chrono::milliseconds>(*g_exit_deadline - now);
    }
    if (left.count() > 0) impl_->writer->wait_for_acknowledgments(toDuration(left));
  }
  impl_->participant->publisher()->delete_datawriter(impl_->writer);
}

bool WriterBase::write(const void* sample) {
  const bool ok = impl_->writer->write(const_cast<void*>(sample));
  if (impl_->traced) trace(topic_, "writer " + text(impl_->writer->guid()) + " wrote, " + (ok ? "ok" : "FAILED"));
  return ok;
}

int WriterBase::matched() const {
  fdds::PublicationMatchedStatus st;
  impl_->writer->get_publication_matched_status(st);
  return st.current_count;
}

bool WriterBase::waitForMatched(int n, std::chrono::milliseconds timeout) const {
  return pollUntil([&] { return matched() >= n; }, timeout);
}

int WriterBase::discoveredRemoteReaders() const {
  const std::string own = impl_->participant->guid();
  int n = 0;
  for (const auto& e : impl_->participant->endpoints()) {
    if (!e.is_writer && e.topic == topic_ && own.rfind(e.participant_guid, 0) != 0) ++n;
  }
  return n;
}

bool WriterBase::secure() const { return !impl_->participant->securityIdentity().empty(); }

bool WriterBase::waitForDiscoveredReaders(std::chrono::milliseconds timeout) const {
  return pollUntil([&] { return matched() >= discoveredRemoteReaders(); }, timeout);
}

bool WriterBase::waitForAcknowledgments(std::chrono::milliseconds timeout) const {
  return impl_->writer->wait_for_acknowledgments(toDuration(timeout)) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

// ---------------------------------------------------------------------------------------------

struct ReaderBase::Impl : public fdds::DataReaderListener {
  Participant* participant = nullptr;
  fdds::DataReader* reader = nullptr;
  SampleSink* sink = nullptr;

  std::string topic;
  bool traced = false;

  void on_subscription_matched(fdds::DataReader* r, const fdds::SubscriptionMatchedStatus& st) override {
    trace(topic, "reader " + text(r->guid()) + (st.current_count_change > 0 ? " matched writer " : " unmatched writer ") +
                     text(st.last_publication_handle) + ", now " + std::to_string(st.current_count));
  }
  void on_sample_lost(fdds::DataReader* r, const fdds::SampleLostStatus& st) override {
    trace(topic, "reader " + text(r->guid()) + " SAMPLE LOST, total " + std::to_string(st.total_count));
  }
  void on_sample_rejected(fdds::DataReader* r, const fdds::SampleRejectedStatus& st) override {
    trace(topic, "reader " + text(r->guid()) + " SAMPLE REJECTED, total " + std::to_string(st.total_count));
  }

  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(sink->scratch(), &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (traced)
        trace(topic, "reader " + text(r->guid()) + " took " + text(info.sample_identity.writer_guid()) + " #" +
                         std::to_string(info.sample_identity.sequence_number().to64long()) +
                         (info.valid_data ? "" : " (no data)"));
      if (!info.valid_data) continue;
      SampleMeta meta;
      meta.source_time_ns = info.source_timestamp.to_ns();
      meta.reception_time_ns = info.reception_timestamp.to_ns();
      sink->commit(meta);
    }
  }
};

ReaderBase::ReaderBase(Participant& participant, const std::string& topic, const std::string& type_name,
                       const std::function<fdds::TopicDataType*()>& make, bool raw, TopicKind kind,
                       SampleSink* sink, const EndpointQosOverride& ov)
    : impl_(std::make_unique<Impl>()), topic_(topic) {
  impl_->participant = &participant;
  impl_->sink = sink;
  fdds::Topic* t = participant.topic(topic, type_name, make, raw);
  fdds::Subscriber* sub = participant.subscriber();
  fdds::DataReaderQos qos;
  const char* profile = readerProfile(kind);
  if (sub->get_datareader_qos_from_profile(profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(std::string("walk_dds: data_reader profile '") + profile +
                             "' missing in the QoS file");
  }
  qos.endpoint().history_memory_policy = frtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  if (ov.set) {
    qos.reliability().kind = ov.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    qos.durability().kind = ov.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    qos.ownership().kind = ov.exclusive_ownership ? fdds::EXCLUSIVE_OWNERSHIP_QOS : fdds::SHARED_OWNERSHIP_QOS;
    qos.expects_inline_qos(ov.expects_inline_qos);
    if (ov.deadline_s > 0.0) {
      qos.deadline().period = eprosima::fastrtps::Duration_t(ov.deadline_s);
    } else {
      qos.deadline().period = eprosima::fastrtps::c_TimeInfinite;
    }
    if (ov.history_depth > 0) {
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = ov.history_depth;
    }
  }
  if (kind == TopicKind::kOwnedState && !ov.set)
    if (const double d = ownedDeadlineOverride(participant); d > 0.0) qos.deadline().period = eprosima::fastrtps::Duration_t(d);
  if (naming() == Naming::kRos2) qos.ownership().kind = fdds::SHARED_OWNERSHIP_QOS;
  impl_->topic = topic;
  impl_->traced = traced(topic);
  auto mask = fdds::StatusMask::data_available();
  if (impl_->traced) mask << fdds::StatusMask::subscription_matched() << fdds::StatusMask::sample_lost() << fdds::StatusMask::sample_rejected();
  impl_->reader = sub->create_datareader(t, qos, impl_.get(), mask);
  if (impl_->reader == nullptr) {
    throw std::runtime_error("walk_dds: cannot create reader on '" + topic + "' (type '" + type_name + "')");
  }
}

ReaderBase::~ReaderBase() {
  if (impl_->reader != nullptr) {
    impl_->reader->set_listener(nullptr);
    impl_->participant->subscriber()->delete_datareader(impl_->reader);
  }
}

int ReaderBase::matched() const {
  fdds::SubscriptionMatchedStatus st;
  impl_->reader->get_subscription_matched_status(st);
  return st.current_count;
}

std::uint64_t ReaderBase::rejected() const {
  fdds::SampleRejectedStatus st;
  impl_->reader->get_sample_rejected_status(st);
  return static_cast<std::uint64_t>(st.total_count);
}

int ReaderBase::aliveWriters() const {
  fdds::LivelinessChangedStatus st;
  impl_->reader->get_liveliness_changed_status(st);
  return st.alive_count;
}

bool ReaderBase::waitForWriters(int n, std::chrono::milliseconds timeout) const {
  return pollUntil([&] { return matched() >= n; }, timeout);
}

}  // namespace walk::dds::detail
