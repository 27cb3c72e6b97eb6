// The distributed system on the reduced plant, end to end: every process from deploy/, over DDS,
// checked through the recording and against walk-lipm on the same scenario.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <csignal>
#include <unistd.h>

#include "tests/integration/common/harness.hpp"
#include "tests/support/test_domain.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/raw.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/types.hpp"
#include "common/dds/writer.hpp"
#include "common/mcap/mcap.hpp"
#include "common/service/matching.hpp"
#include "services/tools/launcher/evaluate.hpp"

namespace fs = std::filesystem;
using walk::testing::run;
using walk::testing::start;

namespace {

using walk::testing::waitForPid;

const std::string kSrc = WALK_SOURCE_DIR;
const std::string kBin = WALK_BIN_DIR;
// Late plans of the 10 s canonical walk in real time (of 2000 plans). Measured on this 2-core
// machine: 17 with a load average of about 8, 253 at 13 (survived), 748 and 776 at 14-20 (fell).
constexpr std::uint64_t kRealTimeMissedMax = 300;

std::string outDir(const std::string& name) {
  const auto d = fs::path(WALK_TEST_OUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::vector<std::map<std::string, double>> readCsv(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> cols;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::map<std::string, double> r;
    std::size_t i = 0;
    for (std::string c; std::getline(ls, c, ',') && i < cols.size(); ++i) {
      try {
        r[cols[i]] = std::stod(c);
      } catch (...) {
        r[cols[i]] = NAN;
      }
    }
    rows.push_back(r);
  }
  return rows;
}

class SchemeWalk : public ::testing::TestWithParam<std::string> {};

TEST_P(SchemeWalk, CanonicalWalkCompletesAndMatchesWalkLipm) {
  const std::string scheme = GetParam();
  const std::string out = outDir("canonical-" + scheme);
  const std::string scenario = kSrc + "/deploy/scenarios/canonical-" + scheme + ".yaml";
  const auto r = run({kSrc + "/deploy/launch.sh", scenario, "--out", out}, 120, out + "/launch.txt");
  ASSERT_FALSE(r.timed_out) << r.output;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Every process ended cleanly.
  for (const char* p : {"walk-recorder", "walk-planner", "walk-estimator", "walk-mpc", "walk-lipm-plant"})
    EXPECT_NE(r.output.find(std::string(p) + " "), std::string::npos) << p;
  EXPECT_EQ(r.output.find("killed by signal"), std::string::npos) << r.output;
  // The recording: one sample per tick, no tick missing, on every stream.
  const auto ev = walk::launcher::evaluateRecording(out + "/run.mcap", scheme == "qp" ? 0.04 : 0.0);
  EXPECT_FALSE(ev.truncated);
  for (const char* t : {"plant/state", "plant/ground_truth", "estimator/com_state"}) {
    ASSERT_TRUE(ev.ticks.count(t)) << t;
    const auto& c = ev.ticks.at(t);
    EXPECT_EQ(c.first_tick, 0u) << t;
    EXPECT_EQ(c.last_tick, 10000u) << t;
    EXPECT_EQ(c.count, 10001u) << t;
    EXPECT_EQ(c.missing_ticks, 0u) << t;
    EXPECT_EQ(c.duplicates, 0u) << t;
    EXPECT_EQ(c.out_of_order, 0u) << t;
  }
  // One plan per control tick (the MPC may repeat its last plan while the pipeline waits, e.g.
  // after the plant stopped: repeats carry the same tick).
  const auto& plans = ev.ticks.at("mpc/com_plan");
  EXPECT_EQ(plans.distinct_ticks, 2001u);
  EXPECT_EQ(plans.first_tick, 0u);
  EXPECT_EQ(plans.last_tick, 10000u);
  EXPECT_EQ(plans.missing_ticks, 0u);
  EXPECT_GE(ev.messages.at("planner/footstep_plan"), 1u);
  EXPECT_GE(ev.messages.at("system/status"), 5u);
  EXPECT_TRUE(ev.survived) << ev.reason;
  if (scheme == "qp") {
    EXPECT_GE(ev.summary.min_margin_inset, -1e-9) << "CoP left the inset bounds";
  }
  // Same scenario offline: the CoM at every control tick within 1 mm.
  const std::string csv = out + "/walk-lipm.csv";
  const auto w = run({kBin + "/walk-lipm", "--scenario", scenario, "--csv", csv}, 60, out + "/walk-lipm.txt");
  ASSERT_EQ(w.exit_code, 0) << w.output;
  const auto rows = readCsv(csv);
  ASSERT_EQ(rows.size(), 2001u);
  double worst = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& s = ev.samples.at(5 * k);
    ASSERT_NEAR(s.t, rows[k].at("t"), 1e-9);
    worst = std::max({worst, std::fabs(s.y(0) - rows[k].at("com_y")), std::fabs(s.x(0) - rows[k].at("com_x"))});
  }
  // README: 5e-10 m (the same arithmetic in another order over DDS); 1e-8 leaves a margin of 20.
  EXPECT_LT(worst, 1e-8);
  std::printf("scheme %s: largest CoM difference to walk-lipm %.3g m\n", scheme.c_str(), worst);
}

INSTANTIATE_TEST_SUITE_P(Schemes, SchemeWalk, ::testing::Values("tracking", "preview", "qp"));

// A scenario that runs in real time for `duration` seconds, for tests that act during the run.
std::string realtimeScenario(const std::string& out, double duration, double push = 0.0) {
  const std::string path = out + "/scenario.yaml";
  std::ofstream f(path);
  f << "name: rt\nduration: " << duration << "\nmpc: {scheme: qp}\nplant: {mode: realtime}\n"
    << "walk: {steps: 2, start_time: 1.5, end_time: " << duration << "}\n";
  if (push > 0) f << "push: {fraction: " << push << ", time: 1.0}\n";
  return path;
}

TEST(LipmSystem, PushThroughWalkctlReachesThePlantAndTheRecording) {
  const std::string out = outDir("walkctl-push");
  const int domain = walk::testing::uniqueTestDomainId();
  auto launch = start({kSrc + "/deploy/launch.sh", realtimeScenario(out, 5.0), "--out", out, "--realtime", "--domain",
                       std::to_string(domain)},
                      out + "/launch.txt");
  ASSERT_GT(waitForPid(out + "/pids.txt", "walk-lipm-plant", 30), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const auto p = run({kBin + "/walkctl", "push", "--domain", std::to_string(domain), "--fraction", "0.02", "--dir",
                      "1", "--wait", "10"},
                     30, out + "/walkctl.txt");
  EXPECT_EQ(p.exit_code, 0) << p.output;
  const auto r = launch.wait(90);
  ASSERT_FALSE(r.timed_out) << r.output;
  // What this test checks is the push's way through walkctl to the plant and the recording. It
  // lands when walkctl's sample arrives (a wall-clock moment of the walk), so survival is not
  // claimed here: 4 (did not survive) is accepted, a failed process (3) or bad input (2) is not.
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 4) << r.output;
  const auto ev = walk::launcher::evaluateRecording(out + "/run.mcap", 0.04);
  ASSERT_GE(ev.messages.count("injector/perturbation"), 1u);
  // The plant applied it: the CoM velocity jumps by M v / m = 0.02 * sqrt(2 g 0.5) at one tick.
  const double dv = 0.02 * std::sqrt(2 * 9.81 * 0.5);
  double best = 0;
  for (std::size_t i = 1; i < ev.samples.size(); ++i)
    best = std::max(best, ev.samples[i].y(1) - ev.samples[i - 1].y(1));
  EXPECT_NEAR(best, dv, 0.1 * dv);
  const std::string plant_log = walk::testing::readFile(out + "/logs/walk-lipm-plant.log");
  // Exactly one: the log's count, not a substring (which "11 perturbations applied" would match).
  ASSERT_NE(plant_log.find(" perturbations applied"), std::string::npos) << plant_log;
  EXPECT_EQ(walk::testing::numberAfter(plant_log, "perturbations applied"), 1u) << plant_log;
}

TEST(LipmSystem, UnrelatedParticipantTopicIsRecorded) {
  const std::string out = outDir("foreign-topic");
  const int domain = walk::testing::uniqueTestDomainId();
  auto launch = start({kSrc + "/deploy/launch.sh", realtimeScenario(out, 4.0), "--out", out, "--realtime", "--domain",
                       std::to_string(domain)},
                      out + "/launch.txt");
  ASSERT_GT(waitForPid(out + "/pids.txt", "walk-lipm-plant", 30), 0);
  std::uint64_t sent = 0;
  {
    walk::dds::Participant other("foreign-tool", domain);
    walk::dds::RawWriter w(other, "tool/chatter", "tool::Chatter");
    w.waitForMatched(1, std::chrono::seconds(10));
    for (int i = 0; i < 20; ++i) {
      // CDR little endian encapsulation, then one uint32.
      std::vector<std::uint8_t> bytes{0x00, 0x01, 0x00, 0x00, static_cast<std::uint8_t>(i), 0, 0, 0};
      sent += w.write(bytes) ? 1 : 0;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    w.waitForAcknowledgments(std::chrono::seconds(2));
  }
  const auto r = launch.wait(90);
  ASSERT_FALSE(r.timed_out) << r.output;
  // A foreign participant's topic changes nothing for the walk: it completes and survives.
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto f = walk::mcap::readMcap(out + "/run.mcap");
  std::uint64_t got = 0;
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (ch && ch->topic == "tool/chatter") ++got;
  }
  EXPECT_EQ(sent, 20u);
  EXPECT_EQ(got, sent);
}

TEST(LipmSystem, KilledServiceStopsEverythingAndIsNamed) {
  const std::string out = outDir("killed-mpc");
  auto launch = start({kSrc + "/deploy/launch.sh", realtimeScenario(out, 8.0), "--out", out, "--realtime"},
                      out + "/launch.txt");
  const int mpc = waitForPid(out + "/pids.txt", "walk-mpc", 30);
  ASSERT_GT(waitForPid(out + "/pids.txt", "walk-lipm-plant", 30), 0);
  ASSERT_GT(mpc, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  ASSERT_EQ(kill(mpc, SIGKILL), 0);
  const auto r = launch.wait(60);
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("walk-mpc (pid " + std::to_string(mpc) + ") died: killed by signal 9"), std::string::npos)
      << r.output;
  // Nothing left behind.
  std::ifstream f(out + "/pids.txt");
  std::string n;
  int pid;
  while (f >> n >> pid) EXPECT_FALSE(walk::testing::alive(pid)) << n << " " << pid;
}

// Real time on the reduced plant: the primary MPC kills itself at 2.5 s (--mpc-die-at), the
// standby's plans take over after the 20 ms deadline walk-launch sets in real time (README, 20-50
// ms), the plant runs on through the hand-over and the walk completes.
TEST(LipmSystem, RealTimeHotStandbyTakesOverWhenThePrimaryDies) {
  const std::string out = outDir("rt-standby-lipm");
  const auto r = run({kSrc + "/deploy/launch.sh", kSrc + "/deploy/scenarios/canonical-qp.yaml", "--out", out,
                      "--realtime", "--standby", "--mpc-die-at", "2.5"},
                     120, out + "/launch.txt");
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_NE(r.output.find("FAILOVER: walk-mpc (pid"), std::string::npos) << r.output;
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string summary = walk::testing::readFile(out + "/summary.json");
  ASSERT_NE(summary.find("\"failover_ms\":"), std::string::npos) << summary;
  const double failover_ms = std::stod(summary.substr(summary.find("\"failover_ms\":") + 14));
  std::printf("reduced plant, real time, standby: failover %.1f ms of wall time\n", failover_ms);
  EXPECT_GT(failover_ms, 5.0);    // at least one plan period without a plan
  EXPECT_LT(failover_ms, 100.0);  // README: 20-50 ms
}

TEST(LipmSystem, DeadPlannerLeavesItsPlanInForceDeadEstimatorStopsTheRun) {
  // The planner's plan is TRANSIENT_LOCAL and already delivered: the walk completes without it.
  {
    // Lockstep (repeatable), long enough to kill the planner during the walk.
    const std::string out = outDir("killed-planner");
    const std::string path = out + "/scenario.yaml";
    {
      std::ofstream f(path);
      f << "name: planner-dies\nduration: 40\nmpc: {scheme: qp}\nwalk: {steps: 6, end_time: 40}\n";
    }
    auto launch = start({kSrc + "/deploy/launch.sh", path, "--out", out}, out + "/launch.txt");
    const int planner = waitForPid(out + "/pids.txt", "walk-planner", 30);
    ASSERT_GT(waitForPid(out + "/pids.txt", "walk-lipm-plant", 30), 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline &&
           walk::testing::readFile(out + "/launch.txt").find("t = ") == std::string::npos)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ASSERT_EQ(kill(planner, SIGKILL), 0);
    const auto r = launch.wait(60);
    ASSERT_FALSE(r.timed_out) << r.output;
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("DEGRADED: walk-planner"), std::string::npos) << r.output;
  }
  // Without an estimator nothing can close the loop: the launcher stops everything and names it.
  {
    const std::string out = outDir("killed-estimator");
    auto launch = start({kSrc + "/deploy/launch.sh", realtimeScenario(out, 6.0), "--out", out, "--realtime"},
                        out + "/launch.txt");
    const int est = waitForPid(out + "/pids.txt", "walk-estimator", 30);
    ASSERT_GT(waitForPid(out + "/pids.txt", "walk-lipm-plant", 30), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));
    ASSERT_EQ(kill(est, SIGKILL), 0);
    const auto r = launch.wait(60);
    ASSERT_FALSE(r.timed_out) << r.output;
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find("walk-estimator (pid " + std::to_string(est) + ") died"), std::string::npos) << r.output;
    std::ifstream f(out + "/pids.txt");
    std::string n;
    int pid;
    while (f >> n >> pid) EXPECT_FALSE(walk::testing::alive(pid)) << n;
  }
}

