#include "common/dds/naming.hpp"

#include "common/dds/options.hpp"

#include <atomic>

namespace walk::dds {

namespace {

constexpr const char* kPlainPrefix = "walk::msg::";
constexpr const char* kRosPrefix = "walk_msgs::msg::dds_::";
constexpr const char* kRosTopicPrefix = "rt/walk/";

bool startsWith(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

std::atomic<int>& state() {
  static std::atomic<int> n{-1};
  return n;
}

}  // namespace

Naming naming() {
  int n = state().load();
  if (n < 0) {
    n = static_cast<int>(namingFromEnvironment());
    state().store(n);
  }
  return static_cast<Naming>(n);
}

void setNaming(Naming n) { state().store(static_cast<int>(n)); }

std::string wireType(const std::string& type_name) {
  if (naming() != Naming::kRos2 || !startsWith(type_name, kPlainPrefix)) return type_name;
  return kRosPrefix + type_name.substr(std::char_traits<char>::length(kPlainPrefix)) + "_";
}

std::string wireTopic(const std::string& topic, const std::string& type_name) {
  if (naming() != Naming::kRos2 || !startsWith(type_name, kPlainPrefix)) return topic;
  return kRosTopicPrefix + topic;
}

std::string plainType(const std::string& wire_type) {
  if (naming() != Naming::kRos2 || !startsWith(wire_type, kRosPrefix) || wire_type.back() != '_') return wire_type;
  const std::size_t n = std::char_traits<char>::length(kRosPrefix);
  return kPlainPrefix + wire_type.substr(n, wire_type.size() - n - 1);
}

std::string plainTopic(const std::string& wire_topic, const std::string& wire_type) {
  if (naming() != Naming::kRos2 || !startsWith(wire_type, kRosPrefix) || !startsWith(wire_topic, kRosTopicPrefix))
    return wire_topic;
  return wire_topic.substr(std::char_traits<char>::length(kRosTopicPrefix));
}

}  // namespace walk::dds
