#include "dds/types.hpp"

#include <memory>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <foxglove_typesPubSubTypes.h>
#include <walk_typesPubSubTypes.h>

namespace walk::dds {

#define WALK_DDS_DEFINE_MSG(T)                                                  \
  eprosima::fastdds::dds::TopicDataType* MsgType<walk::msg::T>::make() {        \
    return new walk::msg::T##PubSubType();                                      \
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
WALK_DDS_DEFINE_MSG(Perturbation)
WALK_DDS_DEFINE_MSG(WalkCommand)
WALK_DDS_DEFINE_MSG(ServiceStatus)
#undef WALK_DDS_DEFINE_MSG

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
