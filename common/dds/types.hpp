#pragma once
// Compile-time link between the generated topic types (walk_types.idl) and their Fast DDS
// type support, and CDR encode/decode of single samples. Users see no Fast DDS header here.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <foxglove_types.h>
#include <walk_types.h>

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace walk::dds {

/// MsgType<T>::kName is the DDS type name ("walk::msg::PlantState"); make() returns a new
/// Fast DDS TopicDataType for T, owned by the caller (internal to walk_dds).
template <class T>
struct MsgType;

#define WALK_DDS_DECLARE_MSG(T)                                       \
  template <>                                                         \
  struct MsgType<walk::msg::T> {                                      \
    static constexpr const char* kName = "walk::msg::" #T;            \
    static eprosima::fastdds::dds::TopicDataType* make();             \
  };
WALK_DDS_DECLARE_MSG(Vec3)
WALK_DDS_DECLARE_MSG(Quat)
WALK_DDS_DECLARE_MSG(Wrench)
WALK_DDS_DECLARE_MSG(PlantState)
WALK_DDS_DECLARE_MSG(GroundTruth)
WALK_DDS_DECLARE_MSG(ComState)
WALK_DDS_DECLARE_MSG(Footstep)
WALK_DDS_DECLARE_MSG(SupportPhase)
WALK_DDS_DECLARE_MSG(FootstepPlan)
WALK_DDS_DECLARE_MSG(HorizonSample)
WALK_DDS_DECLARE_MSG(ComPlan)
WALK_DDS_DECLARE_MSG(JointCommand)
WALK_DDS_DECLARE_MSG(WbcDiagnostics)
WALK_DDS_DECLARE_MSG(Perturbation)
WALK_DDS_DECLARE_MSG(WalkCommand)
WALK_DDS_DECLARE_MSG(ServiceStatus)
#undef WALK_DDS_DECLARE_MSG

// Foxglove's visualization types (idl/foxglove_types.idl), published by walk-viz.
#define WALK_DDS_DECLARE_FOXGLOVE_MSG(T)                              \
  template <>                                                         \
  struct MsgType<foxglove::T> {                                       \
    static constexpr const char* kName = "foxglove::" #T;             \
    static eprosima::fastdds::dds::TopicDataType* make();             \
  };
WALK_DDS_DECLARE_FOXGLOVE_MSG(SceneUpdate)
WALK_DDS_DECLARE_FOXGLOVE_MSG(FrameTransforms)
#undef WALK_DDS_DECLARE_FOXGLOVE_MSG

namespace detail {
using MakeType = eprosima::fastdds::dds::TopicDataType* (*)();
bool decodeCdr(MakeType make, const std::uint8_t* data, std::size_t size, void* out);
bool encodeCdr(MakeType make, const void* sample, std::vector<std::uint8_t>& out);
}  // namespace detail

/// Decodes one serialized sample (CDR with its 4-byte encapsulation header, as on the wire and
/// in MCAP) into `out`. Returns false if the bytes do not decode as T. Setup/tools only.
template <class T>
bool decodeCdr(const std::uint8_t* data, std::size_t size, T& out) {
  return detail::decodeCdr(&MsgType<T>::make, data, size, &out);
}
template <class T>
bool decodeCdr(const std::vector<std::uint8_t>& bytes, T& out) {
  return decodeCdr(bytes.data(), bytes.size(), out);
}

/// Serializes `sample` as Fast DDS would send it (encapsulation header included).
template <class T>
std::vector<std::uint8_t> encodeCdr(const T& sample) {
  std::vector<std::uint8_t> out;
  detail::encodeCdr(&MsgType<T>::make, &sample, out);
  return out;
}

}  // namespace walk::dds
