// A second DDS implementation: walk-cyclone-client (Cyclone DDS, types from Cyclone's idlc) joins
// a running system (Fast DDS) and must receive the CoM states and plans the recorder saw, and
// its walk command and perturbation must act on the system. References are independent of the
// client: the recording decoded with the Fast DDS types, the plant's own log, the LIPM physics
// (a jump of impulse / mass in the CoM velocity) and the footstep geometry of the command.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <thread>

#include "tests/integration/common/harness.hpp"
#include "common/dds/msg_json.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/types.hpp"
#include "common/mcap/mcap.hpp"
#include "tests/support/test_domain.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using walk::testing::start;

namespace {

using walk::testing::waitForPid;

const std::string kSrc = WALK_SOURCE_DIR;
const std::string kBin = WALK_BIN_DIR;

constexpr double kRobotMass = 58.0;    // plant.robot_mass default, what the LIPM plant divides by
constexpr double kPushAt = 3.5;        // plant time at which the client publishes the push
constexpr double kPushImpulse = 5.0;   // [N s]
constexpr double kWalkAt = 4.0;        // plant time at which the client publishes the walk
constexpr int kSteps = 3;
constexpr double kStepLength = 0.15;
constexpr double kScenarioStepLength = 0.2;  // the scenario's walk: 2 steps of 0.2 m

std::string outDir(const std::string& name) {
  const auto d = fs::path(WALK_TEST_OUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

/// "01107b9a.049fedaa.4e808f48.000001c1" (the client's log) -> "01.10.7b.9a.04.9f.ed.aa.4e.80.8f.48"
/// (how Fast DDS prints a GUID prefix).
std::string fastDdsPrefix(const std::string& cyclone_guid) {
  std::string hex;
  for (char c : cyclone_guid)
    if (c != '.') hex += c;
  std::string out;
  for (std::size_t i = 0; i + 1 < 24 && i + 1 < hex.size(); i += 2) {
    if (!out.empty()) out += '.';
    out += hex.substr(i, 2);
  }
  return out;
}

/// The samples of `topic` in the recording, in order, as JSON (Fast DDS decoding).
template <class T>
std::vector<json> recordedJson(const walk::mcap::McapFile& f, const std::string& topic) {
  std::vector<json> out;
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (ch == nullptr || ch->topic != topic) continue;
    T s;
    if (!walk::dds::decodeCdr(m.data, s)) {
      ADD_FAILURE() << "a recorded " << topic << " sample does not decode";
      continue;
    }
    out.push_back(json(s));
  }
  return out;
}

template <class T>
std::vector<T> recorded(const walk::mcap::McapFile& f, const std::string& topic) {
  std::vector<T> out;
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (ch == nullptr || ch->topic != topic) continue;
    T s;
    if (walk::dds::decodeCdr(m.data, s)) out.push_back(s);
  }
  return out;
}

/// The system in real time (with ROS 2 names on the wire if `ros2`: walk-launch --ros2 and
/// walk-cyclone-client --ros2), the client receiving and commanding it; checks below.
void clientAgainstSystem(bool ros2) {
  const std::string out = outDir(ros2 ? "cyclone-client-ros2" : "cyclone-client");
  const int domain = walk::testing::uniqueTestDomainId();
  // 11 s in real time: the scenario's 2 steps end at 3.0 s, then it stands until the client's
  // push (applied at ~3.8 s) and walk command (first lift-off at ~5.0 s, 3 steps of 0.15 m).
  const std::string scenario = out + "/scenario.yaml";
  {
    std::ofstream f(scenario);
    f << "name: cyclone-client\nduration: 11.0\nmpc: {scheme: qp}\nplant: {type: lipm, mode: realtime}\n"
      << "walk: {steps: 2, step_length: " << kScenarioStepLength << ", start_time: 1.5, end_time: 11.0}\n";
  }
  std::vector<std::string> launch_argv = {kSrc + "/deploy/launch.sh", scenario, "--out", out, "--realtime", "--domain",
                                         std::to_string(domain)};
  if (ros2) launch_argv.push_back("--ros2");
  auto launch = start(launch_argv, out + "/launch.txt");
  ASSERT_GT(waitForPid(out + "/pids.txt", "walk-lipm-plant", 30), 0) << walk::testing::readFile(out + "/launch.txt");
  // The shipped loopback configuration, with Cyclone's own trace of what it configured.
  const std::string config = out + "/walk_cyclone_traced.xml";
  {
    std::string xml = walk::testing::readFile(kSrc + "/deploy/qos/walk_cyclone.xml");
    const auto at = xml.find("</General>");
    ASSERT_NE(at, std::string::npos);
    xml.insert(at + 10, "<Tracing><Category>config,discovery</Category><OutputFile>" + out +
                            "/cyclone-trace.log</OutputFile></Tracing>");
    std::ofstream(config) << xml;
  }
  const std::string jsonl = out + "/cyclone.jsonl";
  std::vector<std::string> client_argv = {
      kBin + "/walk-cyclone-client", "--domain", std::to_string(domain), "--config", config, "--out", jsonl,
      "--push-at", std::to_string(kPushAt), "--push-impulse", std::to_string(kPushImpulse), "--walk-at",
      std::to_string(kWalkAt), "--steps", std::to_string(kSteps), "--step-length", std::to_string(kStepLength),
      "--walk-rest", "10", "--max-time", "60", "--idle-exit", "3"};
  if (ros2) client_argv.push_back("--ros2");
  auto client = start(client_argv, out + "/cyclone.txt");

  // What the Cyclone participant announces, seen from a Fast DDS participant (plain naming, so it
  // sees the names on the wire): loopback only, and its endpoints' topic and type names.
  std::vector<std::string> unicast, multicast;
  std::string cyclone_guid;
  std::map<std::string, std::string> cyclone_endpoints;  // topic -> type name
  {
    walk::dds::Participant probe("cyclone-probe", domain);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    const std::regex guid_re("participant ([0-9a-f.]+) on domain");
    while (std::chrono::steady_clock::now() < deadline && (unicast.empty() || cyclone_endpoints.size() < 4)) {
      std::smatch m;
      const std::string log = walk::testing::readFile(out + "/cyclone.txt");
      if (cyclone_guid.empty() && std::regex_search(log, m, guid_re)) cyclone_guid = fastDdsPrefix(m[1]);
      if (!cyclone_guid.empty()) {
        for (const auto& p : probe.participants()) {
          if (p.guid.rfind(cyclone_guid, 0) != 0) continue;
          unicast = p.unicast_locators;
          multicast = p.multicast_locators;
        }
        for (const auto& e : probe.endpoints())
          if (e.participant_guid.rfind(cyclone_guid, 0) == 0) cyclone_endpoints[e.topic] = e.type_name;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  const std::map<std::string, std::string> want_endpoints =
      ros2 ? std::map<std::string, std::string>{{"rt/walk/estimator/com_state", "walk_msgs::msg::dds_::ComState_"},
                                                {"rt/walk/mpc/com_plan", "walk_msgs::msg::dds_::ComPlan_"},
                                                {"rt/walk/walk/command", "walk_msgs::msg::dds_::WalkCommand_"},
                                                {"rt/walk/injector/perturbation", "walk_msgs::msg::dds_::Perturbation_"}}
           : std::map<std::string, std::string>{{"estimator/com_state", "walk::msg::ComState"},
                                                {"mpc/com_plan", "walk::msg::ComPlan"},
                                                {"walk/command", "walk::msg::WalkCommand"},
                                                {"injector/perturbation", "walk::msg::Perturbation"}};
  EXPECT_EQ(cyclone_endpoints, want_endpoints) << "the Cyclone client's endpoints as Fast DDS discovered them";

  const auto c = client.wait(90);
  const auto r = launch.wait(90);
  ASSERT_FALSE(r.timed_out) << r.output;
  // The client's 5 N s push (0.086 m/s, a 2.8% push in the README's mass-fraction terms, while
  // standing in double support) and its 3 steps are well within what the qp walk survives on
  // the reduced plant: the run must survive.
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_FALSE(c.timed_out) << c.output;
  ASSERT_EQ(c.exit_code, 0) << c.output;

  ASSERT_FALSE(cyclone_guid.empty()) << c.output;
  ASSERT_FALSE(unicast.empty()) << "the Fast DDS probe never discovered the Cyclone participant " << cyclone_guid;
  for (const auto& l : unicast) EXPECT_EQ(l.rfind("UDPv4:127.0.0.1:", 0), 0u) << "non-loopback locator " << l;
  EXPECT_TRUE(multicast.empty()) << "the Cyclone participant announced multicast " << multicast.front();
  std::string locs;
  for (const auto& l : unicast) locs += " " + l;
  std::printf("Cyclone participant %s announced:%s\n", cyclone_guid.c_str(), locs.c_str());
  // Cyclone's trace: it selected the loopback interface alone, sends from 127.0.0.1 and looks for
  // peers only there.
  {
    const std::string trace = walk::testing::readFile(out + "/cyclone-trace.log");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(trace, m, std::regex("selected interfaces: ([^\n]*)"))) << trace.substr(0, 2000);
    EXPECT_EQ(m[1].str().rfind("lo (", 0), 0u) << m[1];
    EXPECT_EQ(m[1].str().find(", "), std::string::npos) << "more than one interface: " << m[1];
    EXPECT_NE(trace.find("ownip: udp/127.0.0.1\n"), std::string::npos);
    EXPECT_NE(trace.find("AllowMulticast/#text: false"), std::string::npos);
    ASSERT_TRUE(std::regex_search(trace, m, std::regex("add_peer_addresses: add ([^\n]*)")));
    EXPECT_EQ(m[1].str().rfind("udp/127.0.0.1:", 0), 0u) << m[1];
    EXPECT_EQ(m[1].str().find("udp/", 4), std::string::npos) << "a peer other than 127.0.0.1: " << m[1];
  }

  // The client's output.
  std::vector<json> got_com, got_plan;
  json sent_push, sent_walk;
  int push_matched = 0, walk_matched = 0;
  {
    std::ifstream f(jsonl);
    for (std::string line; std::getline(f, line);) {
      const json j = json::parse(line);
      const std::string topic = j.at("topic");
      if (topic == "estimator/com_state") {
        got_com.push_back(j["sample"]);
      } else if (topic == "mpc/com_plan") {
        got_plan.push_back(j["sample"]);
      } else if (topic == "injector/perturbation") {
        sent_push = j["sent"];
        push_matched = j["matched_readers"];
      } else if (topic == "walk/command") {
        sent_walk = j["sent"];
        walk_matched = j["matched_readers"];
      }
    }
  }
  const auto rec = walk::mcap::readMcap(out + "/run.mcap");
  ASSERT_FALSE(rec.truncated) << rec.truncation;

  // (a) Every CoM state and plan the recorder saw from the client's first one on, the client
  // received too, every field equal (doubles compared exactly). Samples are keyed by tick and
  // occurrence: the MPC repeats a plan while the pipeline waits, so a tick may come twice.
  const auto rec_com = recordedJson<walk::msg::ComState>(rec, "estimator/com_state");
  const auto rec_plan = recordedJson<walk::msg::ComPlan>(rec, "mpc/com_plan");
  ASSERT_GE(got_com.size(), 5000u) << "the client received too few CoM states";
  ASSERT_GE(got_plan.size(), 1000u) << "the client received too few plans";
  using Key = std::pair<std::uint64_t, int>;
  auto keyed = [](const std::vector<json>& v) {
    std::map<Key, json> m;
    std::map<std::uint64_t, int> seen;
    for (const auto& j : v) {
      const auto tick = j.at("tick").get<std::uint64_t>();
      m.emplace(Key{tick, seen[tick]++}, j);
    }
    return m;
  };
  for (const auto& [name, got_v, want_v] : {std::tuple{"estimator/com_state", &got_com, &rec_com},
                                            std::tuple{"mpc/com_plan", &got_plan, &rec_plan}}) {
    const auto got = keyed(*got_v);
    const auto want = keyed(*want_v);
    const Key first = got.begin()->first;
    std::size_t compared = 0, equal = 0, missed = 0, extra = 0;
    for (auto it = want.lower_bound(first); it != want.end(); ++it) {
      const auto g = got.find(it->first);
      if (g == got.end()) {
        if (missed++ < 5) ADD_FAILURE() << name << " tick " << it->first.first << " recorded, not received";
        continue;
      }
      ++compared;
      if (g->second == it->second) ++equal;
      else if (compared - equal <= 5)
        ADD_FAILURE() << name << " tick " << it->first.first << " differs: " << json::diff(it->second, g->second).dump();
    }
    for (const auto& [k, j] : got) extra += want.count(k) ? 0 : 1;
    EXPECT_EQ(missed, 0u) << name;
    EXPECT_EQ(equal, compared) << name;
    EXPECT_GE(compared, got.size() * 9 / 10) << name << ": most of what the client got must be in the recording";
    std::printf("%s: %zu samples over Cyclone DDS (ticks %llu..%llu); %zu of the recorder's %zu from tick %llu on "
                "compared, %zu equal, %zu missed; %zu not in the recording\n",
                name, got.size(), static_cast<unsigned long long>(first.first),
                static_cast<unsigned long long>(got.rbegin()->first.first), compared, want_v->size(),
                static_cast<unsigned long long>(first.first), equal, missed, extra);
  }

  // (b) The perturbation: recorded as sent, applied by the plant, visible in the physics.
  ASSERT_FALSE(sent_push.is_null()) << c.output;
  EXPECT_GE(push_matched, 2) << "the plant and the recorder read injector/perturbation";
  const auto perts = recorded<walk::msg::Perturbation>(rec, "injector/perturbation");
  ASSERT_EQ(perts.size(), 1u);
  EXPECT_EQ(json(perts[0]), sent_push);
  const std::string plant_log = walk::testing::readFile(out + "/logs/walk-lipm-plant.log");
  ASSERT_NE(plant_log.find(" perturbations applied"), std::string::npos) << plant_log;
  EXPECT_EQ(walk::testing::numberAfter(plant_log, "perturbations applied"), 1u) << plant_log;
  {
    std::map<std::uint64_t, double> vy;
    for (const auto& g : recorded<walk::msg::GroundTruth>(rec, "plant/ground_truth")) vy[g.tick()] = g.com_velocity().y();
    // The plant applies it at the first tick whose time (1 ms ticks) reaches the requested time.
    const auto k = static_cast<std::uint64_t>(std::ceil(perts[0].time() * 1000.0 - 1e-6));
    ASSERT_TRUE(vy.count(k) && vy.count(k - 1) && vy.count(k - 2)) << k;
    const double dv = kPushImpulse / kRobotMass;
    // The change at that tick less the change one tick before (what the acceleration gives).
    const double jump = (vy.at(k) - vy.at(k - 1)) - (vy.at(k - 1) - vy.at(k - 2));
    EXPECT_NEAR(jump, dv, 0.05 * dv) << "at tick " << k;
    double other = 0;
    for (auto it = std::next(vy.begin()); it != vy.end(); ++it)
      if (it->first != k) other = std::max(other, std::fabs(it->second - std::prev(it)->second));
    EXPECT_LT(other, 0.2 * dv) << "a jump in the CoM velocity elsewhere";
    std::printf("perturbation: CoM velocity jump %.6f m/s at tick %llu (impulse / mass = %.6f)\n", jump,
                static_cast<unsigned long long>(k), dv);
  }

  // (c) The walk command: recorded as sent, answered by a new footstep plan with its steps.
  ASSERT_FALSE(sent_walk.is_null()) << c.output;
  EXPECT_GE(walk_matched, 2) << "the planner and the recorder read walk/command";
  const auto cmds = recorded<walk::msg::WalkCommand>(rec, "walk/command");
  ASSERT_EQ(cmds.size(), 1u);
  EXPECT_EQ(json(cmds[0]), sent_walk);
  const auto plans = recorded<walk::msg::FootstepPlan>(rec, "planner/footstep_plan");
  ASSERT_EQ(plans.size(), 2u) << "the initial plan and the answer to the command";
  const auto& plan = plans.back();
  EXPECT_GT(plan.plan_id(), plans.front().plan_id());
  const double start = cmds[0].start_time();
  std::vector<walk::msg::Footstep> fresh;
  for (const auto& f : plan.footsteps())
    if (f.liftoff_time() >= start - 1e-9) fresh.push_back(f);
  ASSERT_EQ(fresh.size(), static_cast<std::size_t>(kSteps));
  // The scenario's walk left both feet at x = 0.2 (its last step brings the feet together); the
  // command's steps go from there: 0.15, 0.30, then the other foot alongside.
  const double ox = kScenarioStepLength;
  for (int i = 0; i < kSteps; ++i) {
    const auto& f = fresh[static_cast<std::size_t>(i)];
    const double want_x = ox + kStepLength * std::min(i + 1, kSteps - 1);
    EXPECT_NEAR(f.position().x(), want_x, 1e-9) << "step " << i;
    EXPECT_NEAR(f.liftoff_time(), start + i * (0.7 + 0.1), 1e-9) << "step " << i;
    EXPECT_NEAR(f.touchdown_time() - f.liftoff_time(), 0.7, 1e-9) << "step " << i;
  }
  // And the robot walked there: the trajectory-free MPC brings the CoM to rest anywhere above the
  // final double support, the feet side by side at x = 0.2 + 0.3 (foot length 0.24 m).
  const auto truth = recorded<walk::msg::GroundTruth>(rec, "plant/ground_truth");
  ASSERT_FALSE(truth.empty());
  const double feet_x = ox + kStepLength * (kSteps - 1);
  const double half_foot = 0.5 * plan.foot_length();
  const double final_x = truth.back().com_position().x();
  double x_at_start = NAN;
  for (const auto& g : truth)
    if (std::fabs(g.time() - start) < 5e-4) x_at_start = g.com_position().x();
  EXPECT_GT(final_x, feet_x - half_foot);
  EXPECT_LT(final_x, feet_x + half_foot);
  EXPECT_LT(x_at_start, ox + half_foot) << "the CoM was above the old support when the new walk began";
  EXPECT_GT(final_x - x_at_start, kStepLength) << "the CoM moved forward with the steps";
  std::printf("walk command: plan %u with %d new steps from t = %.1f s, CoM x %.4f -> %.4f m (feet at %.2f m)\n",
              plan.plan_id(), kSteps, start, x_at_start, final_x, feet_x);
}

TEST(CycloneClient, ReceivesWhatTheRecorderSawAndCommandsTheSystem) { clientAgainstSystem(false); }

// The same against a system with ROS 2 names on the wire (walk-launch --ros2): the client under
// ROS 2 names (rt/walk/..., walk_msgs::msg::dds_::..._, SHARED ownership of mpc/com_plan).
TEST(CycloneClient, Ros2NamingReceivesAndCommandsASystemRunWithRos2) { clientAgainstSystem(true); }

}  // namespace
