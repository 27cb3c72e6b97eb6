#include "common/dds/participant.hpp"

#include "common/dds/naming.hpp"
#include "common/dds/trace.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace walk::dds {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace {

std::string toString(const frtps::GUID_t& guid) {
  std::ostringstream os;
  os << guid;
  return os.str();
}

std::string toString(const frtps::GuidPrefix_t& prefix) {
  std::ostringstream os;
  os << prefix;
  return os.str();
}

std::string locatorString(const frtps::Locator_t& loc) {
  std::ostringstream os;
  switch (loc.kind) {
    case LOCATOR_KIND_UDPv4: os << "UDPv4:" << frtps::IPLocator::ip_to_string(loc); break;
    case LOCATOR_KIND_UDPv6: os << "UDPv6:" << frtps::IPLocator::ip_to_string(loc); break;
    case LOCATOR_KIND_TCPv4: os << "TCPv4:" << frtps::IPLocator::ip_to_string(loc); break;
    case LOCATOR_KIND_SHM: os << "SHM:" << frtps::IPLocator::ip_to_string(loc); break;
    default: os << "kind" << loc.kind << ":" << frtps::IPLocator::ip_to_string(loc); break;
  }
  os << ":" << loc.port;
  return os.str();
}

std::string exeDir() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return p.parent_path().string();
}

std::mutex g_xml_mutex;
std::map<std::string, bool> g_loaded_xml;

void loadXmlOnce(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_xml_mutex);
  if (g_loaded_xml.count(path)) return;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(path) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("walk_dds: cannot load QoS profiles from '" + path +
                             "' (invalid Fast DDS XML?)");
  }
  g_loaded_xml[path] = true;
}

}  // namespace

int domainIdFromEnv() { return optionsFromEnvironment().domain_id; }

std::string findQosFile(const std::string& qos_file) {
  namespace fs = std::filesystem;
  std::vector<std::string> tried;
  if (!qos_file.empty()) {
    if (fs::is_regular_file(qos_file)) return qos_file;
    throw std::runtime_error("walk_dds: WALK_QOS_FILE='" + qos_file + "' is not a readable file");
  }
  const fs::path rel = fs::path("deploy") / "qos" / "walk_qos.xml";
  auto searchUp = [&](fs::path dir) -> std::string {
    for (int i = 0; i < 6 && !dir.empty(); ++i) {
      for (const fs::path& cand : {dir / rel, dir / "share" / "walk" / "qos" / "walk_qos.xml"}) {
        tried.push_back(cand.string());
        if (fs::is_regular_file(cand)) return cand.string();
      }
      if (dir == dir.parent_path()) break;
      dir = dir.parent_path();
    }
    return {};
  };
  if (const std::string d = exeDir(); !d.empty()) {
    if (auto f = searchUp(d); !f.empty()) return f;
  }
  std::error_code ec;
  if (auto cwd = fs::current_path(ec); !ec) {
    if (auto f = searchUp(cwd); !f.empty()) return f;
  }
#ifdef WALK_SOURCE_QOS_FILE
  tried.push_back(WALK_SOURCE_QOS_FILE);
  if (fs::is_regular_file(WALK_SOURCE_QOS_FILE)) return WALK_SOURCE_QOS_FILE;
#endif
  std::string msg = "walk_dds: QoS profiles walk_qos.xml not found (set WALK_QOS_FILE); tried:";
  for (const auto& t : tried) msg += "\n  " + t;
  throw std::runtime_error(msg);
}

struct Participant::Impl : public fdds::DomainParticipantListener {
  std::string name;
  std::string security_identity;
  ParticipantOptions options;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::mutex entities_mutex;
  std::map<std::string, fdds::Topic*> topics;
  std::map<std::string, bool> raw_types;

  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  std::map<std::string, DiscoveredEndpoint> endpoints;
  std::map<std::string, DiscoveredParticipant> participants;
  std::uint64_t generation = 0;

  void changed() {
    ++generation;
    cv.notify_all();
  }

  void removeParticipantLocked(const std::string& prefix) {
    for (auto it = endpoints.begin(); it != endpoints.end();) {
      if (it->second.participant_guid.rfind(prefix, 0) == 0) {
        it = endpoints.erase(it);
      } else {
        ++it;
      }
    }
  }

