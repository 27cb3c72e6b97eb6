#include "services/foxglove_bridge/bridge.hpp"

#include <algorithm>
#include <iostream>
#include <set>
#include <sstream>

#include "common/dds/msg_json.hpp"
#include "common/dds/topics.hpp"

namespace walk::foxglove_bridge {

namespace {

std::uint64_t nowNs() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

}  // namespace

Bridge::Bridge(const BridgeConfig& config)
    : config_(config),
      participant_("walk-foxglove-bridge", dds::optionsFromEnvironment(config.domain, config.no_shm)),
      status_participant_("walk-foxglove-bridge-status", dds::optionsFromEnvironment(config.domain, config.no_shm)),
      monitor_(participant_),
      status_(status_participant_, "walk-foxglove-bridge"),
      server_(config.server) {
  status_.publish(dds::status::kStarting);
  started_ = last_progress_ = std::chrono::steady_clock::now();
}

Bridge::~Bridge() {
  try {
    finish();
  } catch (...) {
  }
}

void Bridge::start() {
  server_.start([this] { pump(); });
  status_.publish(dds::status::kReady);
}

bool Bridge::wanted(const std::string& topic) const {
  return config_.topics.empty() || std::find(config_.topics.begin(), config_.topics.end(), topic) != config_.topics.end();
}

void Bridge::discover() {
  const auto endpoints = monitor_.endpoints();
  std::set<std::string> topics;
  for (const auto& e : endpoints)
    if (e.is_writer && wanted(e.topic)) topics.insert(e.topic);
  for (const auto& topic : topics) {
    if (channels_.count(topic) != 0 || skipped_.count(topic) != 0) continue;
    const auto rt = dds::rawTopicFor(endpoints, topic);
    if (!rt) continue;
    const char* schema = dds::omgidlSchema(rt->type_name);
    if (schema == nullptr) {
      skipped_[topic] = rt->type_name;
      std::cerr << "walk-foxglove-bridge: not bridged: " << topic << " (" << rt->type_name
                << "): no IDL for this type, so no schema a client could decode it with" << std::endl;
      continue;
    }
    Channel c;
    c.info.id = next_channel_++;
    c.info.topic = topic;
    c.info.encoding = "cdr";
    c.info.schema_name = rt->type_name;
    c.info.schema = schema;
    c.info.schema_encoding = "omgidl";
    c.type_name = rt->type_name;
    c.latched = dds::kindOfTopic(topic) == dds::TopicKind::kPlan;
    c.totals.topic = topic;
    c.totals.type_name = rt->type_name;
    c.totals.channel = c.info.id;
    server_.advertise(c.info);
    if (config_.verbose)
      std::cerr << "walk-foxglove-bridge: channel " << c.info.id << ": " << topic << " (" << rt->type_name << ")"
                << std::endl;
    channels_.emplace(topic, std::move(c));
  }
}

void Bridge::syncSubscriptions() {
  const auto wanted_ids = server_.subscribedChannels();
  const auto subscribed = [&](std::uint32_t id) { return std::binary_search(wanted_ids.begin(), wanted_ids.end(), id); };
  std::vector<dds::DiscoveredEndpoint> endpoints;
  for (auto& [topic, c] : channels_) {
    if (subscribed(c.info.id) && c.stream == nullptr) {
      if (endpoints.empty()) endpoints = monitor_.endpoints();
      auto rt = dds::rawTopicFor(endpoints, topic);
      if (!rt) continue;  // its writers are gone; it is read once they are back
      // Plans, commands and status: KEEP_LAST 1 writers, which never wait for a reader, and the
      // client wants their latest sample (TRANSIENT_LOCAL). Everything else passively: no writer
      // of the loop ever waits for the bridge.
      const auto kind = dds::kindOfTopic(topic);
      if (kind != dds::TopicKind::kPlan && kind != dds::TopicKind::kStatus) *rt = dds::passiveTopic(*rt);
      auto s = std::make_unique<Stream>();
      s->reader = std::make_unique<dds::RawReader>(participant_, *rt, config_.reader_queue, 100);
      s->latched = c.latched;
      s->stats = c.totals;
      s->dropped_before = c.totals.dropped;
      c.stream = s.get();
      std::lock_guard<std::mutex> lock(streams_mutex_);
      streams_.push_back(std::move(s));
      if (config_.verbose)
        std::cerr << "walk-foxglove-bridge: reading " << topic << " (" << (rt->reliable ? "reliable" : "best effort")
                  << ")" << std::endl;
    } else if (!subscribed(c.info.id) && c.stream != nullptr) {
      std::unique_ptr<Stream> gone;
      {
        std::lock_guard<std::mutex> lock(streams_mutex_);
        const auto it = std::find_if(streams_.begin(), streams_.end(), [&](const auto& s) { return s.get() == c.stream; });
        gone = std::move(*it);
        streams_.erase(it);
      }
      c.totals = gone->stats;
      c.stream = nullptr;
      if (config_.verbose) std::cerr << "walk-foxglove-bridge: no client wants " << topic << " any more" << std::endl;
    }
  }
}

void Bridge::pump() {
  std::lock_guard<std::mutex> lock(streams_mutex_);
  dds::RawSample sample;
  for (auto& s : streams_) {
    const std::uint32_t ch = s->stats.channel;
    const bool subscribed = server_.hasSubscribers(ch);
    while (s->reader->take(sample)) {
      ++s->stats.received;
      const std::uint64_t t = sample.meta.reception_time_ns > 0 ? static_cast<std::uint64_t>(sample.meta.reception_time_ns)
                                                                 : nowNs();
      if (s->latched) server_.setLatched(ch, t, sample.payload.data(), sample.payload.size());
      if (subscribed) server_.broadcast(ch, t, sample.payload.data(), sample.payload.size());
    }
    s->stats.dropped = s->dropped_before + s->reader->dropped();
  }
}

void Bridge::progress() {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_progress_ < config_.progress_period) return;
  last_progress_ = now;
  const auto st = server_.stats();
  const double elapsed = std::chrono::duration<double>(now - started_).count();
  status_.publish(dds::status::kRunning, st.sent, elapsed);
  if (!config_.verbose) return;
  std::ostringstream os;
  os << "walk-foxglove-bridge: " << static_cast<int>(elapsed) << " s, " << st.clients.size() << " clients, sent "
     << st.sent << ", dropped for slow clients " << st.dropped;
  for (const auto& c : st.clients)
    os << "  [" << c.remote << " subs=" << c.subscriptions << " sent=" << c.sent << " dropped=" << c.dropped << "]";
  std::cerr << os.str() << std::endl;
}

void Bridge::step(std::chrono::milliseconds wait) {
  const auto gen = participant_.waitDiscoveryChange(seen_generation_, wait);
  if (gen != seen_generation_) {
    seen_generation_ = gen;
    discover();
  }
  syncSubscriptions();
  progress();
}

void Bridge::finish() {
  if (finished_) return;
  finished_ = true;
  const auto st = server_.stats();
  server_.stop();
  std::cerr << "walk-foxglove-bridge: " << st.connections << " connections, " << st.sent << " messages sent, "
            << st.dropped << " dropped for slow clients";
  for (const auto& t : topics())
    if (t.dropped > 0) std::cerr << ", " << t.dropped << " of " << t.topic << " dropped (reader queue full)";
  std::cerr << std::endl;
  status_.publish(dds::status::kDone, st.sent,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count());
  status_.writer().waitForAcknowledgments(std::chrono::milliseconds(300));
}

std::vector<TopicStats> Bridge::topics() const {
  std::lock_guard<std::mutex> lock(streams_mutex_);
  std::vector<TopicStats> out;
  for (const auto& [topic, c] : channels_) out.push_back(c.stream != nullptr ? c.stream->stats : c.totals);
  return out;
}

}  // namespace walk::foxglove_bridge
