#pragma once
// walk-recorder: records every topic of a domain, discovered at run time, to an MCAP file.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/discovery_monitor.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/raw.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/mcap/mcap.hpp"

namespace walk::recorder {

/// How the file names and describes the topics.
enum class Profile {
  /// Our own: plain topic names ("plant/state"), schemas `omgidl` (the IDL text) named by the DDS
  /// type ("walk::msg::PlantState"), every topic of the domain (foreign ones schemaless).
  kOmgIdl,
  /// rosbag2's (MCAP profile "ros2", readable by `ros2 bag play`): topics as ROS 2 names them
  /// ("/walk/plant/state"), schemas `ros2msg` named "walk_msgs/msg/PlantState" holding the
  /// generated walk_msgs definitions, channel metadata `offered_qos_profiles`. Only the walk::msg
  /// types are recorded (Foxglove's types, viz/scene and viz/tf, and foreign types have no
  /// walk_msgs definition).
  kRos2,
};

/// "omgidl" or "ros2".
const char* to_string(Profile p);
/// Parses "omgidl" or "ros2"; throws std::invalid_argument naming the value otherwise.
Profile parseProfile(const std::string& s);

/// rosbag2's `offered_qos_profiles` channel metadata: one profile per writer of the topic as
/// discovery reports it, in the YAML form with integer policies that rosbag2 up to Iron writes:
/// history 3 (unknown: discovery does not carry it) and depth 0, reliability 1 reliable / 2 best
/// effort, durability 1 transient local / 2 volatile, liveliness 1 automatic (ours), durations
/// {sec, nsec} with infinity as rmw's {9223372036, 854775807}; lifespan infinite. Setup-only (once
/// per new channel).
std::string offeredQosProfilesYaml(const std::vector<dds::DiscoveredEndpoint>& writers);

struct RecorderConfig {
  int domain = 0;
  bool no_shm = false;               ///< UDP only, no shared memory (--udp-only; also env WALK_DDS_NO_SHM=1)
  std::string out;                   ///< MCAP file path
  double duration_s = 0.0;           ///< stop after this many seconds; 0: until stopped
  std::vector<std::string> topics;   ///< record only these; empty: every topic
  bool verbose = false;              ///< progress line on stderr every progress_period
  std::chrono::milliseconds progress_period{1000};
  /// Announce "ready" only once these topics are subscribed with a matched writer, so that a
  /// lockstep plant waiting for the recorder loses no sample of them. Empty: ready at start.
  std::vector<std::string> expect;
  /// Record the streams from now on: the state streams (1 kHz, 5000 samples kept by each writer)
  /// are subscribed VOLATILE, so their writers do not replay their history to this recorder;
  /// plans, commands and status (one sample kept) still arrive from their latest. For a recorder
  /// that joins a running system (walk-launch restarts a killed one so): a late joiner that asks
  /// for the history gets it as repairs while the live samples already arrive, and the live ones
  /// fill the reader's history ahead of the gap (DDS rejects further samples, the stream stalls).
  bool live = false;
  Profile profile = Profile::kOmgIdl;
};

/// Records raw CDR samples of every discovered topic (ours and foreign) with log time =
/// reception time and publish time = source timestamp, both ns since the Unix epoch.
///
/// Topics:
///   reads   <every topic on the domain>   raw, QoS matched to the discovered writers
///   writes  system/status                 walk::msg::ServiceStatus, who = "walk-recorder"
///
/// Profile kOmgIdl (default): known types (walk::msg::*, foxglove::*) get an `omgidl` schema
/// holding the whole IDL text. Foreign types get no schema (schema id 0, as the MCAP spec defines
/// for schemaless channels); their bytes are kept and the DDS type name is in the channel metadata
/// "dds.type_name". Profile kRos2: see Profile. The payloads are the same bytes in both.
class Recorder {
 public:
  /// Setup-only: creates the participants, opens the file, publishes "starting". Throws
  /// std::runtime_error / mcap::McapError.
  explicit Recorder(const RecorderConfig& config);
  ~Recorder();

  /// Publishes "ready". Setup-only.
  void start();
  /// One pass: subscribes to newly discovered topics, writes the samples received since the
  /// last pass (sorted by reception time), flushes at least every 100 ms, prints progress.
  /// Waits up to `wait` for discovery changes first. Returns false once the duration is over.
  bool step(std::chrono::milliseconds wait = std::chrono::milliseconds(5));
  /// Drains the readers, writes the summary and footer, publishes "done". Idempotent.
  void finish();

  /// Messages written per topic so far.
  std::map<std::string, std::uint64_t> counts() const;
  std::uint64_t totalMessages() const { return writer_.messageCount(); }
  /// Samples lost because a reader's queue overflowed.
  std::uint64_t dropped() const;

 private:
  struct Stream {
    std::unique_ptr<dds::RawReader> reader;
    std::uint16_t channel = 0;
    std::uint32_t sequence = 0;
    std::uint64_t count = 0;
    std::int64_t last_log_ns = 0;  ///< log time of the last sample written (monotonic per stream)
  };

  void discover();
  void drain();
  void checkSilentStreams();
  bool wanted(const std::string& topic) const;
  std::uint16_t schemaFor(const std::string& type_name);
  /// Whether the profile records a topic of this type.
  bool recordable(const std::string& type_name) const;
  void progress();

  RecorderConfig config_;
  dds::Participant participant_;         // raw readers only
  dds::Participant status_participant_;  // typed status writer (a participant uses a type raw or typed)
  dds::DiscoveryMonitor monitor_;
  dds::StatusPublisher status_;
  mcap::McapWriter writer_;
  std::map<std::string, Stream> streams_;  // by topic
  bool announced_ready_ = false;
  bool silent_checked_ = false;  ///< checkSilentStreams() has judged the run once
  /// When checkSilentStreams() first saw an expected stream still empty (it judges 2 s later).
  std::optional<std::chrono::steady_clock::time_point> silent_since_;
  void announceWhenReady();
  std::map<std::string, std::uint16_t> schemas_;
  std::uint64_t seen_generation_ = ~0ull;
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point last_progress_;
  bool finished_ = false;
};

}  // namespace walk::recorder
