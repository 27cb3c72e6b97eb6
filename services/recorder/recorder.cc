#include "services/recorder/recorder.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "common/dds/msg_json.hpp"
#include "common/dds/topics.hpp"
#include "walk_ros2_msgs.hpp"

namespace walk::recorder {

namespace {

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

constexpr const char* kPlainTypePrefix = "walk::msg::";
constexpr const char* kRos2TopicPrefix = "/walk/";

bool isWalkMsgType(const std::string& type_name) {
  return type_name.rfind(kPlainTypePrefix, 0) == 0 && dds::isKnownType(type_name);
}

/// "walk::msg::X" -> "X".
std::string shortName(const std::string& type_name) {
  return type_name.substr(std::char_traits<char>::length(kPlainTypePrefix));
}

/// The generated ros2msg definition of walk::msg::X, or nullptr.
const char* ros2Definition(const std::string& type_name) {
  const std::string n = shortName(type_name);
  for (const auto& d : walk::msg::kRos2MsgDefinitions)
    if (n == d.name) return d.definition;
  return nullptr;
}

void appendDuration(std::ostringstream& os, const char* key, double seconds) {
  // rmw's RMW_DURATION_INFINITE, as rosbag2 writes an unset duration.
  std::int64_t sec = 9223372036, nsec = 854775807;
  if (seconds > 0.0 && seconds < 9.2e9) {
    sec = static_cast<std::int64_t>(seconds);
    nsec = static_cast<std::int64_t>((seconds - static_cast<double>(sec)) * 1e9 + 0.5);
    if (nsec >= 1000000000) ++sec, nsec -= 1000000000;
  }
  os << "  " << key << ":\n    sec: " << sec << "\n    nsec: " << nsec << "\n";
}

}  // namespace

const char* to_string(Profile p) { return p == Profile::kRos2 ? "ros2" : "omgidl"; }

Profile parseProfile(const std::string& s) {
  if (s == "omgidl") return Profile::kOmgIdl;
  if (s == "ros2") return Profile::kRos2;
  throw std::invalid_argument("--profile: expected omgidl or ros2, got '" + s + "'");
}

std::string offeredQosProfilesYaml(const std::vector<dds::DiscoveredEndpoint>& writers) {
  std::ostringstream os;
  for (const auto& w : writers) {
    os << "- history: 3\n  depth: 0\n  reliability: " << (w.reliable ? 1 : 2)
       << "\n  durability: " << (w.transient_local ? 1 : 2) << "\n";
    appendDuration(os, "deadline", w.deadline_s);
    appendDuration(os, "lifespan", 0.0);
    os << "  liveliness: 1\n";
    appendDuration(os, "liveliness_lease_duration", w.lease_s);
    os << "  avoid_ros_namespace_conventions: false\n";
  }
  return os.str();
}

Recorder::Recorder(const RecorderConfig& config)
    : config_(config),
      participant_("walk-recorder", dds::optionsFromEnvironment(config.domain, config.no_shm)),
      status_participant_("walk-recorder-status", dds::optionsFromEnvironment(config.domain, config.no_shm)),
      monitor_(participant_),
      status_(status_participant_, "walk-recorder") {
  status_.publish(dds::status::kStarting);
  mcap::WriterOptions options;
  if (config_.profile == Profile::kRos2) options.profile = "ros2";
  writer_.open(config_.out, options);
  started_ = std::chrono::steady_clock::now();
  last_progress_ = started_;
}

Recorder::~Recorder() {
  try {
    finish();
  } catch (...) {
  }
}

void Recorder::start() {
  status_.publish(dds::status::kStarting);
  announceWhenReady();
}

void Recorder::announceWhenReady() {
  if (announced_ready_) return;
  for (const auto& t : config_.expect) {
    const auto it = streams_.find(t);
    if (it == streams_.end() || !it->second.reader || it->second.reader->matched() < 1) return;
  }
  announced_ready_ = true;
  status_.publish(dds::status::kReady);
}

bool Recorder::wanted(const std::string& topic) const {
  return config_.topics.empty() || std::find(config_.topics.begin(), config_.topics.end(), topic) != config_.topics.end();
}

bool Recorder::recordable(const std::string& type_name) const {
  return config_.profile != Profile::kRos2 || (isWalkMsgType(type_name) && ros2Definition(type_name) != nullptr);
}

std::uint16_t Recorder::schemaFor(const std::string& type_name) {
  const char* schema = dds::omgidlSchema(type_name);
  if (schema == nullptr) return 0;
  auto it = schemas_.find(type_name);
  if (it != schemas_.end()) return it->second;
  const std::uint16_t id =
      config_.profile == Profile::kRos2
          ? writer_.addSchema(std::string(walk::msg::kRos2Package) + "/msg/" + shortName(type_name), "ros2msg",
                              ros2Definition(type_name))
          : writer_.addSchema(type_name, "omgidl", schema);
  schemas_[type_name] = id;
  return id;
}

void Recorder::discover() {
  const auto endpoints = monitor_.endpoints();
  std::map<std::string, bool> topics;
  for (const auto& e : endpoints) {
    if (e.is_writer && wanted(e.topic)) topics[e.topic] = true;
  }
  for (const auto& [topic, unused] : topics) {
    auto rt = dds::rawTopicFor(endpoints, topic);
    if (!rt || !recordable(rt->type_name)) continue;
    if (config_.live) {
      const auto kind = dds::kindOfTopic(topic);
      if (kind == dds::TopicKind::kState || kind == dds::TopicKind::kOwnedState) rt->transient_local = false;
    }
    auto it = streams_.find(topic);
    if (it != streams_.end()) {
      const auto& cur = it->second.reader->topic();
      if (cur.type_name != rt->type_name) continue;  // a second type on one topic: keep the first
      // A new writer with weaker QoS than the reader asks for would never match: subscribe again
      // with the weaker QoS (keeps the channel).
      const bool weaker = (cur.reliable && !rt->reliable) || (cur.transient_local && !rt->transient_local);
      if (!weaker) continue;
      drain();
      rt->reliable = cur.reliable && rt->reliable;
      rt->transient_local = cur.transient_local && rt->transient_local;
      it->second.reader.reset();
      it->second.reader = std::make_unique<dds::RawReader>(participant_, *rt);
      if (config_.verbose) std::cerr << "walk-recorder: resubscribed " << topic << " with weaker QoS\n";
      continue;
    }
    Stream s;
    s.reader = std::make_unique<dds::RawReader>(participant_, *rt);
    std::map<std::string, std::string> meta = {
        {"dds.type_name", rt->type_name},
        {"dds.reliability", rt->reliable ? "reliable" : "best_effort"},
        {"dds.durability", rt->transient_local ? "transient_local" : "volatile"},
        {"dds.keyed", rt->keyed ? "true" : "false"},
        {"dds.ownership", rt->exclusive_ownership ? "exclusive" : "shared"},
    };
    if (config_.profile == Profile::kRos2) {
      std::vector<dds::DiscoveredEndpoint> writers;
      for (const auto& e : endpoints)
        if (e.is_writer && e.topic == topic && e.type_name == rt->type_name) writers.push_back(e);
      meta = {{"offered_qos_profiles", offeredQosProfilesYaml(writers)}, {"dds.type_name", rt->type_name}};
      s.channel = writer_.addChannel(schemaFor(rt->type_name), kRos2TopicPrefix + topic, "cdr", meta);
    } else {
      s.channel = writer_.addChannel(schemaFor(rt->type_name), topic, "cdr", meta);
    }
    if (config_.verbose) {
      std::cerr << "walk-recorder: recording " << topic << " (" << rt->type_name << ")\n";
    }
    streams_.emplace(topic, std::move(s));
  }
}

void Recorder::drain() {
  struct Item {
    std::int64_t log;
    Stream* stream;
    dds::RawSample sample;
  };
  std::vector<Item> batch;
  for (auto& [topic, s] : streams_) {
    dds::RawSample sample;
    while (s.reader->take(sample)) {
      // A reliable reader hands one writer's samples over in order, but a sample repaired after a
      // loss carries the later time of its retransmission: ordering a stream by reception time
      // would put it after samples it precedes. Log times stay monotonic per stream, so the merge
      // across streams below keeps each stream in the order it was taken.
      std::int64_t log = sample.meta.reception_time_ns > 0 ? sample.meta.reception_time_ns : nowNs();
      log = std::max(log, s.last_log_ns);
      s.last_log_ns = log;
      batch.push_back(Item{log, &s, std::move(sample)});
    }
  }
  std::stable_sort(batch.begin(), batch.end(), [](const Item& a, const Item& b) { return a.log < b.log; });
  for (auto& item : batch) {
    const std::int64_t pub = item.sample.meta.source_time_ns > 0 ? item.sample.meta.source_time_ns : item.log;
    writer_.write(item.stream->channel, item.stream->sequence++, static_cast<std::uint64_t>(item.log),
                  static_cast<std::uint64_t>(pub), item.sample.payload.data(), item.sample.payload.size());
    ++item.stream->count;
  }
}

void Recorder::checkSilentStreams() {
  // Once the pipeline flows (some stream has 300 samples), every expected stream must have
  // delivered something: the plant's state, the plans, the commands arrive every tick and the
  // footstep plan and a push are TRANSIENT_LOCAL. A subscribed stream that stays empty is a
  // channel that discovery reports matched but that delivers nothing (seen with DDS Security
  // and Fast DDS 2.9.1): the recording would be incomplete. With security this is a failure
  // ("secure matching incomplete", walk-launch --secure then starts the run again), without
  // security a degraded status.
  if (silent_checked_ || !announced_ready_ || config_.expect.empty()) return;
  std::uint64_t most = 0;
  std::string busiest;
  for (const auto& [topic, s] : streams_)
    if (topic != dds::topics::kStatus && s.count > most) most = s.count, busiest = topic;
  if (most < 300) return;
  std::string silent;
  for (const auto& t : config_.expect) {
    const auto it = streams_.find(t);
    if (it == streams_.end() || it->second.count == 0) silent += (silent.empty() ? "" : ", ") + t;
  }
  if (silent.empty()) {
    silent_checked_ = true;
    return;
  }
  // A writer discovered late (its match with this reader can come after the chain is running;
  // TRANSIENT_LOCAL writers then replay what the reader missed) is not a silent channel: judge
  // only what is still empty 2 s of wall time after it was first seen empty.
  const auto now = std::chrono::steady_clock::now();
  if (!silent_since_) silent_since_ = now;
  if (now - *silent_since_ < std::chrono::seconds(2)) return;
  silent_checked_ = true;
  const std::string msg = "nothing received on " + silent + " while " + busiest + " has " + std::to_string(most) +
                          " samples, 2 s after it was first seen empty (the writer never reached this reader)";
  const bool secure = !participant_.securityIdentity().empty();
  std::cerr << "walk-recorder: " << (secure ? "error: secure matching incomplete: " : "warning: ") << msg << std::endl;
  status_.publishError(secure ? dds::status::kFailed : dds::status::kDegraded,
                       secure ? "secure matching incomplete: " + msg : msg);
}

void Recorder::progress() {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_progress_ < config_.progress_period) return;
  last_progress_ = now;
  // "running" only once ready: a plant that waits for the recorder takes running as ready.
  status_.publish(announced_ready_ ? dds::status::kRunning : dds::status::kStarting, writer_.messageCount(),
                  std::chrono::duration<double>(now - started_).count());
  if (!config_.verbose) return;
  std::ostringstream os;
  os << "walk-recorder: " << std::fixed;
  os.precision(1);
  os << std::chrono::duration<double>(now - started_).count() << " s";
  for (const auto& [topic, s] : streams_) os << "  " << topic << "=" << s.count;
  if (const auto d = dropped(); d > 0) os << "  dropped=" << d;
  for (const auto& [topic, s] : streams_)
    if (const auto r = s.reader->rejected(); r > 0) os << "  rejected(" << topic << ")=" << r;
  std::cerr << os.str() << std::endl;
}

bool Recorder::step(std::chrono::milliseconds wait) {
  const auto gen = participant_.waitDiscoveryChange(seen_generation_, wait);
  if (gen != seen_generation_) {
    seen_generation_ = gen;
    discover();
  }
  drain();
  announceWhenReady();
  checkSilentStreams();
  writer_.maybeFlush();
  progress();
  if (config_.duration_s > 0.0) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    if (elapsed >= config_.duration_s) return false;
  }
  return true;
}

void Recorder::finish() {
  if (finished_) return;
  finished_ = true;
  drain();
  writer_.close();
  status_.publish(dds::status::kDone, writer_.messageCount(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count());
  status_.writer().waitForAcknowledgments(std::chrono::milliseconds(500));
}

std::map<std::string, std::uint64_t> Recorder::counts() const {
  std::map<std::string, std::uint64_t> out;
  for (const auto& [topic, s] : streams_) out[topic] = s.count;
  return out;
}

std::uint64_t Recorder::dropped() const {
  std::uint64_t d = 0;
  for (const auto& [topic, s] : streams_) d += s.reader->dropped();
  return d;
}

}  // namespace walk::recorder
