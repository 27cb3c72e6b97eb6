#pragma once
// How topic and type names appear on the wire. kDds (default): as in DESIGN.md ("plant/state",
// "walk::msg::PlantState"). kRos2: as ROS 2 names its DDS entities (the rmw convention), so ROS 2
// tools see our topics: "rt/walk/plant/state" of type "walk_msgs::msg::dds_::PlantState_", i.e.
// the ROS 2 topic /walk/plant/state of type walk_msgs/msg/PlantState, same CDR layout. Only the
// walk::msg types are renamed (Foxglove's types keep their names and topics). Everything above
// the wire (Reader, Writer, RawReader, discovery, the recorder's channels) keeps the plain names.

#include <string>

namespace walk::dds {

enum class Naming { kDds, kRos2 };

/// Process-wide. Default from the environment (namingFromEnvironment, dds/options.hpp):
/// WALK_DDS_NAMING unset, "" or "dds": kDds; "ros2": kRos2; anything else throws
/// std::invalid_argument naming the variable and the value.
Naming naming();
/// Setup-only: before the first participant is created.
void setNaming(Naming n);

/// "walk::msg::X" -> "walk_msgs::msg::dds_::X_" under kRos2; other names unchanged.
std::string wireType(const std::string& type_name);
/// "t" -> "rt/walk/t" under kRos2 when the topic carries a walk::msg type; else unchanged.
std::string wireTopic(const std::string& topic, const std::string& type_name);
/// The inverses, for names seen in discovery; names not in the ROS 2 form are kept.
std::string plainType(const std::string& wire_type);
std::string plainTopic(const std::string& wire_topic, const std::string& wire_type);

}  // namespace walk::dds