  void on_participant_discovery(fdds::DomainParticipant*, frtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string guid = toString(info.info.m_guid);
    if (detail::traced("participants"))
      // Not this participant's GUID: the first callbacks come before create_participant returns.
      detail::trace("participants", name + ": " +
                                        (info.status == frtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ? "discovered "
                                         : info.status == frtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT ? "changed "
                                                                                                                   : "gone ") +
                                        info.info.m_participantName.to_string() + " " + guid);
    switch (info.status) {
      case frtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
      case frtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT: {
        DiscoveredParticipant p;
        p.guid = guid;
        p.name = info.info.m_participantName.to_string();
        for (const auto* list : {&info.info.metatraffic_locators, &info.info.default_locators}) {
          for (const auto& l : list->unicast) p.unicast_locators.push_back(locatorString(l));
          for (const auto& l : list->multicast) p.multicast_locators.push_back(locatorString(l));
        }
        participants[guid] = std::move(p);
        break;
      }
      default:
        participants.erase(guid);
        removeParticipantLocked(toString(info.info.m_guid.guidPrefix));
        break;
    }
    changed();
  }

  template <class Data>
  void endpointSeen(const Data& data, bool is_writer, bool removed) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string guid = toString(data.guid());
    if (removed) {
      endpoints.erase(guid);
    } else {
      DiscoveredEndpoint e;
      e.guid = guid;
      e.participant_guid = toString(data.guid().guidPrefix);
      e.topic = plainTopic(data.topicName().to_string(), data.typeName().to_string());
      e.type_name = plainType(data.typeName().to_string());
      e.is_writer = is_writer;
      e.keyed = data.topicKind() == frtps::WITH_KEY;
      e.exclusive_ownership = data.m_qos.m_ownership.kind == fdds::EXCLUSIVE_OWNERSHIP_QOS;
      e.reliable = data.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
      e.transient_local = data.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
      const auto& dl = data.m_qos.m_deadline.period;
      if (dl != eprosima::fastrtps::c_TimeInfinite) e.deadline_s = dl.to_ns() * 1e-9;
      const auto& lease = data.m_qos.m_liveliness.lease_duration;
      if (lease != eprosima::fastrtps::c_TimeInfinite) e.lease_s = lease.to_ns() * 1e-9;
      endpoints[guid] = std::move(e);
    }
    changed();
  }

  void on_publisher_discovery(fdds::DomainParticipant*, frtps::WriterDiscoveryInfo&& info) override {
    const bool removed = info.status == frtps::WriterDiscoveryInfo::REMOVED_WRITER;
    endpointSeen(info.info, true, removed);
  }

  void on_subscriber_discovery(fdds::DomainParticipant*, frtps::ReaderDiscoveryInfo&& info) override {
    const bool removed = info.status == frtps::ReaderDiscoveryInfo::REMOVED_READER;
    endpointSeen(info.info, false, removed);
  }
};

namespace {

/// The interface and discovery server of `o` (validated already) on top of the profile's QoS.
void applyNetworkOverrides(fdds::DomainParticipantQos& qos, const ParticipantOptions& o) {
  if (!o.interface_address.empty()) {
    qos.transport().user_transports.clear();
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = {o.interface_address};
    qos.transport().user_transports.push_back(udp);
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    qos.transport().use_builtin_transports = false;
  }
  if (!o.discovery_server.empty()) {
    const std::string& s = o.discovery_server;
    const auto colon = s.rfind(':');
    frtps::Locator_t loc;
    frtps::IPLocator::setIPv4(loc, s.substr(0, colon));
    loc.port = static_cast<uint32_t>(std::stoul(s.substr(colon + 1)));
    eprosima::fastdds::rtps::RemoteServerAttributes attr;
    attr.ReadguidPrefix(eprosima::fastdds::rtps::DEFAULT_ROS2_SERVER_GUIDPREFIX);
    attr.metatrafficUnicastLocatorList.push_back(loc);
    auto& disc = qos.wire_protocol().builtin.discovery_config;
    disc.discoveryProtocol = frtps::DiscoveryProtocol_t::SUPER_CLIENT;
    disc.m_DiscoveryServers.push_back(attr);
  }
}

/// Removes the shared-memory transport; false if no transport is left.
bool dropSharedMemory(fdds::DomainParticipantQos& qos) {
  auto& ts = qos.transport().user_transports;
  ts.erase(std::remove_if(ts.begin(), ts.end(),
                          [](const auto& t) {
                            return std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t) !=
                                   nullptr;
                          }),
           ts.end());
  return !ts.empty();
}

std::string fileUri(const std::filesystem::path& p) { return "file://" + std::filesystem::absolute(p).string(); }