TEST(LipmSystem, HotStandbyTakesOverWhenThePrimaryIsKilled) {
  // Kill the primary MPC with SIGKILL at several moments of the walk; the standby's plans take
  // over (exclusive ownership), the walk goes on identical to walk-lipm.
  const std::string scenario = kSrc + "/deploy/scenarios/canonical-qp.yaml";
  const std::string ref_csv = outDir("failover-ref") + "/walk-lipm.csv";
  ASSERT_EQ(run({kBin + "/walk-lipm", "--scenario", scenario, "--csv", ref_csv}, 60, ref_csv + ".txt").exit_code, 0);
  const auto rows = readCsv(ref_csv);
  for (int delay_ms : {150, 600}) {
    const std::string out = outDir("failover-" + std::to_string(delay_ms));
    auto launch = start({kSrc + "/deploy/launch.sh", scenario, "--out", out, "--standby"}, out + "/launch.txt");
    const int mpc = waitForPid(out + "/pids.txt", "walk-mpc", 30);
    ASSERT_GT(mpc, 0);
    ASSERT_GT(waitForPid(out + "/pids.txt", "walk-lipm-plant", 30), 0);
    // Wait until the plant runs (it announces running on system/status; the run.mcap grows).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline &&
           walk::testing::readFile(out + "/launch.txt").find("t = ") == std::string::npos)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    const auto kill_ns = static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                        std::chrono::system_clock::now().time_since_epoch())
                                                        .count());
    ASSERT_EQ(kill(mpc, SIGKILL), 0);
    const auto r = launch.wait(120);
    ASSERT_FALSE(r.timed_out) << r.output;
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("FAILOVER: walk-mpc (pid " + std::to_string(mpc) + ")"), std::string::npos) << r.output;
    const auto ev = walk::launcher::evaluateRecording(out + "/run.mcap", 0.04);
    EXPECT_TRUE(ev.survived) << ev.reason;
    EXPECT_EQ(ev.ticks.at("plant/state").count, 10001u);
    // The recording holds the plans of both MPCs: the primary's, then the standby's to the end.
    const auto& plans = ev.ticks.at("mpc/com_plan");
    // (The standby may be stopped before it answers the plant's last state, tick 10000, which
    // no one uses.)
    EXPECT_EQ(plans.first_tick, 0u);
    EXPECT_GE(plans.last_tick, 9995u);
    EXPECT_GE(plans.distinct_ticks, 2000u);
    EXPECT_EQ(plans.missing_ticks, 0u);
    double worst = 0;
    for (std::size_t k = 0; k < rows.size(); ++k)
      worst = std::max({worst, std::fabs(ev.samples.at(5 * k).y(0) - rows[k].at("com_y")),
                        std::fabs(ev.samples.at(5 * k).x(0) - rows[k].at("com_x"))});
    // README: 5e-10 m (both axes); 1e-8 leaves a margin of 20.
    EXPECT_LT(worst, 1e-8);
    // The failover: from the last new plan received by the time of the kill (one still in flight
    // arrives within a few ms) to the next new plan, the standby's, in the recorder's wall clock.
    const auto f = walk::mcap::readMcap(out + "/run.mcap");
    std::vector<std::pair<std::uint64_t, std::uint64_t>> new_plans;  // (log time, tick)
    for (const auto& m : f.messages) {
      const auto* ch = f.channel(m.channel_id);
      if (!ch || ch->topic != "mpc/com_plan") continue;
      walk::msg::ComPlan p;
      if (!walk::dds::decodeCdr(m.data, p) || (!new_plans.empty() && p.tick() <= new_plans.back().second)) continue;
      new_plans.emplace_back(m.log_time, p.tick());
    }
    const auto after = std::upper_bound(new_plans.begin(), new_plans.end(),
                                        std::make_pair(kill_ns + 5'000'000, std::uint64_t{0}));
    ASSERT_NE(after, new_plans.begin()) << "no plan before the kill";
    ASSERT_NE(after, new_plans.end()) << "no plan after the kill";
    const auto before = std::prev(after);
    const double failover_ms = static_cast<double>(after->first - before->first) / 1e6;
    // The writers' flow control waits for every reader's acknowledgment after each 1000th sample
    // (the estimator's com_state after ticks 999, 1999, ...); a dead reader makes that wait time
    // out after 0.5 s (README, hot standby). A kill just before such a point puts that wait
    // inside the hand-over.
    const bool flow_point = before->second / 1000 != after->second / 1000;
    std::printf("kill after %d ms: failover %.1f ms of wall time (plan ticks %llu -> %llu%s), CoM vs walk-lipm %.2g m\n",
                delay_ms, failover_ms, static_cast<unsigned long long>(before->second),
                static_cast<unsigned long long>(after->second), flow_point ? ", across a flow-control point" : "",
                worst);
    // README: 50-69 ms (the readers' 50 ms deadline, then the next MPC tick); at least the deadline.
    EXPECT_GT(failover_ms, 45.0);
    EXPECT_LT(failover_ms, flow_point ? 1500.0 : 150.0);
  }
}

