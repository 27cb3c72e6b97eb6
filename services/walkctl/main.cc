// walkctl: topics | echo | status | walk | stop | push (see --help of each).
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/dds/discovery_monitor.hpp"
#include "common/dds/msg_json.hpp"
#include "common/dds/naming.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/raw.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/trace.hpp"
#include "common/dds/writer.hpp"
#include "services/walkctl/walkctl.hpp"

namespace {

using namespace std::chrono_literals;
namespace dds = walk::dds;

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

std::chrono::milliseconds ms(double s) { return std::chrono::milliseconds(static_cast<long long>(s * 1000.0)); }

std::uint32_t freshId() {
  return static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count() &
      0x7FFFFFFF);
}

/// walkctl's participant: UDP on loopback, no shared memory. A new participant takes the lowest
/// free participant id, so every walkctl of a running system takes the same one and opens the
/// same shared-memory port as the walkctl before it. Fast DDS 2.9.1 (Debian 12) then may drop and
/// recreate that port's segment while the running services still write to the one they mapped
/// (eProsima/Fast-DDS#4728, fixed after 2.9): they discover walkctl through the multicast
/// announcements but nothing they send it arrives, so it matches none of their endpoints, or only
/// some. Seen in a soak: after a while every `walkctl status` saw no service, and a walk command
/// reached the planner but not the recorder, whose writer side never matched it. UDP ports are
/// the kernel's and are not left behind.
dds::ParticipantOptions ctlOptions(int domain) { return dds::optionsFromEnvironment(domain, true); }

void checkSeconds(const char* name, double v) {
  if (!std::isfinite(v) || v < 0.0 || v > 3600.0) {
    throw std::invalid_argument(std::string(name) + ": expected seconds in [0, 3600], got " + std::to_string(v));
  }
}

int cmdTopics(int domain, double wait) {
  checkSeconds("--wait", wait);
  dds::Participant p("walkctl", ctlOptions(domain));
  dds::DiscoveryMonitor monitor(p);
  std::this_thread::sleep_for(ms(wait));
  const auto topics = monitor.topics();
  std::size_t wt = 5;
  std::size_t wy = 4;
  for (const auto& t : topics) {
    wt = std::max(wt, t.topic.size());
    wy = std::max(wy, t.type_name.size());
  }
  std::cout << std::left << std::setw(static_cast<int>(wt + 2)) << "TOPIC" << std::setw(static_cast<int>(wy + 2))
            << "TYPE" << std::setw(9) << "WRITERS" << "READERS\n";
  for (const auto& t : topics) {
    std::cout << std::left << std::setw(static_cast<int>(wt + 2)) << t.topic << std::setw(static_cast<int>(wy + 2))
              << t.type_name << std::setw(9) << t.writers << t.readers << "\n";
  }
  return 0;
}

// Where echo starts. By default from now, as `ros2 topic echo` does: state streams (their writers
// keep the last 5000 samples for late joiners) are read VOLATILE, so the first sample printed is
// the next one written; plans, commands and status keep only their latest sample, which is
// current, so those stay TRANSIENT_LOCAL. With `history`, the writers' durability is matched and
// everything they keep is replayed first.
bool echoReadsHistory(const std::string& topic, bool history) {
  if (history) return true;
  const auto kind = dds::kindOfTopic(topic);
  return kind == dds::TopicKind::kPlan || kind == dds::TopicKind::kStatus;
}

