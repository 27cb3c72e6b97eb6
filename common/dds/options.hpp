#pragma once
// The configuration of a DDS participant and its endpoints as one value, and the environment
// variables that supply it where a program does not set it itself (README.md of this folder has
// the table). The environment is read here and nowhere else in walk_dds.

#include <string>

#include "common/dds/naming.hpp"

namespace walk::dds {

/// Everything a Participant and the writers and readers made on it take from outside. The
/// defaults are those of an empty environment. Each field is checked when the participant is
/// created (std::invalid_argument naming the field).
struct ParticipantOptions {
  int domain_id = 0;              ///< [0, 232]
  std::string qos_file;           ///< QoS profiles file; "": searched (findQosFile)
  std::string interface_address;  ///< IPv4 address whitelisted instead of 127.0.0.1; "": loopback
  std::string discovery_server;   ///< "<ipv4>:<port>": SUPER_CLIENT of that discovery server; "": none
  bool no_shm = false;            ///< no shared-memory transport: UDPv4 only
  std::string security_dir;       ///< DDS Security folder (make-security.sh); "": security off
  std::string security_identity;  ///< identity in security_dir; "": chosen from the participant's name
  long spin_us = 0;               ///< readers poll this long [us] for a sample before they sleep; [0, 100000]
  double owned_deadline_ms = 0;   ///< deadline of the exclusive-ownership streams [ms] in (0, 60000]; 0: the QoS file's
};

/// The options from the environment, each variable read once and validated:
///
///   WALK_DOMAIN_ID          domain_id           an integer in [0, 232]
///   WALK_QOS_FILE           qos_file            a path (must exist when the participant is made)
///   WALK_DDS_INTERFACE      interface_address   an IPv4 address
///   WALK_DISCOVERY_SERVER   discovery_server    <ipv4>:<port>, port in [1, 65535]
///   WALK_DDS_NO_SHM         no_shm              1 (on) or 0 (off)
///   WALK_SECURITY_DIR       security_dir        a folder
///   WALK_SECURITY_IDENTITY  security_identity   a name (must be an identity of the folder)
///   WALK_DDS_SPIN_US        spin_us             a whole number in [0, 100000]
///   WALK_OWNED_DEADLINE_MS  owned_deadline_ms   a number in (0, 60000]
///
/// Unset or empty: the field's default. Throws std::invalid_argument naming the variable and the
/// value on anything else. Setup-only.
ParticipantOptions optionsFromEnvironment();

/// optionsFromEnvironment() under a program's own flags: a domain >= 0 replaces WALK_DOMAIN_ID's,
/// and no_shm turns shared memory off whatever WALK_DDS_NO_SHM says. Setup-only.
ParticipantOptions optionsFromEnvironment(int domain, bool no_shm);

/// WALK_DDS_NAMING, the process-wide wire naming (naming.hpp): unset, "" or "dds": kDds; "ros2":
/// kRos2. Throws std::invalid_argument naming the variable and the value on anything else.
Naming namingFromEnvironment();

/// Throws std::invalid_argument naming the field and the value if `o` has one out of range.
void validate(const ParticipantOptions& o);

}  // namespace walk::dds