TEST(LipmSystem, RecorderLosesNothingOverSixtySeconds) {
  const std::string out = outDir("sixty-seconds");
  const std::string path = out + "/scenario.yaml";
  {
    std::ofstream f(path);
    f << "name: sixty\nduration: 60\nmpc: {scheme: qp}\n";
  }
  const auto r = run({kSrc + "/deploy/launch.sh", path, "--out", out}, 600, out + "/launch.txt");
  ASSERT_FALSE(r.timed_out) << r.output;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto ev = walk::launcher::evaluateRecording(out + "/run.mcap", 0.04);
  // What each writer says it sent, against what the recording holds.
  const auto plant = walk::testing::readFile(out + "/logs/walk-lipm-plant.log");
  const auto est = walk::testing::readFile(out + "/logs/walk-estimator.log");
  const auto mpc = walk::testing::readFile(out + "/logs/walk-mpc.log");
  const std::uint64_t states = walk::testing::numberAfter(plant, "states published");
  const std::uint64_t coms = walk::testing::numberAfter(est, "com states");
  const std::uint64_t plans = walk::testing::numberAfter(mpc, "plans and");
  const std::uint64_t repeats = walk::testing::numberAfter(mpc, "repeats");
  EXPECT_EQ(states, 60001u) << plant;
  EXPECT_EQ(ev.messages.at("plant/state"), states);
  EXPECT_EQ(ev.messages.at("plant/ground_truth"), states);
  EXPECT_EQ(ev.messages.at("estimator/com_state"), coms);
  EXPECT_EQ(ev.messages.at("mpc/com_plan"), plans + repeats);
  EXPECT_EQ(ev.ticks.at("mpc/com_plan").distinct_ticks, 12001u);
  std::printf("60 s: %llu states, %llu com states, %llu plans (+%llu repeats) sent and recorded\n",
              static_cast<unsigned long long>(states), static_cast<unsigned long long>(coms),
              static_cast<unsigned long long>(plans), static_cast<unsigned long long>(repeats));
}

