#include "services/tools/launcher/topology.hpp"

#include "common/lipm/plant_period.hpp"
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>



namespace walk::launcher {

namespace fs = std::filesystem;

Topology makeTopology(const scenario::Scenario& sc, const LaunchOptions& o) {
  if (o.ros2 && o.standby)
    throw std::invalid_argument("--ros2 and --standby: a hot standby needs exclusive ownership, which ROS 2 readers "
                                "cannot match");
  if (o.foxglove_port > 65535) throw std::invalid_argument("--foxglove " + std::to_string(o.foxglove_port) + ": not a TCP port (0..65535)");
  Topology t;
  t.robot = sc.plant.type == "robot";
  // SCHED_FIFO by default on the reduced plant (it keeps a restarted recorder gap-free beside
  // other load), normal scheduling on the robot, where it walks more reliably (the measurements:
  // README, "Real time on a loaded machine").
  t.rt_priority = o.rt_priority >= 0 ? o.rt_priority : (t.robot ? 0 : 80);
  if (t.rt_priority > 0 && t.rt_priority < 11) throw std::invalid_argument("--rt-priority must be 0 or 11..99");
  const bool fifo = o.realtime && t.rt_priority > 0;
  const auto exe = [&](const std::string& n) { return (fs::path(o.bin) / n).string(); };
  const std::string dom = std::to_string(o.domain);
  const std::string& scen = o.scenario_path;
  // Real time: the chain that answers each tick under SCHED_FIFO, the processes a tick waits on
  // later at lower priorities (plant P, controller P-1, estimator P-2, MPC P-3, recorder P-10),
  // and every other process below them (planner, injector, walk-viz: P-20, at least 1). Left at
  // normal scheduling beside CPU hogs, those starved, and the chain stalled on them: walk-estimator
  // 335 ms after tick 0 and 40-80 ms at random moments, with nice-19 hogs never (README, "Real
  // time on a loaded machine").
  const auto priority = [&](ProcessSpec& sp, int below) {
    if (fifo) sp.argv.insert(sp.argv.end(), {"--rt-priority", std::to_string(std::max(1, t.rt_priority - below))});
  };
  const auto add = [&](std::vector<std::string>& argv, const std::vector<std::string>& extra) {
    argv.insert(argv.end(), extra.begin(), extra.end());
  };
  auto& P = t.processes;

  t.require = "walk-estimator,walk-mpc,walk-planner";
  if (o.record) {
    // Ready once it has subscribed to every stream of the run, so the lockstep plant, which waits
    // for it, loses no tick.
    t.expect = "plant/state,plant/ground_truth,estimator/com_state,mpc/com_plan,planner/footstep_plan";
    if (t.robot) t.expect += ",wbc/joint_command,wbc/diagnostics";
    if (sc.push.push.fraction > 0) t.expect += ",injector/perturbation";
    P.push_back({"walk-recorder", {exe("walk-recorder"), "--domain", dom, "--out", o.mcap, "--expect", t.expect},
                 Role::Recorder, {}});
    add(P.back().argv, o.recorder_args);
    priority(P.back(), 10);
    t.require += ",walk-recorder";
  }
  P.push_back({"walk-planner", {exe("walk-planner"), "--domain", dom, "--scenario", scen}, Role::Planner, {}});
  priority(P.back(), kBelowChain);
  P.push_back({"walk-estimator", {exe("walk-estimator"), "--domain", dom, "--scenario", scen}, Role::Estimator, {}});
  if (o.realtime) P.back().argv.push_back("--realtime");
  priority(P.back(), 2);
  add(P.back().argv, o.estimator_args);
  P.push_back({"walk-mpc", {exe("walk-mpc"), "--domain", dom, "--scenario", scen, "--strength", "100"}, Role::Mpc, {}});
  if (o.mpc_die_at >= 0) P.back().argv.insert(P.back().argv.end(), {"--die-at", std::to_string(o.mpc_die_at)});
  if (o.realtime) P.back().argv.push_back("--realtime");
  priority(P.back(), 3);
  add(P.back().argv, o.mpc_args);
  if (o.standby) {
    P.push_back({"walk-mpc-standby",
                 {exe("walk-mpc"), "--domain", dom, "--scenario", scen, "--name", "walk-mpc-standby", "--strength", "50"},
                 Role::Mpc,
                 {}});
    if (o.realtime) P.back().argv.push_back("--realtime");
    priority(P.back(), 3);
    t.require += ",walk-mpc-standby";
  }
  if (sc.push.push.fraction > 0) {
    P.push_back({"walk-injector", {exe("walk-injector"), "--domain", dom, "--scenario", scen}, Role::Injector, {}});
    priority(P.back(), kBelowChain);
    t.require += ",walk-injector";
  }
  if (t.robot) {
    P.push_back({"walk-wbc", {exe("walk-wbc"), "--domain", dom, "--scenario", scen}, Role::Controller, {}});
    // Real time: an MPC tick's plan may be late by mpc/com_plan's deadline; with a standby, by the
    // ownership hand-over too, which must not look like a dead MPC.
    // Real time: the dynamics filter off, because its lookahead doubles the controller's tick
    // (README, "Benchmarks"); --wbc-arg=--dynamics-filter turns it on.
    if (o.realtime)
      P.back().argv.insert(P.back().argv.end(), {"--plan-deadline", o.standby ? "0.15" : "0.05", "--plan-wait", "0.0005",
                                                 "--no-dynamics-filter"});
    priority(P.back(), 1);
    add(P.back().argv, o.wbc_args);
    t.require += ",walk-wbc";
  }
  // walk-viz only reads (BEST_EFFORT: no writer waits for it); required so that the scene covers
  // the run from tick 0.
  if (o.viz == "on" || (o.viz == "auto" && t.robot)) {
    P.push_back({"walk-viz", {exe("walk-viz"), "--domain", dom, "--scenario", scen}, Role::Viz, {}});
    priority(P.back(), kBelowChain);
    t.require += ",walk-viz";
  }
  // The Foxglove bridge only reads (state streams BEST_EFFORT) and joins a running system: not
  // required, the plant does not wait for it, and its death does not end the walk.
  if (o.foxglove_port >= 0) {
    P.push_back({"walk-foxglove-bridge",
                 {exe("walk-foxglove-bridge"), "--domain", dom, "--port", std::to_string(o.foxglove_port), "--address",
                  o.foxglove_address, "--verbose"},
                 Role::Bridge,
                 {}});
    add(P.back().argv, o.bridge_args);
  }
  const std::string plant = t.robot ? "walk-plant" : "walk-lipm-plant";
  P.push_back({plant, {exe(plant), "--domain", dom, "--scenario", scen, "--require", t.require}, Role::Plant, {}});
  if (o.realtime) P.back().argv.push_back("--realtime");
  priority(P.back(), 0);
  add(P.back().argv, o.plant_args);

  // The children's environment. In real time on the robot, polling before sleeping takes the
  // wake-up latency off each hop of the tick chain, which must fit in 1 ms (README, speed); in
  // lockstep only throughput counts and polling processes take the two cores from the working
  // ones, on the reduced plant (ticks of ~0.1 ms) too; under FIFO a spinning real-time process
  // keeps a core from the others. Readers block at once there.
  t.spin_us = o.spin_us >= 0 ? o.spin_us : (t.robot && o.realtime && !fifo ? 500 : 0);
  t.env["WALK_DDS_SPIN_US"] = std::to_string(t.spin_us);
  // In real time the plant runs on while a hot standby takes over: 20 ms is four plans missed. In
  // lockstep the wall-clock gaps between plans are not the robot's time: the QoS file's 50 ms.
  const double deadline = o.owned_deadline_ms >= 0 ? o.owned_deadline_ms : (o.realtime ? 20.0 : 0.0);
  t.env["WALK_OWNED_DEADLINE_MS"] = deadline > 0 ? std::to_string(deadline) : "";
  if (o.ros2) t.env["WALK_DDS_NAMING"] = "ros2";
  if (!o.security_dir.empty()) t.env["WALK_SECURITY_DIR"] = o.security_dir;
  for (auto& sp : P) sp.env = t.env;
  return t;
}

std::string describe(const scenario::Scenario& sc, const Topology& t) {
  std::ostringstream os;
  const std::string plant = fs::path(t.plant().argv.front()).filename().string();
  os << "plant=" << plant << " push=" << (sc.push.push.fraction > 0 ? 1 : 0) << " duration=" << sc.duration
     << " ticks=" << std::llround(sc.duration / kPlantPeriod) << " require=" << t.require
     << " expect=" << t.expect << "\n";
  for (const auto& p : t.processes) {
    os << "process " << p.name << " " << toString(p.role);
    for (const auto& a : p.argv) os << " " << a;
    os << "\n";
  }
  for (const auto& [k, v] : t.env) os << "env " << k << "=" << v << "\n";
  return os.str();
}

const char* toString(OnDeath d) {
  switch (d) {
    case OnDeath::Finish: return "finish";
    case OnDeath::Restart: return "restart";
    case OnDeath::Degrade: return "degrade";
    case OnDeath::FailOver: return "fail over";
    case OnDeath::FailRun: return "fail the run";
  }
  return "?";
}

OnDeath onDeath(Role role, bool clean_exit, bool partner_alive, bool robot, bool run_failing, double lived_s) {
  if (role == Role::Plant) return clean_exit ? OnDeath::Finish : OnDeath::FailRun;
  if (role == Role::Mpc && partner_alive) return OnDeath::FailOver;
  if (run_failing) return OnDeath::FailRun;
  switch (role) {
    case Role::Recorder: return lived_s < kRestartMinLife ? OnDeath::FailRun : OnDeath::Restart;
    case Role::Planner:
    case Role::Injector:
    case Role::Bridge: return OnDeath::Degrade;
    case Role::Mpc: return robot ? OnDeath::Degrade : OnDeath::FailRun;
    default: return OnDeath::FailRun;
  }
}

}  // namespace walk::launcher
