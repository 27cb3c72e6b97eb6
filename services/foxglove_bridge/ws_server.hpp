#pragma once
// A server of the Foxglove WebSocket protocol (subprotocol "foxglove.websocket.v1",
// github.com/foxglove/ws-protocol, docs/spec.md) on websocketpp with standalone asio: serverInfo,
// advertise, subscribe, unsubscribe, status, and binary Message Data frames. No client publishing,
// parameters, services or time. Every WebSocket operation runs on the server's own thread; the
// thread that feeds it never waits for a client.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace walk::foxglove_bridge {

/// The WebSocket subprotocol this server speaks; a client that does not offer it is refused.
inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

struct ServerSettings {
  std::string address = "127.0.0.1";  ///< interface to listen on (loopback by default)
  int port = 8765;                     ///< TCP port; 0: any free port (see FoxgloveServer::port())
  std::string name = "walk-foxglove-bridge";  ///< serverInfo's name
  /// Bytes queued for one client beyond which its messages are dropped (counted per client) until
  /// its socket drains: a slow client loses messages, nobody waits for it.
  std::size_t client_queue_bytes = std::size_t{8} << 20;
  /// How often the pump (the source of messages) is called on the server's thread.
  std::chrono::microseconds pump_period{2000};
};

/// One channel as advertised: message encoding "cdr", schema encoding "omgidl" for our topics.
struct ChannelInfo {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
  std::string schema;
  std::string schema_encoding;
};

/// What a client did, for logs and tests. Counts are messages (Message Data frames).
struct ClientStats {
  std::string remote;
  std::uint64_t sent = 0;
  std::uint64_t dropped = 0;  ///< not sent because the client's queue was over client_queue_bytes
  int subscriptions = 0;
};

struct ServerStats {
  std::uint64_t connections = 0;  ///< accepted since start
  std::uint64_t refused = 0;      ///< handshakes without the subprotocol
  std::uint64_t sent = 0;         ///< messages sent to all clients
  std::uint64_t dropped = 0;      ///< messages dropped for slow clients, all clients
  std::uint64_t pump_errors = 0;  ///< exceptions in the pump or a handler (each caught, the server goes on)
  std::vector<ClientStats> clients;  ///< the connected ones
};

/// Not copyable or movable. Thread-safety: advertise(), stats(), stop() from any thread;
/// broadcast() and hasSubscribers() only from the pump, i.e. on the server's thread.
class FoxgloveServer {
 public:
  /// Setup-only: binds and listens. Throws std::invalid_argument on a bad address and
  /// std::runtime_error if the port cannot be had (in use, not permitted), naming both.
  explicit FoxgloveServer(const ServerSettings& settings);
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// The port listened on (the one chosen by the system for port 0).
  int port() const { return port_; }
  /// Starts the server's thread; `pump` is called on it every pump_period and may broadcast().
  void start(std::function<void()> pump);
  /// Closes every connection (going away), stops the thread. Idempotent.
  void stop();

  /// Adds a channel and advertises it to every connected client (and to later ones on connect).
  void advertise(const ChannelInfo& channel);
  /// Sends one message on `channel` to every client subscribed to it, as Message Data (opcode
  /// 0x01, subscription id u32 LE, `receive_time_ns` u64 LE, `payload`). A client whose queue is
  /// over the limit does not get it (counted). Pump only.
  void broadcast(std::uint32_t channel, std::uint64_t receive_time_ns, const std::uint8_t* payload, std::size_t size);
  /// The channels some client is subscribed to, sorted. Any thread.
  std::vector<std::uint32_t> subscribedChannels() const;
  /// True if some client is subscribed to `channel`. Pump only.
  bool hasSubscribers(std::uint32_t channel) const;
  /// Sets the message a new subscription to `channel` gets at once (the latest plan of a topic
  /// published once, e.g. the footstep plan). Pump only.
  void setLatched(std::uint32_t channel, std::uint64_t receive_time_ns, const std::uint8_t* payload, std::size_t size);

  ServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
};

}  // namespace walk::foxglove_bridge
