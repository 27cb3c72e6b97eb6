// The launch topology and the supervision table as data: what walk-launch would start for a
// scenario and options, and what it does when a process dies, without starting anything.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <string>
#include <vector>

#include "common/scenario/scenario.hpp"
#include "services/tools/launcher/topology.hpp"

namespace {

using walk::launcher::LaunchOptions;
using walk::launcher::makeTopology;
using walk::launcher::OnDeath;
using walk::launcher::kBelowChain;
using walk::launcher::kRestartMinLife;
using walk::launcher::onDeath;
using walk::launcher::ProcessSpec;
using walk::launcher::Role;
using walk::launcher::Topology;

const char* kRobotPushed =
    "name: t\nduration: 10\nmpc: {scheme: qp}\n"
    "push: {fraction: 0.02, time: 2.5, direction: 1, model: impulse, drop_height: 0.5, duration: 0.01}\n"
    "plant: {type: robot}\n";
const char* kLipm = "name: t\nduration: 10\nmpc: {scheme: qp}\n";

LaunchOptions options() {
  LaunchOptions o;
  o.bin = "/opt/walk/bin";
  o.scenario_path = "/tmp/s.yaml";
  o.mcap = "/tmp/out/run.mcap";
  o.domain = 42;
  return o;
}

std::vector<std::string> names(const Topology& t) {
  std::vector<std::string> n;
  for (const auto& p : t.processes) n.push_back(p.name);
  return n;
}

const ProcessSpec& find(const Topology& t, const std::string& name) {
  for (const auto& p : t.processes)
    if (p.name == name) return p;
  throw std::runtime_error("no process " + name);
}

// The value after `flag` in argv, "" if absent.
std::string arg(const ProcessSpec& p, const std::string& flag) {
  const auto it = std::find(p.argv.begin(), p.argv.end(), flag);
  return it == p.argv.end() || it + 1 == p.argv.end() ? "" : *(it + 1);
}

bool has(const ProcessSpec& p, const std::string& flag) {
  return std::find(p.argv.begin(), p.argv.end(), flag) != p.argv.end();
}

TEST(Topology, RobotLockstepRunStartsTheChainWithTheRecorderFirstAndThePlantLast) {
  const auto sc = walk::scenario::parseScenario(kRobotPushed);
  const Topology t = makeTopology(sc, options());
  EXPECT_EQ(names(t), (std::vector<std::string>{"walk-recorder", "walk-planner", "walk-estimator", "walk-mpc",
                                                "walk-injector", "walk-wbc", "walk-viz", "walk-plant"}));
  EXPECT_EQ(t.plant().role, Role::Plant);
  EXPECT_EQ(find(t, "walk-wbc").role, Role::Controller);
  EXPECT_FALSE(has(find(t, "walk-wbc"), "--no-dynamics-filter"));  // lockstep: the filter on
  EXPECT_EQ(t.plant().argv.front(), "/opt/walk/bin/walk-plant");
  // The plant waits for every service it started; the recorder subscribes to every stream of a
  // pushed robot run before it is ready.
  EXPECT_EQ(arg(t.plant(), "--require"), t.require);
  for (const char* n : {"walk-recorder", "walk-planner", "walk-estimator", "walk-mpc", "walk-injector", "walk-wbc",
                        "walk-viz"})
    EXPECT_NE(t.require.find(n), std::string::npos) << n;
  EXPECT_EQ(arg(find(t, "walk-recorder"), "--expect"), t.expect);
  EXPECT_NE(t.expect.find("wbc/joint_command"), std::string::npos);
  EXPECT_NE(t.expect.find("wbc/diagnostics"), std::string::npos);
  EXPECT_NE(t.expect.find("injector/perturbation"), std::string::npos);
  for (const auto& p : t.processes) {
    EXPECT_EQ(arg(p, "--domain"), "42") << p.name;
    EXPECT_FALSE(has(p, "--realtime")) << p.name;
    EXPECT_FALSE(has(p, "--rt-priority")) << p.name;
    EXPECT_EQ(p.env, t.env) << p.name;
  }
  // No polling in lockstep; the QoS file's plan deadline in lockstep (unset).
  EXPECT_EQ(t.env.at("WALK_DDS_SPIN_US"), "0");
  EXPECT_EQ(t.env.at("WALK_OWNED_DEADLINE_MS"), "");
  EXPECT_EQ(t.env.count("WALK_DDS_NAMING"), 0u);
}

TEST(Topology, RobotRealTimeWithStandbyUsesNormalSchedulingAndTheShortPlanDeadline) {
  const auto sc = walk::scenario::parseScenario(kRobotPushed);
  auto o = options();
  o.realtime = true;
  o.standby = true;
  o.mpc_die_at = 2.5;
  const Topology t = makeTopology(sc, o);
  EXPECT_EQ(t.rt_priority, 0);
  EXPECT_EQ(t.env.at("WALK_DDS_SPIN_US"), "500");
  EXPECT_EQ(std::stod(t.env.at("WALK_OWNED_DEADLINE_MS")), 20.0);
  const auto& standby = find(t, "walk-mpc-standby");
  EXPECT_EQ(standby.role, Role::Mpc);
  EXPECT_EQ(arg(standby, "--strength"), "50");
  EXPECT_EQ(arg(find(t, "walk-mpc"), "--strength"), "100");
  EXPECT_EQ(std::stod(arg(find(t, "walk-mpc"), "--die-at")), 2.5);
  EXPECT_FALSE(has(standby, "--die-at"));
  for (const char* n : {"walk-estimator", "walk-mpc", "walk-mpc-standby", "walk-plant"})
    EXPECT_TRUE(has(find(t, n), "--realtime")) << n;
  EXPECT_EQ(arg(find(t, "walk-wbc"), "--plan-deadline"), "0.15");
  EXPECT_TRUE(has(find(t, "walk-wbc"), "--no-dynamics-filter"));  // real time: off (README)
  EXPECT_NE(t.require.find("walk-mpc-standby"), std::string::npos);
  for (const auto& p : t.processes) EXPECT_FALSE(has(p, "--rt-priority")) << p.name;
}

TEST(Topology, ReducedPlantRealTimeRunsTheChainUnderFifoByRank) {
  const auto sc = walk::scenario::parseScenario(kLipm);
  auto o = options();
  o.realtime = true;
  const Topology t = makeTopology(sc, o);
  EXPECT_EQ(names(t), (std::vector<std::string>{"walk-recorder", "walk-planner", "walk-estimator", "walk-mpc",
                                                "walk-lipm-plant"}));
  EXPECT_EQ(t.rt_priority, 80);
  EXPECT_EQ(arg(t.plant(), "--rt-priority"), "80");
  EXPECT_EQ(arg(find(t, "walk-estimator"), "--rt-priority"), "78");
  EXPECT_EQ(arg(find(t, "walk-mpc"), "--rt-priority"), "77");
  EXPECT_EQ(arg(find(t, "walk-recorder"), "--rt-priority"), "70");
  // Outside the chain, below it: starved at normal scheduling beside CPU hogs, the planner held the
  // chain up (README, "Real time on a loaded machine").
  EXPECT_EQ(arg(find(t, "walk-planner"), "--rt-priority"), std::to_string(80 - kBelowChain));
  o.rt_priority = 15;
  EXPECT_EQ(arg(find(makeTopology(sc, o), "walk-planner"), "--rt-priority"), "1");  // at least 1
  o.rt_priority = -1;
  EXPECT_EQ(t.env.at("WALK_DDS_SPIN_US"), "0");
  EXPECT_EQ(t.expect.find("wbc/joint_command"), std::string::npos);
  EXPECT_EQ(t.expect.find("wbc/diagnostics"), std::string::npos);
  // Explicit choices win over the defaults; extra arguments go to their process.
  o.rt_priority = 0;
  o.spin_us = 200;
  o.record = false;
  o.plant_args = {"--seed=3"};
  o.mpc_args = {"--corrupt-at=1"};
  const Topology u = makeTopology(sc, o);
  EXPECT_EQ(u.processes.front().name, "walk-planner");
  EXPECT_EQ(u.require.find("walk-recorder"), std::string::npos);
  EXPECT_EQ(u.env.at("WALK_DDS_SPIN_US"), "200");
  EXPECT_TRUE(has(u.plant(), "--seed=3"));
  EXPECT_TRUE(has(find(u, "walk-mpc"), "--corrupt-at=1"));
  for (const auto& p : u.processes) EXPECT_FALSE(has(p, "--rt-priority")) << p.name;
}

TEST(Topology, RecorderArgumentsGoToTheRecorderOnly) {
  const auto sc = walk::scenario::parseScenario(kLipm);
  auto o = options();
  o.recorder_args = {"--profile=ros2"};
  const Topology t = makeTopology(sc, o);
  for (const auto& p : t.processes) EXPECT_EQ(has(p, "--profile=ros2"), p.name == "walk-recorder") << p.name;
}

TEST(Topology, OptionsThatCannotGoTogetherAreErrors) {
  const auto sc = walk::scenario::parseScenario(kLipm);
  auto o = options();
  o.ros2 = true;
  o.standby = true;
  EXPECT_THROW(makeTopology(sc, o), std::invalid_argument);
  o.standby = false;
  EXPECT_EQ(makeTopology(sc, o).env.at("WALK_DDS_NAMING"), "ros2");
  o = options();
  o.rt_priority = 5;  // the recorder would get -5
  EXPECT_THROW(makeTopology(sc, o), std::invalid_argument);
}

TEST(Topology, DescribeStartsWithTheLineScriptsParse) {
  const auto sc = walk::scenario::parseScenario(kRobotPushed);
  const std::string d = walk::launcher::describe(sc, makeTopology(sc, options()));
  const std::string first = d.substr(0, d.find('\n'));
  // deploy/multihost/run-multihost.sh's pattern.
  EXPECT_TRUE(std::regex_match(first, std::regex("plant=[a-z-]+ push=[01] duration=[0-9.e+-]+ ticks=[0-9]+ "
                                                 "require=[a-z,-]+ expect=[a-z/_,-]+")))
      << first;
  EXPECT_NE(first.find("plant=walk-plant push=1 duration=10 ticks=10000"), std::string::npos) << first;
  EXPECT_NE(d.find("\nprocess walk-wbc controller /opt/walk/bin/walk-wbc --domain 42"), std::string::npos) << d;
  EXPECT_NE(d.find("\nenv WALK_DDS_SPIN_US=0\n"), std::string::npos) << d;
}

TEST(Topology, FoxgloveBridgeIsStartedOnlyWhenAskedListensOnLoopbackAndIsNotWaitedFor) {
  const auto sc = walk::scenario::parseScenario(kRobotPushed);
  const Topology off = makeTopology(sc, options());
  const auto off_names = names(off);
  EXPECT_EQ(std::count(off_names.begin(), off_names.end(), "walk-foxglove-bridge"), 0);
  LaunchOptions o = options();
  o.foxglove_port = 8765;
  const Topology on = makeTopology(sc, o);
  const auto& b = find(on, "walk-foxglove-bridge");
  EXPECT_EQ(b.role, Role::Bridge);
  EXPECT_EQ(b.argv.front(), "/opt/walk/bin/walk-foxglove-bridge");
  EXPECT_EQ(arg(b, "--port"), "8765");
  EXPECT_EQ(arg(b, "--address"), "127.0.0.1");
  EXPECT_EQ(arg(b, "--domain"), "42");
  // It joins a running system: the plant does not wait for it, and it starts before the plant.
  EXPECT_EQ(on.require.find("walk-foxglove-bridge"), std::string::npos) << on.require;
  EXPECT_EQ(on.require, off.require);
  EXPECT_EQ(on.plant().role, Role::Plant);
  o.foxglove_port = 70000;
  EXPECT_THROW(makeTopology(sc, o), std::invalid_argument);
}

TEST(Supervision, TheTableOfDeaths) {
  const bool clean = true, dirty = false, partner = true, alone = false, robot = true, lipm = false;
  EXPECT_EQ(onDeath(Role::Plant, clean, alone, robot, false, 10.0), OnDeath::Finish);
  EXPECT_EQ(onDeath(Role::Plant, dirty, alone, robot, false, 10.0), OnDeath::FailRun);
  EXPECT_EQ(onDeath(Role::Recorder, dirty, alone, lipm, false, 10.0), OnDeath::Restart);
  EXPECT_EQ(onDeath(Role::Recorder, clean, alone, robot, false, 10.0), OnDeath::Restart);
  // A recorder that dies right after its start (a bad argument) would die again: the run fails.
  EXPECT_EQ(onDeath(Role::Recorder, dirty, alone, robot, false, 0.5 * kRestartMinLife), OnDeath::FailRun);
  EXPECT_EQ(onDeath(Role::Recorder, dirty, alone, robot, false, kRestartMinLife), OnDeath::Restart);
  for (const Role r : {Role::Planner, Role::Injector})
    EXPECT_EQ(onDeath(r, dirty, alone, lipm, false, 10.0), OnDeath::Degrade) << toString(r);
  EXPECT_EQ(onDeath(Role::Mpc, dirty, partner, lipm, false, 10.0), OnDeath::FailOver);
  EXPECT_EQ(onDeath(Role::Mpc, dirty, alone, robot, false, 10.0), OnDeath::Degrade);  // the controller rests
  EXPECT_EQ(onDeath(Role::Mpc, dirty, alone, lipm, false, 10.0), OnDeath::FailRun);   // nothing holds the LIPM
  // The Foxglove bridge only reads: the walk goes on without it, on either plant.
  EXPECT_EQ(onDeath(Role::Bridge, dirty, alone, robot, false, 10.0), OnDeath::Degrade);
  EXPECT_EQ(onDeath(Role::Bridge, clean, alone, lipm, false, 10.0), OnDeath::Degrade);
  for (const Role r : {Role::Estimator, Role::Controller, Role::Viz, Role::Tool}) {
    EXPECT_EQ(onDeath(r, dirty, alone, robot, false, 10.0), OnDeath::FailRun) << toString(r);
    EXPECT_EQ(onDeath(r, clean, alone, robot, false, 10.0), OnDeath::FailRun) << toString(r);  // early exit
  }
  // A run that is already failing restarts and degrades nothing.
  EXPECT_EQ(onDeath(Role::Recorder, dirty, alone, robot, true, 10.0), OnDeath::FailRun);
  EXPECT_EQ(onDeath(Role::Planner, dirty, alone, robot, true, 10.0), OnDeath::FailRun);
}

// --secure's folder reaches every child through its environment (the launcher sets no variable
// of its own process); without it the children keep the launcher's environment.
TEST(Topology, SecurityFolderIsInEveryChildsEnvironment) {
  const auto sc = walk::scenario::parseScenario(kLipm);
  auto o = options();
  EXPECT_EQ(makeTopology(sc, o).env.count("WALK_SECURITY_DIR"), 0u);
  o.security_dir = "/opt/walk/security";
  const Topology t = makeTopology(sc, o);
  EXPECT_EQ(t.env.at("WALK_SECURITY_DIR"), "/opt/walk/security");
  for (const auto& p : t.processes) EXPECT_EQ(p.env.at("WALK_SECURITY_DIR"), "/opt/walk/security") << p.name;
}

}  // namespace
