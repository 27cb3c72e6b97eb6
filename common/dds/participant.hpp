#pragma once
// RAII DDS participant on a domain, confined to loopback by default, with discovery tracking.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/dds/options.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class Subscriber;
class Topic;
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace walk::dds {

/// Domain id from env WALK_DOMAIN_ID, else 0 (optionsFromEnvironment().domain_id). Throws
/// std::invalid_argument on a value that is not an integer in [0, 232].
int domainIdFromEnv();

/// Path of the QoS profiles file: `qos_file` if not empty (it must exist), else
/// deploy/qos/walk_qos.xml searched upwards from the executable's directory, then from the
/// working directory, then the source tree path known at compile time. Throws std::runtime_error
/// listing the places tried.
std::string findQosFile(const std::string& qos_file);

/// Identities of a DDS Security folder made by deploy/security/make-security.sh: the names of the
/// folders in `dir`/identities, sorted (empty if there are none).
std::vector<std::string> securityIdentities(const std::string& dir);

/// The identity a participant named `participant_name` uses from security folder `dir`:
/// `requested` if not empty (ParticipantOptions::security_identity, env WALK_SECURITY_IDENTITY;
/// it must be one of securityIdentities(dir)), else the longest identity equal to the name or
/// followed in it by '-' ("walk-recorder-status" -> walk-recorder, "walk-mpc-standby" ->
/// walk-mpc-standby). Throws std::runtime_error naming the identities available if there is none.
std::string securityIdentityFor(const std::string& dir, const std::string& participant_name,
                                const std::string& requested = "");

/// One endpoint seen by discovery (remote participants; the own ones may be listed too).
struct DiscoveredEndpoint {
  std::string guid;
  std::string participant_guid;
  std::string topic;
  std::string type_name;
  bool is_writer = false;
  bool keyed = false;                ///< WITH_KEY topic kind
  bool exclusive_ownership = false;  ///< EXCLUSIVE_OWNERSHIP_QOS
  bool reliable = false;             ///< RELIABLE (else BEST_EFFORT)
  bool transient_local = false;      ///< durability TRANSIENT_LOCAL or stronger (else VOLATILE)
  double deadline_s = 0.0;           ///< DEADLINE period [s]; 0 = infinite (none)
  double lease_s = 0.0;              ///< LIVELINESS lease duration [s]; 0 = infinite
};

/// One participant seen by discovery, with the locators it announced ("UDPv4:127.0.0.1:7410",
/// "SHM:...").
struct DiscoveredParticipant {
  std::string guid;
  std::string name;
  std::vector<std::string> unicast_locators;
  std::vector<std::string> multicast_locators;
};

/// A DomainParticipant on options.domain_id with the QoS profile "walk_participant" of the QoS
/// file: UDPv4 on 127.0.0.1 plus shared memory, built-in transports off. interface_address
/// whitelists that address instead of 127.0.0.1; discovery_server (<ip>:<port>) makes it a
/// SUPER_CLIENT of the Fast DDS discovery server with id 0 at that address (a plain CLIENT only
/// learns about participants whose endpoints match its own, so a recorder would see nothing;
/// the server must run on the same domain id, see deploy/qos/walk_discovery_server.xml).
/// security_dir turns DDS Security on (authentication PKI-DH, access control
/// Access-Permissions, encryption AES-GCM-GMAC) with the identity
/// securityIdentityFor(dir, name, security_identity); the governance there decides what is
/// protected (deploy/security/README.md). Secure participants, and no_shm ones, use UDPv4 only
/// (no shared memory). Writers and readers made on it take spin_us and owned_deadline_ms.
/// The participant must outlive every Writer, Reader and RawReader created on it. Setup-only.
class Participant {
 public:
  /// Throws std::invalid_argument on options out of range (validate), std::runtime_error if the
  /// participant cannot be created, the QoS file is missing or invalid, or security is on and the
  /// identity is unknown or its files are missing or rejected.
  Participant(const std::string& name, const ParticipantOptions& options);
  /// The options of the environment (optionsFromEnvironment), with domain_id >= 0 in place of
  /// WALK_DOMAIN_ID (a program's --domain).
  explicit Participant(const std::string& name, int domain_id = -1);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domainId() const;
  const std::string& name() const;
  /// The DDS Security identity in use, empty when security is off.
  const std::string& securityIdentity() const;
  /// The options it was made with.
  const ParticipantOptions& options() const;
  std::string guid() const;

  /// Transports in force, one line each, e.g. "UDPv4 whitelist=127.0.0.1", "SHM"; the line
  /// "builtin" is present if the built-in transports are enabled (never by default).
  std::vector<std::string> transports() const;

  /// Discovery snapshots (thread-safe; filled by the DDS discovery thread).
  std::vector<DiscoveredEndpoint> endpoints() const;
  std::vector<DiscoveredParticipant> participants() const;
  /// Increments each time discovery changes; lets a loop poll cheaply.
  std::uint64_t discoveryGeneration() const;
  /// Waits until discoveryGeneration() != `seen` or the timeout passes; returns the generation.
  std::uint64_t waitDiscoveryChange(std::uint64_t seen, std::chrono::milliseconds timeout) const;

  /// Internal to walk_dds: the Fast DDS entities.
  eprosima::fastdds::dds::DomainParticipant* native() const;
  eprosima::fastdds::dds::Publisher* publisher();
  eprosima::fastdds::dds::Subscriber* subscriber();
  /// The topic `name` of type `type_name`, created on first use; `make` creates the type
  /// support if `type_name` is not registered yet (the participant takes ownership). `raw` says
  /// whether that support is the pass-through RawType. Throws if the topic exists with another
  /// type, or the type is registered with the other kind of support (typed vs raw).
  eprosima::fastdds::dds::Topic* topic(const std::string& name, const std::string& type_name,
                                       const std::function<eprosima::fastdds::dds::TopicDataType*()>& make,
                                       bool raw);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace walk::dds
