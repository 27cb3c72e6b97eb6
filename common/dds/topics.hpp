#pragma once
// DDS topic names of the walking controller (DESIGN.md, "Topics"), and the QoS kind of each.

#include <string_view>

namespace walk::dds {

namespace topics {
inline constexpr const char* kPlantState = "plant/state";               // walk::msg::PlantState
inline constexpr const char* kGroundTruth = "plant/ground_truth";       // walk::msg::GroundTruth
inline constexpr const char* kComState = "estimator/com_state";         // walk::msg::ComState
inline constexpr const char* kFootstepPlan = "planner/footstep_plan";   // walk::msg::FootstepPlan
inline constexpr const char* kComPlan = "mpc/com_plan";                 // walk::msg::ComPlan
inline constexpr const char* kJointCommand = "wbc/joint_command";       // walk::msg::JointCommand
inline constexpr const char* kWbcDiagnostics = "wbc/diagnostics";      // walk::msg::WbcDiagnostics
inline constexpr const char* kPerturbation = "injector/perturbation";   // walk::msg::Perturbation
inline constexpr const char* kWalkCommand = "walk/command";             // walk::msg::WalkCommand
inline constexpr const char* kStatus = "system/status";                 // walk::msg::ServiceStatus
}  // namespace topics

/// QoS kind of a topic; each maps to one writer and one reader profile of deploy/qos/walk_qos.xml.
enum class TopicKind {
  kState,   ///< RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 5000: walk_state_writer / walk_state_reader
  kPlan,    ///< RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1: walk_plan_writer / walk_plan_reader
  kStatus,  ///< RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1: walk_status_writer / walk_status_reader
  /// RELIABLE, KEEP_LAST 5000, EXCLUSIVE ownership with a deadline, TRANSIENT_LOCAL writer and
  /// VOLATILE reader: walk_owned_writer /
  /// walk_owned_reader. mpc/com_plan, so a hot-standby MPC of lower strength takes over when the
  /// primary stops (the reader's deadline sets how fast).
  kOwnedState,
};

/// The kind of one of our topics: plans and commands are kPlan, system/status is kStatus,
/// everything else (and unknown names) kState.
constexpr TopicKind kindOfTopic(std::string_view topic) {
  if (topic == topics::kFootstepPlan || topic == topics::kWalkCommand ||
      topic == topics::kPerturbation) {
    return TopicKind::kPlan;
  }
  if (topic == topics::kStatus) return TopicKind::kStatus;
  if (topic == topics::kComPlan) return TopicKind::kOwnedState;
  return TopicKind::kState;
}

/// Profile names in walk_qos.xml.
constexpr const char* writerProfile(TopicKind kind) {
  switch (kind) {
    case TopicKind::kPlan: return "walk_plan_writer";
    case TopicKind::kStatus: return "walk_status_writer";
    case TopicKind::kOwnedState: return "walk_owned_writer";
    case TopicKind::kState: break;
  }
  return "walk_state_writer";
}
constexpr const char* readerProfile(TopicKind kind) {
  switch (kind) {
    case TopicKind::kPlan: return "walk_plan_reader";
    case TopicKind::kStatus: return "walk_status_reader";
    case TopicKind::kOwnedState: return "walk_owned_reader";
    case TopicKind::kState: break;
  }
  return "walk_state_reader";
}

}  // namespace walk::dds
