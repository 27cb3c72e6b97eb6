#pragma once
// walk-foxglove-bridge: every topic of a running system, live, to Foxglove over its WebSocket
// protocol (foxglove.websocket.v1): one channel per topic, the serialized CDR samples forwarded
// as they are, with the omgidl schema the recorder writes into MCAP. Channels are advertised from
// discovery alone; a topic is read from DDS only while some client is subscribed to it, so a
// bridge without clients adds no reader to any writer.
//
// Topics
//   reads   <every topic on the domain with a type we have IDL for>, discovered at run time, while
//           a client subscribes to it:
//             state streams (plant/*, estimator/com_state, mpc/com_plan, wbc/*,
//             viz/*) BEST_EFFORT, VOLATILE: no writer ever waits for the bridge (lockstep flow
//             control and reliable repairs wait for reliable readers only);
//             plans, commands, system/status as their writers offer (TRANSIENT_LOCAL, KEEP_LAST 1:
//             their writers never block), so a late client still gets the footstep plan
//   writes  system/status   ServiceStatus, who = "walk-foxglove-bridge"
//
// Transport: UDP on loopback unless --shm (a shared-memory writer pushes under a lock the
// reader's thread takes too, and the bridge runs at low priority).
//
// Threads: Fast DDS's listeners only move samples into each reader's bounded mailbox (the oldest
// dropped when full); the WebSocket server's own thread takes them every pump period and sends
// them to the subscribed clients, each with a bounded queue (a slow client loses messages,
// counted; nobody waits for it); the caller's thread runs discovery and the status.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/dds/discovery_monitor.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/raw.hpp"
#include "common/dds/status_publisher.hpp"
#include "services/foxglove_bridge/ws_server.hpp"

namespace walk::foxglove_bridge {

struct BridgeConfig {
  int domain = 0;
  bool no_shm = false;              ///< UDP only, no shared memory (the default of walk-foxglove-bridge)
  ServerSettings server;
  std::vector<std::string> topics;  ///< bridge only these; empty: every topic with a known type
  bool verbose = false;             ///< a progress line every progress_period on stderr
  std::chrono::milliseconds progress_period{2000};
  std::size_t reader_queue = 4096;  ///< samples each DDS reader's mailbox holds before dropping the oldest
};

/// Per topic: what the bridge took from DDS and whether DDS dropped some for it.
struct TopicStats {
  std::string topic;
  std::string type_name;
  std::uint32_t channel = 0;
  std::uint64_t received = 0;  ///< samples taken from DDS
  std::uint64_t dropped = 0;   ///< samples lost because the reader's mailbox was full
};

class Bridge {
 public:
  /// Setup-only: creates the participants and binds the server (throws what FoxgloveServer
  /// throws: the address or port named), publishes "starting".
  explicit Bridge(const BridgeConfig& config);
  ~Bridge();

  /// Starts the server's thread and publishes "ready". Setup-only.
  void start();
  /// One pass of the caller's thread: advertises newly discovered topics, creates the DDS reader
  /// of every channel a client subscribed to and removes those nobody wants any more, publishes
  /// the status, prints progress. Waits up to `wait` for discovery changes.
  void step(std::chrono::milliseconds wait = std::chrono::milliseconds(20));
  /// Stops the server (clients are told it goes away), publishes "done". Idempotent.
  void finish();

  int port() const { return server_.port(); }
  std::vector<TopicStats> topics() const;
  ServerStats serverStats() const { return server_.stats(); }

 private:
  /// A channel read from DDS (while subscribed).
  struct Stream {
    std::unique_ptr<dds::RawReader> reader;
    TopicStats stats;
    bool latched = false;  ///< plans: the newest sample goes to every new subscription at once
    std::uint64_t dropped_before = 0;  ///< of the channel's earlier readers
  };
  /// An advertised channel.
  struct Channel {
    ChannelInfo info;
    std::string type_name;
    bool latched = false;
    Stream* stream = nullptr;  ///< in streams_ while some client is subscribed
    TopicStats totals;         ///< of its earlier streams
  };

  void discover();
  void syncSubscriptions();
  void pump();  // the server's thread
  bool wanted(const std::string& topic) const;
  void progress();

  BridgeConfig config_;
  dds::Participant participant_;         // raw readers only
  dds::Participant status_participant_;  // the typed status writer (a participant uses a type raw or typed)
  dds::DiscoveryMonitor monitor_;
  dds::StatusPublisher status_;
  FoxgloveServer server_;
  mutable std::mutex streams_mutex_;
  std::vector<std::unique_ptr<Stream>> streams_;  // read by the pump under streams_mutex_
  std::map<std::string, Channel> channels_;       // by topic; the caller's thread only
  std::map<std::string, std::string> skipped_;    // topic -> type name without IDL here
  std::uint32_t next_channel_ = 1;
  std::uint64_t seen_generation_ = ~0ull;
  std::chrono::steady_clock::time_point started_, last_progress_;
  bool finished_ = false;
};

}  // namespace walk::foxglove_bridge