// The recorder killed with SIGKILL during a real-time walk on a loaded machine (two busy loops
// beside the run): its file reads back to shortly before the kill, and the recorder walk-launch
// starts again covers the rest of the run with no gap, over shared memory and over UDP alone.
void recorderKilledMidRun(const std::string& name, bool udp_only) {
  const std::string out = outDir(name);
  walk::testing::CpuHogs hogs(2);
  if (udp_only) setenv("WALK_DDS_NO_SHM", "1", 1);
  auto launch = start({kSrc + "/deploy/launch.sh", realtimeScenario(out, 6.0), "--out", out, "--realtime"},
                      out + "/launch.txt");
  unsetenv("WALK_DDS_NO_SHM");
  const int rec = waitForPid(out + "/pids.txt", "walk-recorder", 30);
  ASSERT_GT(rec, 0);
  ASSERT_GT(waitForPid(out + "/pids.txt", "walk-lipm-plant", 30), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const auto kill_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
  ASSERT_EQ(kill(rec, SIGKILL), 0);
  const auto r = launch.wait(90);
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("RECORDER RESTART"), std::string::npos) << r.output;
  // The killed recorder's file reads back to shortly before the kill: what is lost is what was
  // not written out yet, the stdio buffer (a few ms of this run's samples) and at most one
  // 5 ms pass of the recorder; the 100 ms flush period only bounds a quiet stream's loss.
  const auto first = walk::mcap::readMcap(out + "/run.mcap");
  ASSERT_FALSE(first.messages.empty());
  std::uint64_t last = 0;
  for (const auto& m : first.messages) last = std::max<std::uint64_t>(last, m.log_time);
  const double lag_ms = (static_cast<double>(kill_ns) - static_cast<double>(last)) / 1e6;
  std::printf("recorder killed: its file ends %.1f ms before the kill\n", lag_ms);
  // README: 1-10 ms (measured 1.3 and 6.1 ms beside the two hogs; the recorder runs SCHED_FIFO
  // above them); a margin of 3.
  EXPECT_LT(lag_ms, 30.0);
  // The new file holds every plant tick from its first to the run's last (6000), none twice.
  const auto second = walk::mcap::readMcap(out + "/run-1.mcap");
  EXPECT_FALSE(second.truncated);
  std::vector<std::uint64_t> ticks;
  for (const auto& m : second.messages) {
    const auto* ch = second.channel(m.channel_id);
    walk::msg::PlantState s;
    if (ch && ch->topic == "plant/state" && walk::dds::decodeCdr(m.data, s)) ticks.push_back(s.tick());
  }
  ASSERT_FALSE(ticks.empty()) << walk::testing::readFile(out + "/logs/walk-recorder.log");
  std::sort(ticks.begin(), ticks.end());
  std::printf("restarted recorder: plant/state ticks %llu..%llu, %zu samples\n",
              static_cast<unsigned long long>(ticks.front()), static_cast<unsigned long long>(ticks.back()),
              ticks.size());
  EXPECT_EQ(ticks.back(), 6000u) << walk::testing::readFile(out + "/logs/walk-recorder.log");
  EXPECT_EQ(ticks.size(), ticks.back() - ticks.front() + 1) << "a gap in the restarted recording";
  EXPECT_LT(ticks.front(), 5000u);  // it recorded at least the last second of the walk
}

