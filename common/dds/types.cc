#include "common/dds/types.hpp"

#include "common/dds/malformed.hpp"

#include <atomic>
#include <cstring>
#include <memory>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <foxglove_typesPubSubTypes.h>
#include <walk_typesPubSubTypes.h>

namespace walk::dds {

namespace {

// The generated type support with its failures counted: a payload that does not deserialize is
// refused (false, Fast DDS drops it) whatever the generated code throws.
template <class PubSubType>
class Counted final : public PubSubType {
 public:
  explicit Counted(std::atomic<std::uint64_t>* failures) : failures_(failures) {}
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, data);
    } catch (...) {
      ok = false;
    }
    if (!ok) failures_->fetch_add(1, std::memory_order_relaxed);
    return ok;
  }

 private:
  std::atomic<std::uint64_t>* failures_;
};

}  // namespace

#define WALK_DDS_DEFINE_MSG(T)                                                  \
  static std::atomic<std::uint64_t> malformed_##T{0};                           \
  eprosima::fastdds::dds::TopicDataType* MsgType<walk::msg::T>::make() {        \
    return new Counted<walk::msg::T##PubSubType>(&malformed_##T);               \
  }
WALK_DDS_DEFINE_MSG(Vec3)
WALK_DDS_DEFINE_MSG(Quat)
WALK_DDS_DEFINE_MSG(Wrench)
WALK_DDS_DEFINE_MSG(PlantState)
WALK_DDS_DEFINE_MSG(GroundTruth)
WALK_DDS_DEFINE_MSG(ComState)
WALK_DDS_DEFINE_MSG(Footstep)
WALK_DDS_DEFINE_MSG(SupportPhase)
WALK_DDS_DEFINE_MSG(FootstepPlan)
WALK_DDS_DEFINE_MSG(HorizonSample)
WALK_DDS_DEFINE_MSG(ComPlan)
WALK_DDS_DEFINE_MSG(JointCommand)
WALK_DDS_DEFINE_MSG(WbcDiagnostics)
WALK_DDS_DEFINE_MSG(Perturbation)
WALK_DDS_DEFINE_MSG(WalkCommand)
WALK_DDS_DEFINE_MSG(ServiceStatus)
#undef WALK_DDS_DEFINE_MSG

std::uint64_t malformedSamples(const char* type_name) {
#define WALK_DDS_COUNT(T) \
  if (std::strcmp(type_name, MsgType<walk::msg::T>::kName) == 0) return malformed_##T.load(std::memory_order_relaxed);
  WALK_DDS_COUNT(PlantState)
  WALK_DDS_COUNT(GroundTruth)
  WALK_DDS_COUNT(ComState)
  WALK_DDS_COUNT(FootstepPlan)
  WALK_DDS_COUNT(ComPlan)
  WALK_DDS_COUNT(JointCommand)
  WALK_DDS_COUNT(WbcDiagnostics)
  WALK_DDS_COUNT(Perturbation)
  WALK_DDS_COUNT(WalkCommand)
  WALK_DDS_COUNT(ServiceStatus)
#undef WALK_DDS_COUNT
  return 0;
}

eprosima::fastdds::dds::TopicDataType* MsgType<foxglove::SceneUpdate>::make() {
  return new foxglove::SceneUpdatePubSubType();
}
eprosima::fastdds::dds::TopicDataType* MsgType<foxglove::FrameTransforms>::make() {
  return new foxglove::FrameTransformsPubSubType();
}

namespace detail {

bool decodeCdr(MakeType make, const std::uint8_t* data, std::size_t size, void* out) {
  if (data == nullptr || size < 4) return false;
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(make());
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  std::copy(data, data + size, payload.data);
  payload.length = static_cast<uint32_t>(size);
  try {
    return type->deserialize(&payload, out);
  } catch (...) {
    return false;
  }
}

bool encodeCdr(MakeType make, const void* sample, std::vector<std::uint8_t>& out) {
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(make());
  const uint32_t max_size = type->getSerializedSizeProvider(const_cast<void*>(sample))();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(max_size);
  if (!type->serialize(const_cast<void*>(sample), &payload)) return false;
  out.assign(payload.data, payload.data + payload.length);
  return true;
}

}  // namespace detail
}  // namespace walk::dds
