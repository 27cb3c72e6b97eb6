#pragma once
// JSON views of the topic types (every field, IDL names), for tools: walkctl echo, walk-report.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <foxglove_types.h>
#include <walk_types.h>

namespace walk::msg {
void to_json(nlohmann::json& j, const Vec3& v);
void to_json(nlohmann::json& j, const Quat& v);
void to_json(nlohmann::json& j, const Wrench& v);
void to_json(nlohmann::json& j, const PlantState& v);
void to_json(nlohmann::json& j, const GroundTruth& v);
void to_json(nlohmann::json& j, const ComState& v);
void to_json(nlohmann::json& j, const Footstep& v);
void to_json(nlohmann::json& j, const SupportPhase& v);
void to_json(nlohmann::json& j, const FootstepPlan& v);
void to_json(nlohmann::json& j, const HorizonSample& v);
void to_json(nlohmann::json& j, const ComPlan& v);
void to_json(nlohmann::json& j, const JointCommand& v);
void to_json(nlohmann::json& j, const WbcDiagnostics& v);
void to_json(nlohmann::json& j, const Perturbation& v);
void to_json(nlohmann::json& j, const WalkCommand& v);
void to_json(nlohmann::json& j, const ServiceStatus& v);
}  // namespace walk::msg

namespace foxglove {
void to_json(nlohmann::json& j, const Time& v);
void to_json(nlohmann::json& j, const Duration& v);
void to_json(nlohmann::json& j, const Vector3& v);
void to_json(nlohmann::json& j, const Point3& v);
void to_json(nlohmann::json& j, const Quaternion& v);
void to_json(nlohmann::json& j, const Color& v);
void to_json(nlohmann::json& j, const Pose& v);
void to_json(nlohmann::json& j, const KeyValuePair& v);
void to_json(nlohmann::json& j, const ArrowPrimitive& v);
void to_json(nlohmann::json& j, const CubePrimitive& v);
void to_json(nlohmann::json& j, const SpherePrimitive& v);
void to_json(nlohmann::json& j, const CylinderPrimitive& v);
void to_json(nlohmann::json& j, const LinePrimitive& v);
void to_json(nlohmann::json& j, const TriangleListPrimitive& v);
void to_json(nlohmann::json& j, const TextPrimitive& v);
void to_json(nlohmann::json& j, const ModelPrimitive& v);
void to_json(nlohmann::json& j, const SceneEntityDeletion& v);
void to_json(nlohmann::json& j, const SceneEntity& v);
void to_json(nlohmann::json& j, const SceneUpdate& v);
void to_json(nlohmann::json& j, const FrameTransform& v);
void to_json(nlohmann::json& j, const FrameTransforms& v);
}  // namespace foxglove

namespace walk::dds {

/// Fully qualified names of the topic types we have IDL for ("walk::msg::PlantState", ...).
const std::vector<std::string>& knownTypeNames();
bool isKnownType(const std::string& type_name);

/// The schema of a known type for MCAP and the Foxglove WebSocket protocol (schema encoding
/// "omgidl", message encoding "cdr"): the text of walk_types.idl and foxglove_types.idl, which is
/// self-contained for every type of either module. nullptr for a type we have no IDL for.
const char* omgidlSchema(const std::string& type_name);

/// Decodes a serialized sample (encapsulation header included) of a known type to JSON;
/// nullopt if the type is unknown or the bytes do not decode.
std::optional<nlohmann::json> decodeToJson(const std::string& type_name, const std::uint8_t* data, std::size_t size);

/// Flattens nested objects and arrays into "a.b", "q.3" keys with scalar values (for CSV).
void flattenJson(const nlohmann::json& j, const std::string& prefix, std::vector<std::pair<std::string, nlohmann::json>>& out);

}  // namespace walk::dds