TEST(LipmSystem, RecorderKilledMidRunLeavesAReadableFileAndIsRestarted) {
  recorderKilledMidRun("recorder-kill", false);
}

TEST(LipmSystem, RecorderKilledMidRunIsRestartedOverUdpAlone) { recorderKilledMidRun("recorder-kill-udp", true); }

TEST(LipmSystem, RealTimeModeReportsDeadlineMisses) {
  const std::string out = outDir("realtime");
  const auto r = run({kSrc + "/deploy/launch.sh", kSrc + "/deploy/scenarios/canonical-qp.yaml", "--out", out,
                      "--realtime"},
                     120, out + "/launch.txt");
  ASSERT_FALSE(r.timed_out) << r.output;
  // The canonical walk without a push survives in real time as in lockstep.
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string plant_log = walk::testing::readFile(out + "/logs/walk-lipm-plant.log");
  EXPECT_NE(plant_log.find("10000 ticks"), std::string::npos) << plant_log;
  ASSERT_NE(plant_log.find(" missed deadlines"), std::string::npos) << plant_log;
  const auto missed = walk::testing::numberAfter(plant_log, "missed deadlines");
  std::printf("real time: %s\n", plant_log.substr(0, plant_log.find('\n')).c_str());
  // A late plan is held and counted, not waited for; on the reduced plant a tick's answer takes
  // ~0.2 ms of the 5 ms between plans, so a late plan is a stall of the machine.
  EXPECT_LT(missed, kRealTimeMissedMax) << plant_log;
  // Real time means about 10 s of wall time for 10 s of walk.
  EXPECT_NE(plant_log.find("real-time factor 1.0"), std::string::npos) << plant_log;
}

// walk-lipm-plant --pace (what deploy/soak.sh runs): lockstep, but no faster than the clock.
// Unpaced, the reduced plant's lockstep walk runs about 10x real time (README).
TEST(LipmSystem, PacedLockstepGoesNoFasterThanTheClock) {
  const std::string out = outDir("paced");
  const std::string path = out + "/scenario.yaml";
  {
    std::ofstream f(path);
    f << "name: paced\nduration: 4\nmpc: {scheme: qp}\nwalk: {steps: 1, start_time: 1.5, end_time: 4}\n";
  }
  const auto r = run({kSrc + "/deploy/launch.sh", path, "--out", out, "--plant-arg=--pace"}, 120, out + "/launch.txt");
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string plant_log = walk::testing::readFile(out + "/logs/walk-lipm-plant.log");
  const auto at = plant_log.find("4000 ticks in ");
  ASSERT_NE(at, std::string::npos) << plant_log;
  const double wall = std::stod(plant_log.substr(at + std::string("4000 ticks in ").size()));
  std::printf("paced lockstep: %s\n", plant_log.substr(at, plant_log.find('\n', at) - at).c_str());
  EXPECT_GE(wall, 4.0) << plant_log;
  EXPECT_LT(wall, 8.0) << plant_log;  // and not much slower: the answers take ~0.2 ms of each 1 ms
  EXPECT_NE(plant_log.find(" 0 missed deadlines"), std::string::npos) << plant_log;
}

}  // namespace

namespace {

// One bad sample on the wire, sent by a broken writer (fault injection: --corrupt-at of
// walk-estimator or walk-mpc, a NaN in the CoM state or in the plan of the MPC tick at 1.0 s):
// the reader rejects it, says why on system/status (degraded), keeps the last valid input, the
// lockstep run goes on to the end, and the recording keeps the bad sample as it arrived.
struct BadSampleRun {
  walk::testing::RunResult launch;
  std::map<std::uint64_t, walk::msg::ComPlan> plans;    // by tick
  std::map<std::uint64_t, walk::msg::ComState> states;  // by tick
  std::vector<walk::msg::ServiceStatus> degraded;
  std::uint64_t truth_ticks = 0;
  bool truth_finite = true;
};

BadSampleRun runWithBadSample(const std::string& name, const std::string& flag) {
  BadSampleRun b;
  const std::string out = outDir(name);
  b.launch = run({kSrc + "/deploy/launch.sh", kSrc + "/deploy/scenarios/canonical-qp.yaml", "--out", out, flag}, 120,
                 out + "/launch.txt");
  if (!fs::exists(out + "/run.mcap")) return b;
  const auto f = walk::mcap::readMcap(out + "/run.mcap");
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (!ch) continue;
    if (ch->topic == walk::dds::topics::kComPlan) {
      walk::msg::ComPlan p;
      if (walk::dds::decodeCdr(m.data, p)) b.plans.emplace(p.tick(), p);
    } else if (ch->topic == walk::dds::topics::kComState) {
      walk::msg::ComState s;
      if (walk::dds::decodeCdr(m.data, s)) b.states.emplace(s.tick(), s);
    } else if (ch->topic == walk::dds::topics::kStatus) {
      walk::msg::ServiceStatus s;
      if (walk::dds::decodeCdr(m.data, s) && s.state() == walk::dds::status::kDegraded) b.degraded.push_back(s);
    } else if (ch->topic == walk::dds::topics::kGroundTruth) {
      walk::msg::GroundTruth g;
      if (!walk::dds::decodeCdr(m.data, g)) continue;
      ++b.truth_ticks;
      b.truth_finite = b.truth_finite && std::isfinite(g.com_position().x()) && std::isfinite(g.com_position().y());
    }
  }
  return b;
}

