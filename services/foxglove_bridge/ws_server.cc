#include "services/foxglove_bridge/ws_server.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

// websocketpp with standalone asio (no Boost), C++11 standard library types.
#define ASIO_STANDALONE
#define _WEBSOCKETPP_CPP11_STL_
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <nlohmann/json.hpp>

namespace walk::foxglove_bridge {

namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using json = nlohmann::json;

void putLe(std::string& out, std::size_t at, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}

/// Message Data (spec, "Binary messages"): opcode 0x01, subscription id (u32 LE), receive
/// timestamp (u64 LE, ns), payload. The subscription id is patched per client.
std::string messageFrame(std::uint64_t receive_time_ns, const std::uint8_t* payload, std::size_t size) {
  std::string f(13 + size, '\0');
  f[0] = '\x01';
  putLe(f, 5, receive_time_ns, 8);
  if (size > 0) std::copy(payload, payload + size, f.begin() + 13);
  return f;
}

json channelJson(const ChannelInfo& c) {
  json j = {{"id", c.id}, {"topic", c.topic}, {"encoding", c.encoding}, {"schemaName", c.schema_name},
            {"schema", c.schema}};
  if (!c.schema_encoding.empty()) j["schemaEncoding"] = c.schema_encoding;
  return j;
}

}  // namespace

struct FoxgloveServer::Impl {
  struct Client {
    std::string remote;
    std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel id
    std::uint64_t sent = 0, dropped = 0;
  };
  struct Latched {
    std::uint64_t time = 0;
    std::string frame;
  };

  ServerSettings settings;
  WsServer ws;
  std::unique_ptr<asio::steady_timer> timer;
  std::function<void()> pump;
  std::thread thread;
  bool running = false;
  std::atomic<bool> stopping{false};

  // Changed on the server's thread only, under `mutex` so that stats() can read them.
  mutable std::recursive_mutex mutex;
  std::map<Hdl, Client, std::owner_less<Hdl>> clients;
  std::map<std::uint32_t, ChannelInfo> channels;
  std::map<std::uint32_t, Latched> latched;
  std::uint64_t connections = 0, refused = 0, sent = 0, dropped = 0;
  std::atomic<std::uint64_t> pump_errors{0};

  void sendText(Hdl h, const json& j) {
    websocketpp::lib::error_code ec;
    ws.send(h, j.dump(), websocketpp::frame::opcode::text, ec);
  }
  void sendStatus(Hdl h, int level, const std::string& message) {
    sendText(h, json{{"op", "status"}, {"level", level}, {"message", message}});
  }

  /// Sends `frame` with its subscription id set to `sub`, unless the client's queue is full.
  void sendFrame(Hdl h, Client& c, std::string& frame, std::uint32_t sub) {
    websocketpp::lib::error_code ec;
    const auto con = ws.get_con_from_hdl(h, ec);
    if (ec || !con) return;
    if (con->get_buffered_amount() + frame.size() > settings.client_queue_bytes) {
      ++c.dropped;
      ++dropped;
      return;
    }
    putLe(frame, 1, sub, 4);
    // A connection that is closing (a client that just left) refuses: not an error of the server.
    if (con->send(frame.data(), frame.size(), websocketpp::frame::opcode::binary)) return;
    ++c.sent;
    ++sent;
  }

  bool validate(Hdl h) {
    const auto con = ws.get_con_from_hdl(h);
    const auto& offered = con->get_requested_subprotocols();
    if (std::find(offered.begin(), offered.end(), kSubprotocol) == offered.end()) {
      std::lock_guard<std::recursive_mutex> lock(mutex);
      ++refused;
      con->set_status(websocketpp::http::status_code::bad_request);
      con->set_body(std::string("this server speaks the WebSocket subprotocol ") + kSubprotocol + " only\n");
      return false;
    }
    con->select_subprotocol(kSubprotocol);
    return true;
  }

