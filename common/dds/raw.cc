#include "common/dds/raw.hpp"

#include <algorithm>
#include <cstring>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace walk::dds {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace {

/// Pass-through type support: the sample is a std::vector<uint8_t> holding the serialized
/// payload, encapsulation header included.
class RawType : public fdds::TopicDataType {
 public:
  RawType(const std::string& name, bool keyed) {
    setName(name.c_str());
    m_typeSize = 4096;
    m_isGetKeyDefined = keyed;
  }

  bool serialize(void* data, frtps::SerializedPayload_t* payload) override {
    const auto& bytes = *static_cast<const std::vector<std::uint8_t>*>(data);
    if (bytes.size() < 4) return false;
    if (payload->max_size < bytes.size()) payload->reserve(static_cast<uint32_t>(bytes.size()));
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<uint32_t>(bytes.size());
    payload->encapsulation = bytes[1] == 0 ? CDR_BE : CDR_LE;
    return true;
  }

  bool deserialize(frtps::SerializedPayload_t* payload, void* data) override {
    auto& bytes = *static_cast<std::vector<std::uint8_t>*>(data);
    bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }

  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto size = static_cast<const std::vector<std::uint8_t>*>(data)->size();
    return [size]() { return static_cast<uint32_t>(size); };
  }

  void* createData() override { return new std::vector<std::uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<std::uint8_t>*>(data); }

  bool getKey(void*, frtps::InstanceHandle_t* handle, bool) override {
    // The key hash of a foreign type is unknown here; keyed readers get it as inline QoS.
    std::memset(handle->value, 0, sizeof(handle->value));
    return true;
  }
};

}  // namespace

std::optional<RawTopic> rawTopicFor(const std::vector<DiscoveredEndpoint>& endpoints, const std::string& topic) {
  std::optional<RawTopic> out;
  for (const auto& e : endpoints) {
    if (!e.is_writer || e.topic != topic) continue;
    if (!out) {
      out = RawTopic{e.topic, e.type_name, e.keyed, e.exclusive_ownership, e.reliable, e.transient_local, e.deadline_s};
      continue;
    }
    if (e.type_name != out->type_name) continue;
    out->reliable = out->reliable && e.reliable;
    out->transient_local = out->transient_local && e.transient_local;
    out->deadline_s = (out->deadline_s == 0.0 || e.deadline_s == 0.0) ? 0.0 : std::max(out->deadline_s, e.deadline_s);
  }
  return out;
}

RawReader::RawReader(Participant& participant, const RawTopic& topic, std::size_t capacity, int history_depth)
    : topic_(topic), mailbox_(capacity, participant.options().spin_us) {
  EndpointQosOverride ov;
  ov.set = true;
  ov.reliable = topic.reliable;
  ov.transient_local = topic.transient_local;
  ov.exclusive_ownership = topic.exclusive_ownership;
  ov.expects_inline_qos = topic.keyed;
  ov.history_depth = history_depth;
  ov.deadline_s = topic.deadline_s;
  const std::string name = topic.type_name;
  const bool keyed = topic.keyed;
  base_ = std::make_unique<detail::ReaderBase>(
      participant, topic.topic, topic.type_name, [name, keyed]() -> fdds::TopicDataType* { return new RawType(name, keyed); },
      true, TopicKind::kState, static_cast<detail::SampleSink*>(this), ov);
}

RawReader::~RawReader() { base_.reset(); }

void RawReader::commit(const SampleMeta& meta) {
  mailbox_.push(RawSample{std::move(scratch_), meta});
  scratch_.clear();
}

int RawReader::matched() const { return base_->matched(); }
bool RawReader::waitForWriters(int n, std::chrono::milliseconds timeout) const {
  return base_->waitForWriters(n, timeout);
}

RawWriter::RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
                     TopicKind kind)
    : base_(participant, topic, type_name, [type_name]() -> fdds::TopicDataType* { return new RawType(type_name, false); },
            true, kind) {}

namespace {
EndpointQosOverride writerOverride(const RawWriterOptions& o) {
  EndpointQosOverride ov;
  ov.set = true;
  ov.reliable = !o.best_effort;
  ov.transient_local = o.kind != TopicKind::kState;
  ov.exclusive_ownership = o.exclusive_ownership;
  ov.ownership_strength = o.ownership_strength;
  return ov;
}
}  // namespace

RawWriter::RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
                     const RawWriterOptions& o)
    : base_(participant, topic, type_name,
            [type_name, keyed = o.keyed]() -> fdds::TopicDataType* { return new RawType(type_name, keyed); }, true,
            o.kind, writerOverride(o)) {}

bool RawWriter::write(const std::vector<std::uint8_t>& payload) { return base_.write(&payload); }

}  // namespace walk::dds
