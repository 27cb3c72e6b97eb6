#include "common/dds/msg_json.hpp"

#include <algorithm>
#include <functional>
#include <map>

#include "common/dds/types.hpp"
#include "walk_idl_text.hpp"

namespace walk::msg {

using nlohmann::json;

void to_json(json& j, const Vec3& v) { j = json{{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
void to_json(json& j, const Quat& v) { j = json{{"w", v.w()}, {"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
void to_json(json& j, const Wrench& v) { j = json{{"force", v.force()}, {"torque", v.torque()}}; }

void to_json(json& j, const PlantState& v) {
  j = json{{"tick", v.tick()},
           {"time", v.time()},
           {"joint_names", v.joint_names()},
           {"q", v.q()},
           {"qd", v.qd()},
           {"imu_orientation", v.imu_orientation()},
           {"imu_angular_velocity", v.imu_angular_velocity()},
           {"imu_linear_acceleration", v.imu_linear_acceleration()},
           {"ankle_left", v.ankle_left()},
           {"ankle_right", v.ankle_right()},
           {"ankle_left_position", v.ankle_left_position()},
           {"ankle_right_position", v.ankle_right_position()}};
}

void to_json(json& j, const GroundTruth& v) {
  j = json{{"tick", v.tick()},
           {"time", v.time()},
           {"base_position", v.base_position()},
           {"base_orientation", v.base_orientation()},
           {"base_linear_velocity", v.base_linear_velocity()},
           {"base_angular_velocity", v.base_angular_velocity()},
           {"com_position", v.com_position()},
           {"com_velocity", v.com_velocity()},
           {"cop", v.cop()},
           {"normal_force", v.normal_force()},
           {"normal_force_left", v.normal_force_left()},
           {"normal_force_right", v.normal_force_right()},
           {"fall", v.fall()},
           {"trunk_tilt", v.trunk_tilt()}};
}

void to_json(json& j, const ComState& v) {
  j = json{{"tick", v.tick()},
           {"time", v.time()},
           {"com_position", v.com_position()},
           {"com_velocity", v.com_velocity()},
           {"com_acceleration", v.com_acceleration()},
           {"cop", v.cop()},
           {"stance", v.stance()},
           {"quality", v.quality()}};
}

void to_json(json& j, const Footstep& v) {
  j = json{{"side", v.side()},
           {"position", v.position()},
           {"yaw", v.yaw()},
           {"liftoff_time", v.liftoff_time()},
           {"touchdown_time", v.touchdown_time()}};
}

void to_json(json& j, const SupportPhase& v) {
  j = json{{"t_start", v.t_start()}, {"t_end", v.t_end()}, {"stance", v.stance()}, {"x_min", v.x_min()},
           {"x_max", v.x_max()},     {"y_min", v.y_min()}, {"y_max", v.y_max()}};
}

void to_json(json& j, const FootstepPlan& v) {
  j = json{{"tick", v.tick()},
           {"plan_id", v.plan_id()},
           {"foot_length", v.foot_length()},
           {"foot_width", v.foot_width()},
           {"initial_left", v.initial_left()},
           {"initial_right", v.initial_right()},
           {"footsteps", v.footsteps()},
           {"phases", v.phases()}};
}

void to_json(json& j, const HorizonSample& v) {
  j = json{{"t", v.t()},
           {"com_position", v.com_position()},
           {"com_velocity", v.com_velocity()},
           {"com_acceleration", v.com_acceleration()},
           {"cop_x", v.cop_x()},
           {"cop_y", v.cop_y()}};
}

void to_json(json& j, const ComPlan& v) {
  j = json{{"tick", v.tick()},
           {"time", v.time()},
           {"scheme", v.scheme()},
           {"status", v.status()},
           {"solve_time_us", v.solve_time_us()},
           {"iterations", v.iterations()},
           {"active_constraints", v.active_constraints()},
           {"jerk", v.jerk()},
           {"next_com_position", v.next_com_position()},
           {"next_com_velocity", v.next_com_velocity()},
           {"next_com_acceleration", v.next_com_acceleration()},
           {"control_period", v.control_period()},
           {"horizon", v.horizon()},
           {"footstep_plan_id", v.footstep_plan_id()},
           {"footsteps", v.footsteps()}};
}

void to_json(json& j, const JointCommand& v) {
  j = json{{"tick", v.tick()},
           {"time", v.time()},
           {"joint_names", v.joint_names()},
           {"q_ref", v.q_ref()},
           {"qd_ref", v.qd_ref()},
           {"tau_ff", v.tau_ff()},
           {"hold", v.hold()}};
}

void to_json(json& j, const WbcDiagnostics& v) {
  j = json{{"tick", v.tick()},
           {"time", v.time()},
           {"model_cop", v.model_cop()},
           {"model_lipm_cop", v.model_lipm_cop()},
           {"model_cop_uncorrected", v.model_cop_uncorrected()},
           {"com_correction", v.com_correction()}};
}

void to_json(json& j, const Perturbation& v) {
  j = json{{"id", v.id()},
           {"time", v.time()},
           {"body", v.body()},
           {"point", v.point()},
           {"direction", v.direction()},
           {"model", v.model()},
           {"mass", v.mass()},
           {"mass_fraction", v.mass_fraction()},
           {"drop_height", v.drop_height()},
           {"impulse", v.impulse()},
           {"duration", v.duration()}};
}

void to_json(json& j, const WalkCommand& v) {
  j = json{{"id", v.id()},
           {"start", v.start()},
           {"steps", v.steps()},
           {"step_length", v.step_length()},
           {"step_width", v.step_width()},
           {"single_support", v.single_support()},
           {"double_support", v.double_support()},
           {"start_time", v.start_time()},
           {"end_time", v.end_time()},
           {"first_side", v.first_side()}};
}

void to_json(json& j, const ServiceStatus& v) {
  j = json{{"who", v.who()},   {"state", v.state()}, {"last_error", v.last_error()}, {"tick", v.tick()},
           {"time", v.time()}, {"pid", v.pid()},     {"latency_us", v.latency_us()}};
}

}  // namespace walk::msg

namespace foxglove {

using nlohmann::json;

void to_json(json& j, const Time& v) { j = json{{"sec", v.sec()}, {"nsec", v.nsec()}}; }
void to_json(json& j, const Duration& v) { j = json{{"sec", v.sec()}, {"nsec", v.nsec()}}; }
void to_json(json& j, const Vector3& v) { j = json{{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
void to_json(json& j, const Point3& v) { j = json{{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
void to_json(json& j, const Quaternion& v) { j = json{{"x", v.x()}, {"y", v.y()}, {"z", v.z()}, {"w", v.w()}}; }
void to_json(json& j, const Color& v) { j = json{{"r", v.r()}, {"g", v.g()}, {"b", v.b()}, {"a", v.a()}}; }
void to_json(json& j, const Pose& v) { j = json{{"position", v.position()}, {"orientation", v.orientation()}}; }
void to_json(json& j, const KeyValuePair& v) { j = json{{"key", v.key()}, {"value", v.value()}}; }

void to_json(json& j, const ArrowPrimitive& v) {
  j = json{{"pose", v.pose()},
           {"shaft_length", v.shaft_length()},
           {"shaft_diameter", v.shaft_diameter()},
           {"head_length", v.head_length()},
           {"head_diameter", v.head_diameter()},
           {"color", v.color()}};
}
void to_json(json& j, const CubePrimitive& v) { j = json{{"pose", v.pose()}, {"size", v.size()}, {"color", v.color()}}; }
void to_json(json& j, const SpherePrimitive& v) {
  j = json{{"pose", v.pose()}, {"size", v.size()}, {"color", v.color()}};
}
void to_json(json& j, const CylinderPrimitive& v) {
  j = json{{"pose", v.pose()},
           {"size", v.size()},
           {"bottom_scale", v.bottom_scale()},
           {"top_scale", v.top_scale()},
           {"color", v.color()}};
}
void to_json(json& j, const LinePrimitive& v) {
  j = json{{"type", static_cast<int>(v.type())},
           {"pose", v.pose()},
           {"thickness", v.thickness()},
           {"scale_invariant", v.scale_invariant()},
           {"points", v.points()},
           {"color", v.color()},
           {"colors", v.colors()},
           {"indices", v.indices()}};
}
void to_json(json& j, const TriangleListPrimitive& v) {
  j = json{{"pose", v.pose()},
           {"points", v.points()},
           {"color", v.color()},
           {"colors", v.colors()},
           {"indices", v.indices()}};
}
void to_json(json& j, const TextPrimitive& v) {
  j = json{{"pose", v.pose()},
           {"billboard", v.billboard()},
           {"font_size", v.font_size()},
           {"scale_invariant", v.scale_invariant()},
           {"color", v.color()},
           {"text", v.text()}};
}
void to_json(json& j, const ModelPrimitive& v) {
  j = json{{"pose", v.pose()},
           {"scale", v.scale()},
           {"color", v.color()},
           {"override_color", v.override_color()},
           {"url", v.url()},
           {"media_type", v.media_type()},
           {"data", v.data()}};
}
void to_json(json& j, const SceneEntityDeletion& v) {
  j = json{{"timestamp", v.timestamp()}, {"type", static_cast<int>(v.type())}, {"id", v.id()}};
}
void to_json(json& j, const SceneEntity& v) {
  j = json{{"timestamp", v.timestamp()},
           {"frame_id", v.frame_id()},
           {"id", v.id()},
           {"lifetime", v.lifetime()},
           {"frame_locked", v.frame_locked()},
           {"metadata", v.metadata()},
           {"arrows", v.arrows()},
           {"cubes", v.cubes()},
           {"spheres", v.spheres()},
           {"cylinders", v.cylinders()},
           {"lines", v.lines()},
           {"triangles", v.triangles()},
           {"texts", v.texts()},
           {"models", v.models()}};
}
void to_json(json& j, const SceneUpdate& v) { j = json{{"deletions", v.deletions()}, {"entities", v.entities()}}; }
void to_json(json& j, const FrameTransform& v) {
  j = json{{"timestamp", v.timestamp()},
           {"parent_frame_id", v.parent_frame_id()},
           {"child_frame_id", v.child_frame_id()},
           {"translation", v.translation()},
           {"rotation", v.rotation()}};
}
void to_json(json& j, const FrameTransforms& v) { j = json{{"transforms", v.transforms()}}; }

}  // namespace foxglove

namespace walk::dds {

namespace {

using Decoder = std::function<std::optional<nlohmann::json>(const std::uint8_t*, std::size_t)>;

template <class T>
Decoder decoderFor() {
  return [](const std::uint8_t* data, std::size_t size) -> std::optional<nlohmann::json> {
    T v;
    if (!decodeCdr(data, size, v)) return std::nullopt;
    return nlohmann::json(v);
  };
}

const std::map<std::string, Decoder>& decoders() {
  static const std::map<std::string, Decoder> m = {
      {MsgType<walk::msg::PlantState>::kName, decoderFor<walk::msg::PlantState>()},
      {MsgType<walk::msg::GroundTruth>::kName, decoderFor<walk::msg::GroundTruth>()},
      {MsgType<walk::msg::ComState>::kName, decoderFor<walk::msg::ComState>()},
      {MsgType<walk::msg::FootstepPlan>::kName, decoderFor<walk::msg::FootstepPlan>()},
      {MsgType<walk::msg::ComPlan>::kName, decoderFor<walk::msg::ComPlan>()},
      {MsgType<walk::msg::JointCommand>::kName, decoderFor<walk::msg::JointCommand>()},
      {MsgType<walk::msg::WbcDiagnostics>::kName, decoderFor<walk::msg::WbcDiagnostics>()},
      {MsgType<walk::msg::Perturbation>::kName, decoderFor<walk::msg::Perturbation>()},
      {MsgType<walk::msg::WalkCommand>::kName, decoderFor<walk::msg::WalkCommand>()},
      {MsgType<walk::msg::ServiceStatus>::kName, decoderFor<walk::msg::ServiceStatus>()},
      {MsgType<walk::msg::Vec3>::kName, decoderFor<walk::msg::Vec3>()},
      {MsgType<walk::msg::Quat>::kName, decoderFor<walk::msg::Quat>()},
      {MsgType<walk::msg::Wrench>::kName, decoderFor<walk::msg::Wrench>()},
      {MsgType<walk::msg::Footstep>::kName, decoderFor<walk::msg::Footstep>()},
      {MsgType<walk::msg::SupportPhase>::kName, decoderFor<walk::msg::SupportPhase>()},
      {MsgType<walk::msg::HorizonSample>::kName, decoderFor<walk::msg::HorizonSample>()},
      {MsgType<foxglove::SceneUpdate>::kName, decoderFor<foxglove::SceneUpdate>()},
      {MsgType<foxglove::FrameTransforms>::kName, decoderFor<foxglove::FrameTransforms>()},
  };
  return m;
}

}  // namespace

const std::vector<std::string>& knownTypeNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& [k, d] : decoders()) v.push_back(k);
    return v;
  }();
  return names;
}

bool isKnownType(const std::string& type_name) { return decoders().count(type_name) != 0; }

const char* omgidlSchema(const std::string& type_name) { return isKnownType(type_name) ? walk::msg::kIdlText : nullptr; }

std::optional<nlohmann::json> decodeToJson(const std::string& type_name, const std::uint8_t* data, std::size_t size) {
  auto it = decoders().find(type_name);
  if (it == decoders().end()) return std::nullopt;
  return it->second(data, size);
}

void flattenJson(const nlohmann::json& j, const std::string& prefix,
                 std::vector<std::pair<std::string, nlohmann::json>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      flattenJson(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      flattenJson(j[i], prefix + "." + std::to_string(i), out);
    }
  } else {
    out.emplace_back(prefix, j);
  }
}

}  // namespace walk::dds