bool saidDegraded(const BadSampleRun& b, const std::string& who, const std::string& reason) {
  for (const auto& s : b.degraded)
    if (s.who() == who && s.last_error().find(reason) != std::string::npos) return true;
  return false;
}

TEST(LipmSystem, BadComStateOnTheWireKeepsTheLastValidPlan) {
  const auto b = runWithBadSample("bad-com-state", "--estimator-arg=--corrupt-at=1.0");
  ASSERT_FALSE(b.launch.timed_out) << b.launch.output;
  EXPECT_EQ(b.launch.exit_code, 0) << b.launch.output;
  // The recording holds the bad state as it arrived.
  ASSERT_EQ(b.states.count(1000), 1u);
  EXPECT_TRUE(std::isnan(b.states.at(1000).com_position().x()));
  EXPECT_EQ(b.states.count(10000), 1u) << "the run did not go on to the end";
  // The MPC answered tick 1000 with the last valid plan (tick 995's jerk, to the bit) and said so.
  ASSERT_EQ(b.plans.count(995), 1u);
  ASSERT_EQ(b.plans.count(1000), 1u);
  const auto& held = b.plans.at(1000);
  EXPECT_EQ(held.status(), "invalid_input");
  EXPECT_EQ(held.jerk().x(), b.plans.at(995).jerk().x());
  EXPECT_EQ(held.jerk().y(), b.plans.at(995).jerk().y());
  EXPECT_NE(held.jerk().y(), 0.0) << "a held zero jerk would not tell which plan was kept";
  EXPECT_TRUE(saidDegraded(b, "walk-mpc", "com_state tick 1000 rejected: com_state.com_position is not finite"));
  // The next tick plans again from a valid state.
  ASSERT_EQ(b.plans.count(1005), 1u);
  EXPECT_EQ(b.plans.at(1005).status(), "ok");
  EXPECT_EQ(b.truth_ticks, 10001u);
  EXPECT_TRUE(b.truth_finite);
}

TEST(LipmSystem, BadPlanOnTheWireKeepsThePreviousJerk) {
  const auto b = runWithBadSample("bad-com-plan", "--mpc-arg=--corrupt-at=1.0");
  ASSERT_FALSE(b.launch.timed_out) << b.launch.output;
  EXPECT_EQ(b.launch.exit_code, 0) << b.launch.output;
  // The recording holds the bad plan as it arrived; the plant did not integrate it.
  ASSERT_EQ(b.plans.count(1000), 1u);
  EXPECT_TRUE(std::isnan(b.plans.at(1000).jerk().y()));
  EXPECT_TRUE(saidDegraded(b, "walk-lipm-plant",
                           "plan for tick 1000 rejected: com_plan.jerk is not finite; holding the previous jerk"));
  ASSERT_EQ(b.plans.count(1005), 1u);
  EXPECT_TRUE(std::isfinite(b.plans.at(1005).jerk().y()));
  EXPECT_EQ(b.truth_ticks, 10001u);
  EXPECT_TRUE(b.truth_finite) << "a NaN jerk reached the plant's state";
  // Exactly one bad plan: nobody else complained.
  for (const auto& s : b.degraded)
    EXPECT_EQ(s.last_error().find("plan for tick 1000"), 0u) << s.who() << ": " << s.last_error();
}

}  // namespace