  void onOpen(Hdl h) {
    const auto con = ws.get_con_from_hdl(h);
    json channels_json = json::array();
    {
      std::lock_guard<std::recursive_mutex> lock(mutex);
      ++connections;
      clients[h] = Client{con->get_remote_endpoint(), {}, 0, 0};
      for (const auto& [id, c] : channels) channels_json.push_back(channelJson(c));
    }
    sendText(h, json{{"op", "serverInfo"},
                     {"name", settings.name},
                     {"capabilities", json::array()},
                     {"metadata", json::object()},
                     {"sessionId", std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                      std::chrono::system_clock::now().time_since_epoch())
                                                      .count())}});
    // The spec: at least one Advertise is sent to a new client, possibly with no channel yet.
    sendText(h, json{{"op", "advertise"}, {"channels", channels_json}});
  }

  void onClose(Hdl h) {
    std::lock_guard<std::recursive_mutex> lock(mutex);
    clients.erase(h);
  }

  void onMessage(Hdl h, WsServer::message_ptr msg) {
    if (msg->get_opcode() != websocketpp::frame::opcode::text) {
      sendStatus(h, 2, "binary client messages need the clientPublish or services capability, which this server "
                       "does not have");
      return;
    }
    json j;
    try {
      j = json::parse(msg->get_payload());
    } catch (const json::exception& e) {
      sendStatus(h, 2, std::string("not a JSON message: ") + e.what());
      return;
    }
    const std::string op = j.is_object() && j.contains("op") && j["op"].is_string() ? j["op"].get<std::string>() : "";
    try {
      if (op == "subscribe") {
        subscribe(h, j.at("subscriptions"));
      } else if (op == "unsubscribe") {
        unsubscribe(h, j.at("subscriptionIds"));
      } else {
        sendStatus(h, 1, "unsupported op '" + op + "' (this server has no capabilities beyond subscribe/unsubscribe)");
      }
    } catch (const json::exception& e) {
      sendStatus(h, 2, "malformed '" + op + "': " + e.what());
    }
  }

  void subscribe(Hdl h, const json& subs) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> added;  // (subscription, channel)
    std::vector<std::string> errors;
    {
      std::lock_guard<std::recursive_mutex> lock(mutex);
      auto it = clients.find(h);
      if (it == clients.end()) return;
      for (const auto& s : subs) {
        const auto id = s.at("id").get<std::uint32_t>();
        const auto ch = s.at("channelId").get<std::uint32_t>();
        if (channels.count(ch) == 0) {
          errors.push_back("subscription " + std::to_string(id) + ": no channel " + std::to_string(ch));
        } else if (it->second.subscriptions.count(id) != 0) {
          errors.push_back("subscription id " + std::to_string(id) + " is in use");
        } else if (std::any_of(it->second.subscriptions.begin(), it->second.subscriptions.end(),
                               [&](const auto& kv) { return kv.second == ch; })) {
          errors.push_back("channel " + std::to_string(ch) + " is subscribed already");
        } else {
          it->second.subscriptions[id] = ch;
          added.emplace_back(id, ch);
        }
      }
    }
    for (const auto& e : errors) sendStatus(h, 2, e);
    // A latched channel's latest message goes to the new subscription at once.
    std::lock_guard<std::recursive_mutex> lock(mutex);
    auto it = clients.find(h);
    if (it == clients.end()) return;
    for (const auto& [sub, ch] : added) {
      const auto l = latched.find(ch);
      if (l != latched.end()) sendFrame(h, it->second, l->second.frame, sub);
    }
  }

  void unsubscribe(Hdl h, const json& ids) {
    std::lock_guard<std::recursive_mutex> lock(mutex);
    auto it = clients.find(h);
    if (it == clients.end()) return;
    for (const auto& id : ids) it->second.subscriptions.erase(id.get<std::uint32_t>());
  }

  bool anySubscription() const {
    std::lock_guard<std::recursive_mutex> lock(mutex);
    for (const auto& [h, c] : clients)
      if (!c.subscriptions.empty()) return true;
    return false;
  }

  void armTimer() {
    // Nobody subscribed: nothing to send, so the thread wakes rarely (it shares the cores with the
    // loop); the first pump after a subscription comes within 50 ms.
    timer->expires_after(anySubscription() ? settings.pump_period
                                           : std::max<std::chrono::microseconds>(settings.pump_period,
                                                                                 std::chrono::milliseconds(50)));
    timer->async_wait([this](const asio::error_code& ec) {
      if (ec || stopping.load()) return;
      try {
        if (pump) pump();
      } catch (const std::exception&) {
        ++pump_errors;
      }
      armTimer();
    });
  }
};

FoxgloveServer::FoxgloveServer(const ServerSettings& settings) : impl_(std::make_unique<Impl>()) {
  auto& s = *impl_;
  s.settings = settings;
  asio::error_code aec;
  const auto address = asio::ip::make_address(settings.address, aec);
  if (aec) throw std::invalid_argument("--address '" + settings.address + "' is not an IP address (" + aec.message() + ")");
  if (settings.port < 0 || settings.port > 65535)
    throw std::invalid_argument("--port " + std::to_string(settings.port) + " is not a TCP port (0..65535)");
  s.ws.clear_access_channels(websocketpp::log::alevel::all);
  s.ws.clear_error_channels(websocketpp::log::elevel::all);
  s.ws.set_error_channels(websocketpp::log::elevel::fatal);
  websocketpp::lib::error_code ec;
  s.ws.init_asio(ec);
  if (ec) throw std::runtime_error("cannot start the WebSocket server: " + ec.message());
  s.ws.set_validate_handler([&s](Hdl h) { return s.validate(h); });
  s.ws.set_open_handler([&s](Hdl h) { s.onOpen(h); });
  s.ws.set_close_handler([&s](Hdl h) { s.onClose(h); });
  s.ws.set_fail_handler([&s](Hdl h) { s.onClose(h); });
  s.ws.set_message_handler([&s](Hdl h, WsServer::message_ptr m) { s.onMessage(h, m); });
  s.ws.set_close_handshake_timeout(500);
  // Without SO_REUSEADDR a restarted bridge could not listen while the old connections linger in
  // TIME_WAIT; a port another program listens on still fails below.
  s.ws.set_reuse_addr(true);
  s.ws.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(settings.port)), ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + settings.address + ":" + std::to_string(settings.port) + ": " +
                             ec.message() + (settings.port != 0 ? " (is another bridge running? choose a port)" : ""));
  const auto local = s.ws.get_local_endpoint(aec);
  port_ = aec ? settings.port : local.port();
  s.ws.start_accept(ec);
  if (ec) throw std::runtime_error("cannot accept connections: " + ec.message());
  s.timer = std::make_unique<asio::steady_timer>(s.ws.get_io_service());
}

