#include "common/dds/options.hpp"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <stdexcept>

#include <fastdds/rtps/common/Locator.h>
#include <fastrtps/utils/IPLocator.h>

namespace walk::dds {

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? std::string() : std::string(v);
}

[[noreturn]] void bad(const std::string& what, const std::string& value, const std::string& expected) {
  throw std::invalid_argument(what + ": expected " + expected + ", got '" + value + "'");
}

// strtol/strtod skip leading blanks and stop at the first character they do not take: a value
// counts only if it starts with a digit or a sign and nothing is left over.
bool startsLikeANumber(const std::string& s) {
  return !s.empty() && (std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '-' || s[0] == '+');
}

long parseWhole(const std::string& what, const std::string& s, long lo, long hi, const std::string& expected) {
  if (!startsLikeANumber(s)) bad(what, s, expected);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || v < lo || v > hi) bad(what, s, expected);
  return v;
}

double parseNumber(const std::string& what, const std::string& s, const std::string& expected) {
  if (!startsLikeANumber(s)) bad(what, s, expected);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0') bad(what, s, expected);
  return v;
}

bool isIpv4(const std::string& s) {
  eprosima::fastrtps::rtps::Locator_t probe;
  return eprosima::fastrtps::rtps::IPLocator::setIPv4(probe, s);
}

void checkDiscoveryServer(const std::string& what, const std::string& s) {
  const std::string expected = "<ipv4>:<port> with a port in [1, 65535]";
  const auto colon = s.rfind(':');
  if (colon == std::string::npos || !isIpv4(s.substr(0, colon))) bad(what, s, expected);
  const std::string port = s.substr(colon + 1);
  if (port.empty() || !std::isdigit(static_cast<unsigned char>(port[0]))) bad(what, s, expected);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (*end != '\0' || p < 1 || p > 65535) bad(what, s, expected);
}

constexpr const char* kDomainRange = "an integer in [0, 232]";
constexpr const char* kSpinRange = "a polling time in microseconds (a whole number in [0, 100000])";
constexpr const char* kDeadlineRange = "a deadline in ms (a number in (0, 60000])";

}  // namespace

ParticipantOptions optionsFromEnvironment() {
  ParticipantOptions o;
  if (const std::string v = env("WALK_DOMAIN_ID"); !v.empty())
    o.domain_id = static_cast<int>(parseWhole("WALK_DOMAIN_ID", v, 0, 232, kDomainRange));
  o.qos_file = env("WALK_QOS_FILE");
  o.interface_address = env("WALK_DDS_INTERFACE");
  if (!o.interface_address.empty() && !isIpv4(o.interface_address))
    bad("WALK_DDS_INTERFACE", o.interface_address, "an IPv4 address");
  o.discovery_server = env("WALK_DISCOVERY_SERVER");
  if (!o.discovery_server.empty()) checkDiscoveryServer("WALK_DISCOVERY_SERVER", o.discovery_server);
  if (const std::string v = env("WALK_DDS_NO_SHM"); !v.empty()) {
    if (v != "0" && v != "1") bad("WALK_DDS_NO_SHM", v, "1 (UDP only) or 0");
    o.no_shm = v == "1";
  }
  o.security_dir = env("WALK_SECURITY_DIR");
  o.security_identity = env("WALK_SECURITY_IDENTITY");
  if (const std::string v = env("WALK_DDS_SPIN_US"); !v.empty())
    o.spin_us = parseWhole("WALK_DDS_SPIN_US", v, 0, 100000, kSpinRange);
  if (const std::string v = env("WALK_OWNED_DEADLINE_MS"); !v.empty()) {
    o.owned_deadline_ms = parseNumber("WALK_OWNED_DEADLINE_MS", v, kDeadlineRange);
    if (!(o.owned_deadline_ms > 0.0) || o.owned_deadline_ms > 60000.0) bad("WALK_OWNED_DEADLINE_MS", v, kDeadlineRange);
  }
  return o;
}

ParticipantOptions optionsFromEnvironment(int domain, bool no_shm) {
  ParticipantOptions o = optionsFromEnvironment();
  if (domain >= 0) o.domain_id = domain;
  o.no_shm = o.no_shm || no_shm;
  return o;
}

Naming namingFromEnvironment() {
  const std::string v = env("WALK_DDS_NAMING");
  if (v.empty() || v == "dds") return Naming::kDds;
  if (v == "ros2") return Naming::kRos2;
  bad("WALK_DDS_NAMING", v, "dds or ros2");
}

void validate(const ParticipantOptions& o) {
  if (o.domain_id < 0 || o.domain_id > 232) bad("domain id", std::to_string(o.domain_id), kDomainRange);
  if (!o.interface_address.empty() && !isIpv4(o.interface_address))
    bad("ParticipantOptions::interface_address", o.interface_address, "an IPv4 address");
  if (!o.discovery_server.empty()) checkDiscoveryServer("ParticipantOptions::discovery_server", o.discovery_server);
  if (o.spin_us < 0 || o.spin_us > 100000) bad("ParticipantOptions::spin_us", std::to_string(o.spin_us), kSpinRange);
  if (!(o.owned_deadline_ms >= 0.0) || o.owned_deadline_ms > 60000.0)
    bad("ParticipantOptions::owned_deadline_ms", std::to_string(o.owned_deadline_ms),
        "0 (the QoS file's) or a deadline in ms in (0, 60000]");
}

}  // namespace walk::dds