namespace {

// SIGSTOP to `pid`, and back once every thread of it is stopped: kill() returns before the
// signal has stopped a thread running on another core, which can still take and acknowledge a
// sample.
bool stopAndWait(pid_t pid) {
  kill(pid, SIGSTOP);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  const fs::path tasks = fs::path("/proc") / std::to_string(pid) / "task";
  while (std::chrono::steady_clock::now() < deadline) {
    bool all = true;
    std::error_code ec;
    for (const auto& t : fs::directory_iterator(tasks, ec)) {
      std::ifstream f(t.path() / "stat");
      std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
      const auto close = stat.rfind(')');  // the state follows the command name in parentheses
      if (close == std::string::npos || close + 2 >= stat.size()) continue;
      const char state = stat[close + 2];
      all = all && (state == 'T' || state == 't');
    }
    if (all && !ec) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

// The writers' flow control (service::FlowControl, every 1000th sample in lockstep) with a reader
// that stops answering (walk-recorder SIGSTOPped: it stays matched, its acknowledgments stop): the
// first wait times out after 0.5 s, the next ones wait 20 ms only, and once the reader answers
// again a stall waits 0.5 s again (README, "Hot standby": the stall after a failover).
TEST(LipmSystem, FlowControlWaitsHalfASecondForAStalledReaderThenTwentyMilliseconds) {
  const std::string out = outDir("flow-control");
  const int domain = walk::testing::uniqueTestDomainId();
  auto rec = start({kBin + "/walk-recorder", "--domain", std::to_string(domain), "--out", out + "/run.mcap"},
                   out + "/recorder.txt");
  double waits[6] = {0, 0, 0, 0, 0, 0};
  double caught_up_s = 0;
  {
    walk::dds::Participant participant("flow-control-test", domain);
    walk::dds::Writer<walk::msg::ComState> writer(participant, walk::dds::topics::kComState);
    ASSERT_TRUE(writer.waitForMatched(1, std::chrono::seconds(20))) << "the recorder never subscribed";
    walk::service::FlowControl flow("flow-control-test", 1);
    walk::msg::ComState s;
    std::uint64_t n = 0;
    const auto timedWrite = [&] {
      s.tick(n);
      writer.write(s);
      const auto t0 = std::chrono::steady_clock::now();
      flow.afterWrite(writer.base(), ++n);
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    waits[0] = timedWrite();  // the reader answers
    EXPECT_TRUE(stopAndWait(rec.pid)) << "walk-recorder did not stop";
    waits[1] = timedWrite();  // stalled: the 0.5 s wait times out
    waits[2] = timedWrite();  // then 20 ms only
    waits[3] = timedWrite();
    kill(rec.pid, SIGCONT);
    // Answering again: the reader catches up (repairs of what it missed), then a write is
    // acknowledged within the 20 ms and the 0.5 s wait is armed again.
    const auto resumed = std::chrono::steady_clock::now();
    for (int i = 0; i < 200; ++i) {
      waits[4] = timedWrite();
      if (waits[4] < 0.019) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    caught_up_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - resumed).count();
    EXPECT_TRUE(stopAndWait(rec.pid)) << "walk-recorder did not stop";
    waits[5] = timedWrite();
    kill(rec.pid, SIGCONT);
  }
  kill(rec.pid, SIGTERM);
  const auto rr = rec.wait(20);
  std::printf("flow-control waits: live %.4f s; stalled %.4f, %.4f, %.4f s; live again %.4f s (caught up after %.3f s); "
              "stalled again %.4f s\n",
              waits[0], waits[1], waits[2], waits[3], waits[4], caught_up_s, waits[5]);
  EXPECT_LT(waits[0], 0.3);
  EXPECT_GE(waits[1], 0.5);
  EXPECT_LT(waits[1], 1.5);
  for (const int i : {2, 3}) {
    EXPECT_GE(waits[i], 0.02) << i;
    EXPECT_LT(waits[i], 0.3) << i;
  }
  EXPECT_LT(waits[4], 0.019) << "the resumed reader never acknowledged within 20 ms (" << caught_up_s << " s)";
  EXPECT_GE(waits[5], 0.5);
  EXPECT_LT(waits[5], 1.5);
  EXPECT_EQ(rr.exit_code, 0) << rr.output;
}

}  // namespace

namespace {

// A lockstep walk of canonical-qp.yaml by the launcher while a foreign participant writes with
// the writer `make` gives it (called every 0.1 ms: a 10 kHz flood; it says whether a sample went
// out; destroyed before the participant) from the walk's start on, or from before the launch when `before_start`, up to
// the launcher's exit. Returns the samples sent; the run is in `out`/run.
struct FloodRun {
  std::uint64_t sent = 0;
  walk::testing::RunResult launch;
  std::vector<std::map<std::string, double>> reference;  // walk-lipm's rows
};

using FloodWriter = std::function<bool(std::uint64_t)>;
using MakeFlood = std::function<FloodWriter(walk::dds::Participant&)>;

FloodRun walkUnderFlood(const std::string& out, int domain, bool before_start, const MakeFlood& make) {
  const std::string scenario = kSrc + "/deploy/scenarios/canonical-qp.yaml";
  FloodRun fr;
  const std::string ref_csv = out + "/walk-lipm.csv";
  EXPECT_EQ(run({kBin + "/walk-lipm", "--scenario", scenario, "--csv", ref_csv}, 60, ref_csv + ".txt").exit_code, 0);
  fr.reference = readCsv(ref_csv);
  auto launch = start({kSrc + "/deploy/launch.sh", scenario, "--out", out + "/run", "--domain", std::to_string(domain)},
                      out + "/launch.txt");
  {
    walk::dds::Participant foreign("foreign-writer", domain);
    const FloodWriter write = make(foreign);
    // Up to the end of the run (the launcher exited: a zombie until launch.wait reaps it), at
    // most 90 s.
    const auto exited = [&] {
      std::ifstream stat("/proc/" + std::to_string(launch.pid) + "/stat");
      std::string pid, comm, state;
      return !(stat >> pid >> comm >> state) || state == "Z";
    };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
    if (!before_start)
      while (std::chrono::steady_clock::now() < deadline && !exited() &&
             walk::testing::readFile(out + "/launch.txt").find("t = ") == std::string::npos)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    for (std::uint64_t n = 0; std::chrono::steady_clock::now() < deadline; ++n) {
      if (n % 64 == 0 && exited()) break;
      if (write(n)) ++fr.sent;
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  fr.launch = launch.wait(60);
  return fr;
}

// The walk did not notice: it survived, every tick recorded, the same CoM as walk-lipm's to 1e-8 m.
void expectTheWalkDidNotNotice(const FloodRun& fr, const std::string& out) {
  EXPECT_FALSE(fr.launch.timed_out) << fr.launch.output;
  EXPECT_EQ(fr.launch.exit_code, 0) << fr.launch.output;
  const auto ev = walk::launcher::evaluateRecording(out + "/run/run.mcap", 0.04);
  EXPECT_TRUE(ev.survived) << ev.reason;
  ASSERT_EQ(ev.ticks.at("plant/state").count, 10001u);
  EXPECT_EQ(ev.ticks.at("plant/state").missing_ticks, 0u);
  double worst = 0;
  for (std::size_t k = 0; k < fr.reference.size(); ++k)
    worst = std::max({worst, std::fabs(ev.samples.at(5 * k).y(0) - fr.reference[k].at("com_y")),
                      std::fabs(ev.samples.at(5 * k).x(0) - fr.reference[k].at("com_x"))});
  EXPECT_LT(worst, 1e-8);
}

// Whether `who` said degraded on system/status with `reason` in the recording.
bool saidDegraded(const std::string& mcap, const std::string& who, const std::string& reason) {
  const auto f = walk::mcap::readMcap(mcap);
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (!ch || ch->topic != walk::dds::topics::kStatus) continue;
    walk::msg::ServiceStatus s;
    if (walk::dds::decodeCdr(m.data, s) && s.who() == who && s.state() == "degraded" &&
        s.last_error().find(reason) != std::string::npos)
      return true;
  }
  return false;
}

// A writer of samples that do not deserialize (a 3-byte body after the CDR header) on
// estimator/com_state under our type name.
FloodWriter malformedComStates(walk::dds::Participant& p) {
  auto writer = std::make_shared<walk::dds::RawWriter>(p, walk::dds::topics::kComState,
                                                       walk::dds::MsgType<walk::msg::ComState>::kName,
                                                       walk::dds::TopicKind::kState);
  return [writer](std::uint64_t) {
    static const std::vector<std::uint8_t> garbage{0x00, 0x01, 0x00, 0x00, 0xde, 0xad, 0xbe};
    return writer->matched() > 0 && writer->write(garbage);
  };
}

void expectMalformedRefused(const FloodRun& fr, const std::string& out) {
  const std::string mpc_log = walk::testing::readFile(out + "/run/logs/walk-mpc.log");
  ASSERT_NE(mpc_log.find(" malformed com_state samples refused"), std::string::npos) << mpc_log;
  const auto refused = walk::testing::numberAfter(mpc_log, "malformed com_state samples refused");
  std::printf("foreign writer: %llu malformed samples sent, walk-mpc refused %llu\n",
              static_cast<unsigned long long>(fr.sent), static_cast<unsigned long long>(refused));
  EXPECT_GT(fr.sent, 1000u) << "the flood never matched the system's readers";
  EXPECT_GT(refused, 0u);
  EXPECT_LE(refused, fr.sent);
  EXPECT_TRUE(saidDegraded(out + "/run/run.mcap", "walk-mpc", "malformed estimator/com_state samples refused"))
      << "walk-mpc did not say degraded with the reason";
}

// A foreign participant floods estimator/com_state, under our type name, with samples that do not
// deserialize, every 0.1 ms while a lockstep walk runs: walk-mpc refuses and counts them (its log,
// and degraded on system/status), the walk is the same as walk-lipm's to 1e-8 m, and every tick is
// recorded.
TEST(LipmSystem, MalformedSamplesFromAForeignWriterAreRefusedAndCounted) {
  const std::string out = outDir("foreign-traffic");
  const auto fr = walkUnderFlood(out, walk::testing::uniqueTestDomainId(), false, malformedComStates);
  expectMalformedRefused(fr, out);
  expectTheWalkDidNotNotice(fr, out);
}

// The same flood from before the launch: it must not keep any service from becoming ready (it
// kept walk-mpc from it once: README, Known problems).
TEST(LipmSystem, MalformedFloodFromBeforeTheStartDoesNotKeepTheWalkFromStarting) {
  const std::string out = outDir("foreign-traffic-early");
  const auto fr = walkUnderFlood(out, walk::testing::uniqueTestDomainId(), true, malformedComStates);
  expectMalformedRefused(fr, out);
  expectTheWalkDidNotNotice(fr, out);
}

// A foreign participant floods the two control topics at 10 kHz with well-formed samples that
// would change the walk if taken: stop commands on walk/command and 30% side pushes (each its own
// id) on injector/perturbation. walk-planner and the plant refuse and count them (their logs,
// degraded on system/status); the walk is walk-lipm's to 1e-8 m, every tick recorded.
TEST(LipmSystem, ControlTopicFloodAtTenKilohertzIsRefusedAndCounted) {
  const std::string out = outDir("control-flood");
  const auto fr = walkUnderFlood(out, walk::testing::uniqueTestDomainId(), false, [](walk::dds::Participant& p) {
    auto cmd = std::make_shared<walk::dds::Writer<walk::msg::WalkCommand>>(p, walk::dds::topics::kWalkCommand);
    auto push = std::make_shared<walk::dds::Writer<walk::msg::Perturbation>>(p, walk::dds::topics::kPerturbation);
    return FloodWriter([cmd, push](std::uint64_t n) {
    if (n % 2 == 0) {
      if (cmd->matched() == 0) return false;
      walk::msg::WalkCommand c;
      c.id(static_cast<std::uint32_t>(1000 + n));
      c.start(false);  // stop
      cmd->write(c);
    } else {
      if (push->matched() == 0) return false;
      walk::msg::Perturbation q;
      q.id(static_cast<std::uint32_t>(1000 + n));
      q.model("impulse");
      q.time(0.0);
      q.duration(0.01);
      q.impulse(0.3 * 30.0 * 3.13);
      q.mass(30.0);
      q.direction().y(1.0);
      push->write(q);
    }
    return true;
    });
  });
  const std::string planner_log = walk::testing::readFile(out + "/run/logs/walk-planner.log");
  const std::string plant_log = walk::testing::readFile(out + "/run/logs/walk-lipm-plant.log");
  ASSERT_NE(planner_log.find("walk commands arrived"), std::string::npos) << planner_log;
  const auto arrived = walk::testing::numberAfter(planner_log, "walk commands arrived");
  const auto applied = walk::testing::numberAfter(planner_log, "applied,");
  const auto cmd_refused = walk::testing::numberAfter(planner_log, "refused in");
  const auto push_refused = walk::testing::numberAfter(plant_log, "injector/perturbation samples refused");
  std::printf("control flood: %llu samples sent; walk-planner: %llu commands arrived, %llu applied, %llu refused; "
              "plant: %llu pushes refused\n",
              static_cast<unsigned long long>(fr.sent), static_cast<unsigned long long>(arrived),
              static_cast<unsigned long long>(applied), static_cast<unsigned long long>(cmd_refused),
              static_cast<unsigned long long>(push_refused));
  EXPECT_GT(fr.sent, 2000u) << "the flood never matched the system's readers";
  EXPECT_EQ(applied, 0u) << planner_log;
  EXPECT_GT(cmd_refused, 500u) << planner_log;
  EXPECT_GT(push_refused, 500u) << plant_log;
  EXPECT_NE(plant_log.find(" 0 perturbations applied"), std::string::npos) << plant_log;  // the scenario has none
  EXPECT_TRUE(saidDegraded(out + "/run/run.mcap", "walk-planner", "walk/command samples refused"));
  EXPECT_TRUE(saidDegraded(out + "/run/run.mcap", "walk-lipm-plant", "injector/perturbation samples refused"));
  expectTheWalkDidNotNotice(fr, out);
}

}  // namespace