FoxgloveServer::~FoxgloveServer() { stop(); }

void FoxgloveServer::start(std::function<void()> pump) {
  auto& s = *impl_;
  if (s.running) return;
  s.pump = std::move(pump);
  s.running = true;
  s.armTimer();
  s.thread = std::thread([&s] {
    // A handler that throws (a connection gone between two calls) costs that event only.
    while (!s.stopping.load()) {
      try {
        s.ws.run();
        break;
      } catch (const std::exception&) {
        ++s.pump_errors;
      }
    }
  });
}

void FoxgloveServer::stop() {
  auto& s = *impl_;
  if (s.stopping.exchange(true)) return;
  if (!s.running) return;
  asio::post(s.ws.get_io_service(), [&s] {
    websocketpp::lib::error_code ec;
    s.ws.stop_listening(ec);
    s.timer->cancel();
    std::vector<Hdl> open;
    {
      std::lock_guard<std::recursive_mutex> lock(s.mutex);
      for (const auto& [h, c] : s.clients) open.push_back(h);
    }
    for (const auto& h : open) s.ws.close(h, websocketpp::close::status::going_away, "server stopping", ec);
  });
  // The close handshakes, then the loop ends (bounded: a client that never answers is cut).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(700);
  for (;;) {
    {
      std::lock_guard<std::recursive_mutex> lock(s.mutex);
      if (s.clients.empty()) break;
    }
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  s.ws.stop();
  if (s.thread.joinable()) s.thread.join();
}

void FoxgloveServer::advertise(const ChannelInfo& channel) {
  auto& s = *impl_;
  asio::post(s.ws.get_io_service(), [&s, channel] {
    std::vector<Hdl> open;
    {
      std::lock_guard<std::recursive_mutex> lock(s.mutex);
      s.channels[channel.id] = channel;
      for (const auto& [h, c] : s.clients) open.push_back(h);
    }
    const json msg = {{"op", "advertise"}, {"channels", json::array({channelJson(channel)})}};
    for (const auto& h : open) s.sendText(h, msg);
  });
}

void FoxgloveServer::broadcast(std::uint32_t channel, std::uint64_t receive_time_ns, const std::uint8_t* payload,
                               std::size_t size) {
  auto& s = *impl_;
  std::lock_guard<std::recursive_mutex> lock(s.mutex);
  std::string frame;
  for (auto& [h, c] : s.clients)
    for (const auto& [sub, ch] : c.subscriptions) {
      if (ch != channel) continue;
      if (frame.empty()) frame = messageFrame(receive_time_ns, payload, size);
      s.sendFrame(h, c, frame, sub);
    }
}

std::vector<std::uint32_t> FoxgloveServer::subscribedChannels() const {
  const auto& s = *impl_;
  std::lock_guard<std::recursive_mutex> lock(s.mutex);
  std::vector<std::uint32_t> out;
  for (const auto& [h, c] : s.clients)
    for (const auto& [sub, ch] : c.subscriptions) out.push_back(ch);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool FoxgloveServer::hasSubscribers(std::uint32_t channel) const {
  const auto& s = *impl_;
  std::lock_guard<std::recursive_mutex> lock(s.mutex);
  for (const auto& [h, c] : s.clients)
    for (const auto& [sub, ch] : c.subscriptions)
      if (ch == channel) return true;
  return false;
}

void FoxgloveServer::setLatched(std::uint32_t channel, std::uint64_t receive_time_ns, const std::uint8_t* payload,
                                std::size_t size) {
  auto& s = *impl_;
  std::lock_guard<std::recursive_mutex> lock(s.mutex);
  s.latched[channel] = Impl::Latched{receive_time_ns, messageFrame(receive_time_ns, payload, size)};
}

ServerStats FoxgloveServer::stats() const {
  const auto& s = *impl_;
  std::lock_guard<std::recursive_mutex> lock(s.mutex);
  ServerStats out;
  out.connections = s.connections;
  out.refused = s.refused;
  out.sent = s.sent;
  out.dropped = s.dropped;
  out.pump_errors = s.pump_errors.load();
  for (const auto& [h, c] : s.clients)
    out.clients.push_back(ClientStats{c.remote, c.sent, c.dropped, static_cast<int>(c.subscriptions.size())});
  return out;
}

}  // namespace walk::foxglove_bridge