int cmdEcho(int domain, const std::string& topic, int count, double timeout, bool history) {
  if (count < 0) throw std::invalid_argument("--count: expected an integer >= 0 (0: no limit), got " + std::to_string(count));
  checkSeconds("--timeout", timeout);
  dds::Participant p("walkctl", ctlOptions(domain));
  dds::DiscoveryMonitor monitor(p);
  const auto deadline = std::chrono::steady_clock::now() + (timeout > 0 ? ms(timeout) : std::chrono::hours(24 * 365));
  auto remaining = [&] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  };
  while (!g_stop && !monitor.waitForTopic(topic, 1, 0, std::min<std::chrono::milliseconds>(remaining(), 200ms))) {
    if (remaining().count() <= 0) {
      std::cerr << "walkctl echo: no writer on '" << topic << "' within " << timeout << " s\n";
      return 3;
    }
  }
  if (g_stop) return 0;
  auto rt = dds::rawTopicFor(monitor.endpoints(), topic);
  if (!rt) return 3;
  rt->transient_local = rt->transient_local && echoReadsHistory(topic, history);
  const bool known = dds::isKnownType(rt->type_name);
  if (!known) {
    std::cerr << "walkctl echo: type '" << rt->type_name << "' of '" << topic
              << "' is not one of ours; printing the CDR bytes in hex\n";
  }
  // With --history the reader holds a state stream's whole history (5000), so the replay keeps
  // its oldest samples.
  dds::RawReader reader(p, *rt, 20000, history ? 5000 : 1000);
  int printed = 0;
  while (!g_stop && (count == 0 || printed < count)) {
    const auto left = remaining();
    if (left.count() <= 0) break;
    dds::RawSample s;
    if (!reader.waitForSample(s, std::min<std::chrono::milliseconds>(left, 200ms))) continue;
    nlohmann::json j;
    if (known) {
      auto decoded = dds::decodeToJson(rt->type_name, s.payload.data(), s.payload.size());
      if (!decoded) {
        std::cerr << "walkctl echo: a sample of " << s.payload.size() << " bytes does not decode as "
                  << rt->type_name << "\n";
        continue;
      }
      j = std::move(*decoded);
    } else {
      static const char* hex = "0123456789abcdef";
      std::string h;
      for (auto b : s.payload) {
        h += hex[b >> 4];
        h += hex[b & 15];
      }
      j = {{"type", rt->type_name}, {"size", s.payload.size()}, {"cdr_hex", h}};
    }
    std::cout << j.dump() << std::endl;
    ++printed;
  }
  if (count > 0 && printed < count && !g_stop) {
    std::cerr << "walkctl echo: got " << printed << " of " << count << " samples within " << timeout << " s\n";
    return 3;
  }
  return 0;
}

int cmdStatus(int domain, double wait) {
  checkSeconds("--wait", wait);
  dds::Participant p("walkctl", ctlOptions(domain));
  dds::Reader<walk::msg::ServiceStatus> reader(p, dds::topics::kStatus);
  std::map<std::string, walk::msg::ServiceStatus> latest;
  const auto deadline = std::chrono::steady_clock::now() + ms(wait);
  walk::msg::ServiceStatus s;
  while (!g_stop && std::chrono::steady_clock::now() < deadline) {
    if (reader.waitForSample(s, 50ms)) latest[s.who()] = s;
  }
  while (reader.take(s)) latest[s.who()] = s;
  std::cout << std::left << std::setw(22) << "WHO" << std::setw(10) << "STATE" << std::setw(12) << "TICK"
            << std::setw(11) << "TIME" << std::setw(9) << "PID" << std::setw(12) << "LATENCY_US" << "LAST_ERROR\n";
  for (const auto& [who, st] : latest) {
    std::cout << std::left << std::setw(22) << who << std::setw(10) << st.state() << std::setw(12) << st.tick()
              << std::setw(11) << st.time() << std::setw(9) << st.pid() << std::setw(12) << st.latency_us()
              << st.last_error() << "\n";
  }
  return 0;
}

// How many readers of `topic` the services discovery has seen have: one per participant of a
// service that reads it (walk-planner and walk-recorder read walk/command; the plants, walk-viz and
// walk-recorder read injector/perturbation).
int expectedReaders(const dds::Participant& p, const std::string& topic) {
  static const std::map<std::string, std::set<std::string>> kReaders = {
      {dds::topics::kWalkCommand, {"walk-planner", "walk-recorder"}},
      {dds::topics::kPerturbation, {"walk-plant", "walk-lipm-plant", "walk-viz", "walk-recorder"}}};
  const auto it = kReaders.find(topic);
  if (it == kReaders.end()) return 0;
  int n = 0;
  for (const auto& d : p.participants()) n += it->second.count(d.name) ? 1 : 0;
  return n;
}