/// DDS Security properties (PKI-DH, Access-Permissions, AES-GCM-GMAC) for `identity` of `dir`.
void applySecurity(fdds::DomainParticipantQos& qos, const std::string& dir, const std::string& identity) {
  namespace fs = std::filesystem;
  const fs::path root(dir);
  const fs::path id = root / "identities" / identity;
  const std::vector<std::pair<std::string, fs::path>> files = {
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", root / "ca" / "ca.pem"},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", id / "cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.private_key", id / "key.pem"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", root / "ca" / "ca.pem"},
      {"dds.sec.access.builtin.Access-Permissions.governance", root / "governance.p7s"},
      {"dds.sec.access.builtin.Access-Permissions.permissions", id / "permissions.p7s"},
  };
  auto& props = qos.properties().properties();
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  for (const auto& [property, path] : files) {
    if (!fs::is_regular_file(path)) {
      throw std::runtime_error("walk_dds: WALK_SECURITY_DIR='" + dir + "': expected file " + path.string() +
                               " for identity '" + identity + "' (run deploy/security/make-security.sh " + dir + ")");
    }
    props.emplace_back(property, fileUri(path));
  }
}

}  // namespace

std::vector<std::string> securityIdentities(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(fs::path(dir) / "identities", ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_directory()) out.push_back(it->path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string securityIdentityFor(const std::string& dir, const std::string& participant_name,
                                const std::string& requested) {
  if (!requested.empty()) {
    const auto ids = securityIdentities(dir);
    if (std::find(ids.begin(), ids.end(), requested) == ids.end()) {
      throw std::runtime_error("walk_dds: WALK_SECURITY_IDENTITY='" + requested + "' is not an identity of " + dir +
                               "/identities");
    }
    return requested;
  }
  std::string best;
  for (const auto& id : securityIdentities(dir)) {
    const bool match = participant_name == id ||
                       (participant_name.size() > id.size() && participant_name.compare(0, id.size(), id) == 0 &&
                        participant_name[id.size()] == '-');
    if (match && id.size() > best.size()) best = id;
  }
  if (best.empty()) {
    std::string msg = "walk_dds: DDS Security is on (WALK_SECURITY_DIR='" + dir +
                      "') but participant '" + participant_name +
                      "' has no identity there; expected one of:";
    const auto ids = securityIdentities(dir);
    if (ids.empty()) msg += " (none: " + dir + "/identities is missing or empty; run deploy/security/make-security.sh)";
    for (const auto& id : ids) msg += " " + id;
    msg += " (or set WALK_SECURITY_IDENTITY)";
    throw std::runtime_error(msg);
  }
  return best;
}

namespace {

ParticipantOptions environmentWithDomain(int domain_id) {
  ParticipantOptions o = optionsFromEnvironment();
  if (domain_id >= 0) o.domain_id = domain_id;
  return o;
}

}  // namespace

Participant::Participant(const std::string& name, int domain_id)
    : Participant(name, environmentWithDomain(domain_id)) {}

Participant::Participant(const std::string& name, const ParticipantOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validate(options);
  impl_->name = name;
  impl_->options = options;
  const std::string qos_file = findQosFile(options.qos_file);
  loadXmlOnce(qos_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("walk_participant", qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("walk_dds: participant profile 'walk_participant' missing in " + qos_file);
  }
  if (qos.transport().use_builtin_transports || qos.transport().user_transports.empty()) {
    throw std::runtime_error("walk_dds: profile 'walk_participant' in " + qos_file +
                             " must disable the built-in transports and declare its own");
  }
  applyNetworkOverrides(qos, options);
  if (options.no_shm) {
    // UDP only (walk-recorder --udp-only, or a whole deployment): no shared-memory transport.
    if (!dropSharedMemory(qos))
      throw std::runtime_error("walk_dds: WALK_DDS_NO_SHM=1 needs a UDPv4 transport in profile 'walk_participant'");
  }
  if (!options.security_dir.empty()) {
    impl_->security_identity = securityIdentityFor(options.security_dir, name, options.security_identity);
    applySecurity(qos, options.security_dir, impl_->security_identity);
    // Secure participants talk UDP only: with shared memory beside UDP, Fast DDS 2.9.1 left some
    // pairs of authenticated participants unmatched in about half of the runs of the walk.
    if (!dropSharedMemory(qos)) {
      throw std::runtime_error("walk_dds: DDS Security needs a UDPv4 transport in profile 'walk_participant'");
    }
  }
  qos.name(name);
  impl_->participant =
      factory->create_participant(static_cast<fdds::DomainId_t>(options.domain_id), qos, impl_.get(),
                                  fdds::StatusMask::none());
  if (impl_->participant == nullptr) {
    throw std::runtime_error("walk_dds: cannot create participant '" + name + "' on domain " +
                             std::to_string(options.domain_id) +
                             (impl_->security_identity.empty()
                                  ? std::string()
                                  : " with DDS Security identity '" + impl_->security_identity +
                                        "' (certificates, governance or permissions rejected: see the log above)"));
  }
}

Participant::~Participant() {
  if (impl_->participant == nullptr) return;
  impl_->participant->set_listener(nullptr);
  impl_->participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

int Participant::domainId() const { return impl_->options.domain_id; }
const std::string& Participant::name() const { return impl_->name; }
const std::string& Participant::securityIdentity() const { return impl_->security_identity; }
const ParticipantOptions& Participant::options() const { return impl_->options; }
std::string Participant::guid() const { return toString(impl_->participant->guid()); }

std::vector<std::string> Participant::transports() const {
  std::vector<std::string> out;
  const auto qos = impl_->participant->get_qos();
  if (qos.transport().use_builtin_transports) out.emplace_back("builtin");
  for (const auto& t : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      std::string line = "UDPv4 whitelist=";
      for (size_t i = 0; i < udp->interfaceWhiteList.size(); ++i) {
        line += (i ? "," : "") + udp->interfaceWhiteList[i];
      }
      out.push_back(line);
    } else if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) {
      out.emplace_back("SHM");
    } else {
      out.emplace_back("other");
    }
  }
  return out;
}

std::vector<DiscoveredEndpoint> Participant::endpoints() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<DiscoveredEndpoint> out;
  for (const auto& [k, e] : impl_->endpoints) out.push_back(e);
  return out;
}

std::vector<DiscoveredParticipant> Participant::participants() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<DiscoveredParticipant> out;
  for (const auto& [k, p] : impl_->participants) out.push_back(p);
  return out;
}

std::uint64_t Participant::discoveryGeneration() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->generation;
}

std::uint64_t Participant::waitDiscoveryChange(std::uint64_t seen, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->cv.wait_for(lock, timeout, [&] { return impl_->generation != seen; });
  return impl_->generation;
}

fdds::DomainParticipant* Participant::native() const { return impl_->participant; }

fdds::Publisher* Participant::publisher() {
  std::lock_guard<std::mutex> lock(impl_->entities_mutex);
  if (impl_->publisher == nullptr) {
    impl_->publisher = impl_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (impl_->publisher == nullptr) throw std::runtime_error("walk_dds: cannot create publisher");
  }
  return impl_->publisher;
}

fdds::Subscriber* Participant::subscriber() {
  std::lock_guard<std::mutex> lock(impl_->entities_mutex);
  if (impl_->subscriber == nullptr) {
    impl_->subscriber = impl_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (impl_->subscriber == nullptr) throw std::runtime_error("walk_dds: cannot create subscriber");
  }
  return impl_->subscriber;
}

fdds::Topic* Participant::topic(const std::string& name, const std::string& type_name,
                                const std::function<fdds::TopicDataType*()>& make, bool raw) {
  std::lock_guard<std::mutex> lock(impl_->entities_mutex);
  if (auto it = impl_->topics.find(name); it != impl_->topics.end()) {
    if (it->second->get_type_name() != wireType(type_name)) {
      throw std::runtime_error("walk_dds: topic '" + name + "' already has type '" +
                               it->second->get_type_name() + "', asked for '" + type_name + "'");
    }
    return it->second;
  }
  if (auto it = impl_->raw_types.find(type_name); it != impl_->raw_types.end()) {
    if (it->second != raw) {
      throw std::runtime_error("walk_dds: type '" + type_name + "' is registered on participant '" +
                               impl_->name + "' as " + (it->second ? "raw" : "typed") +
                               " already; use another participant for " + (raw ? "raw" : "typed") +
                               " access");
    }
  } else {
    fdds::TypeSupport ts(make());
    ts->auto_fill_type_information(false);
    ts->auto_fill_type_object(false);
    if (ts.get_type_name() != type_name) {
      throw std::runtime_error("walk_dds: type support names '" + ts.get_type_name() +
                               "', expected '" + type_name + "'");
    }
    ts->setName(wireType(type_name).c_str());
    if (ts.register_type(impl_->participant) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("walk_dds: cannot register type '" + type_name + "'");
    }
    impl_->raw_types[type_name] = raw;
  }
  fdds::Topic* t =
      impl_->participant->create_topic(wireTopic(name, type_name), wireType(type_name), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) {
    throw std::runtime_error("walk_dds: cannot create topic '" + name + "' of type '" + type_name + "'");
  }
  impl_->topics[name] = t;
  return t;
}

}  // namespace walk::dds