template <class T>
int publishAndWait(int domain, const char* topic, const T& sample, double wait, const char* what) {
  checkSeconds("--wait", wait);
  dds::Participant p("walkctl", ctlOptions(domain));
  dds::Writer<T> writer(p, topic);
  if (!writer.waitForMatched(1, ms(wait))) {
    std::cerr << "walkctl " << what << ": no reader of '" << topic << "' matched within " << wait
              << " s (is the service running on domain " << p.domainId() << "?)\n";
    return 2;
  }
  // The first reader to match may be a recorder. Wait until discovery has settled (the set of
  // participants seen has not changed for 0.75 s, three of every participant's announcement
  // periods (deploy/qos/walk_qos.xml), 2 s with DDS Security, where each participant is
  // seen only once authenticated, one after the other), then until the writer has matched every
  // reader discovery announced (with security each side finishes its own token exchange, so a
  // reader can be known well before it is matched). At most --wait seconds in all.
  {
    const auto until = std::chrono::steady_clock::now() + ms(wait);
    const auto settle = std::chrono::milliseconds(p.securityIdentity().empty() ? 750 : 2000);
    std::size_t n = p.participants().size();
    auto stable_since = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() < until && std::chrono::steady_clock::now() - stable_since < settle) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const std::size_t m = p.participants().size();
      if (m != n) {
        n = m;
        stable_since = std::chrono::steady_clock::now();
      }
    }
    // Also every participant seen whose service reads the topic: its reader may be announced only
    // once that participant has seen this one (discovery is not symmetric in time).
    const auto expected = [&] { return std::max(writer.discoveredRemoteReaders(), expectedReaders(p, topic)); };
    const auto deadline = std::max(until, std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
    while (writer.matched() < expected() && std::chrono::steady_clock::now() < deadline && !g_stop)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (writer.matched() < expected())
      std::cerr << "walkctl " << what << ": warning: '" << topic << "' matched " << writer.matched() << " of "
                << expected() << " readers expected (discovered readers, services seen that read it) within " << wait
                << " s; writing anyway\n";
  }
  if (dds::detail::traced("participants")) {
    std::string seen;
    for (const auto& d : p.participants()) seen += " " + d.name;
    dds::detail::trace("participants", std::string("walkctl ") + what + " writes, having seen" + seen);
  }
  if (!writer.write(sample)) {
    std::cerr << "walkctl " << what << ": write on '" << topic << "' failed\n";
    return 1;
  }
  if (!writer.waitForAcknowledgments(ms(wait))) {
    std::cerr << "walkctl " << what << ": the readers of '" << topic << "' did not acknowledge within " << wait
              << " s\n";
    return 2;
  }
  // A reader whose endpoint discovery comes only after the write (seen on a loaded machine: the
  // plant's perturbation reader matched after walkctl had gone, the recorder's before, and the
  // push was never applied) gets the sample from this writer's history (TRANSIENT_LOCAL) as long
  // as the writer lives: stay 1.5 s more (at most --wait), and wait for whoever matched meanwhile.
  {
    const int acked = writer.matched();
    const auto until = std::chrono::steady_clock::now() + std::min<std::chrono::milliseconds>(ms(wait), 1500ms);
    while (!g_stop && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(50ms);
    if (writer.matched() > acked && !writer.waitForAcknowledgments(ms(wait)))
      std::cerr << "walkctl " << what << ": a reader of '" << topic << "' matched late and did not acknowledge within "
                << wait << " s\n";
  }
  std::cout << nlohmann::json(sample).dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"walkctl: inspect and command the walking controller over DDS."};
  app.require_subcommand(1);
  int domain = -1;
  double wait = 2.0;

  auto addDomain = [&](CLI::App* sub) {
    sub->add_option("--domain", domain, "DDS domain id (default: env WALK_DOMAIN_ID, else 0)")
        ->check(CLI::Range(0, 232));
  };

  auto* topics = app.add_subcommand("topics", "topics, types, writer and reader counts on the domain");
  addDomain(topics);
  topics->add_option("--wait", wait, "discovery time [s]")->capture_default_str();

  std::string echo_topic;
  int echo_count = 0;
  double echo_timeout = 0.0;
  auto* echo = app.add_subcommand(
      "echo", "print samples of a topic as JSON lines, from the newest on (the latest plan, command or status, "
              "the next sample of a state stream)");
  addDomain(echo);
  echo->add_option("topic", echo_topic, "topic name, e.g. plant/state")->required();
  echo->add_option("--count", echo_count, "stop after n samples (0: no limit)")->capture_default_str();
  echo->add_option("--timeout", echo_timeout, "give up after s seconds (0: never)")->capture_default_str();
  bool echo_history = false;
  echo->add_flag("--history", echo_history,
                 "first replay what the writers keep (up to 5000 samples of a state stream); "
                 "default: start from the newest sample");

  auto* status = app.add_subcommand("status", "latest ServiceStatus of every service");
  addDomain(status);
  status->add_option("--wait", wait, "listening time [s]")->capture_default_str();

  walk::walkctl::WalkArgs wa;
  double cmd_wait = 5.0;
  auto* walkc = app.add_subcommand("walk", "publish a WalkCommand (defaults: the canonical walk)");
  addDomain(walkc);
  walkc->add_option("--steps", wa.steps, "number of steps")->capture_default_str();
  walkc->add_option("--step-length", wa.step_length, "forward distance per step [m]")->capture_default_str();
  walkc->add_option("--step-width", wa.step_width, "lateral distance between the feet centres [m]")->capture_default_str();
  walkc->add_option("--single-support", wa.single_support, "single support duration [s]")->capture_default_str();
  walkc->add_option("--double-support", wa.double_support, "double support duration [s]")->capture_default_str();
  walkc->add_option("--start-time", wa.start_time, "first lift-off [s]")->capture_default_str();
  walkc->add_option("--end-time", wa.end_time, "end of the final double support [s]")->capture_default_str();
  walkc->add_option("--first-stance", wa.first_stance, "stance foot of the first single support: left|right")->capture_default_str();
  walkc->add_option("--wait", cmd_wait, "wait this long for a reader [s]")->capture_default_str();

  auto* stop = app.add_subcommand("stop", "publish a stop WalkCommand");
  addDomain(stop);
  stop->add_option("--wait", cmd_wait, "wait this long for a reader [s]")->capture_default_str();

  walk::walkctl::PushArgs pa;
  auto* push = app.add_subcommand("push", "publish a Perturbation request (a side impact on the trunk)");
  addDomain(push);
  push->add_option("--fraction", pa.fraction, "impactor mass as a fraction of the robot mass")->required();
  push->add_option("--dir", pa.dir, "direction: 1 pushes towards +y, -1 towards -y")->capture_default_str();
  push->add_option("--model", pa.model, "impulse|impactor")->capture_default_str();
  push->add_option("--time", pa.time, "plant time of the impact [s] (<= now: now)")->capture_default_str();
  push->add_option("--robot-mass", pa.robot_mass, "robot mass [kg]")->capture_default_str();
  push->add_option("--drop-height", pa.drop_height, "impactor drop height [m]")->capture_default_str();
  push->add_option("--duration", pa.duration, "contact time of the impulse model [s]")->capture_default_str();
  push->add_option("--wait", cmd_wait, "wait this long for a reader [s]")->capture_default_str();

  bool ros2 = false;
  app.add_flag("--ros2", ros2, "ROS 2 names on the wire (rt/walk/..., walk_msgs::msg::dds_::..._); also WALK_DDS_NAMING=ros2");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  try {
    if (ros2) dds::setNaming(dds::Naming::kRos2);
    if (domain < 0) domain = dds::domainIdFromEnv();
    if (topics->parsed()) return cmdTopics(domain, wait);
    if (echo->parsed()) return cmdEcho(domain, echo_topic, echo_count, echo_timeout, echo_history);
    if (status->parsed()) return cmdStatus(domain, wait);
    if (walkc->parsed()) {
      const auto c = walk::walkctl::makeWalkCommand(wa, freshId());
      return publishAndWait(domain, dds::topics::kWalkCommand, c, cmd_wait, "walk");
    }
    if (stop->parsed()) {
      return publishAndWait(domain, dds::topics::kWalkCommand, walk::walkctl::makeStopCommand(freshId()), cmd_wait,
                            "stop");
    }
    if (push->parsed()) {
      const auto p = walk::walkctl::makePerturbation(pa, freshId());
      return publishAndWait(domain, dds::topics::kPerturbation, p, cmd_wait, "push");
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "walkctl: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "walkctl: " << e.what() << std::endl;
    return 1;
  }
  return 2;
}
