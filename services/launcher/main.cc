// walk-launch: runs one scenario as separate processes over DDS and evaluates the recording.
//
//   walk-launch deploy/scenarios/canonical-qp.yaml --out out/qp
//
// Exit codes: 0 the run completed and survived; 2 bad arguments or scenario; 3 a process failed
// or died (the message names it); 4 the run completed but the robot did not survive; 1 other
// errors; 130 interrupted.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

#include "dds/naming.hpp"
#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/topics.hpp"
#include "scenario/scenario.hpp"
#include "service/service.hpp"
#include "services/launcher/evaluate.hpp"
#include "services/launcher/launcher.hpp"

namespace fs = std::filesystem;
using namespace walk;

namespace {


std::string timestamp() {
  const auto t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y%m%d-%H%M%S", std::localtime(&t));
  return b;
}

/// deploy/security/make-security.sh searched upwards from the executable's folder.
std::string findSecurityScript(const std::string& bin) {
  fs::path dir = fs::absolute(bin);
  for (int i = 0; i < 6; ++i) {
    const fs::path cand = dir / "deploy" / "security" / "make-security.sh";
    if (fs::is_regular_file(cand)) return cand.string();
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  throw std::runtime_error("--secure: deploy/security/make-security.sh not found above " + bin +
                           " (give a ready folder with --security-dir)");
}

/// The security folder has the CA, the governance and an identity for every name in `names`.
bool securityComplete(const fs::path& dir, const std::vector<std::string>& names) {
  if (!fs::is_regular_file(dir / "ca" / "ca.pem") || !fs::is_regular_file(dir / "governance.p7s")) return false;
  for (const auto& n : names) {
    const fs::path id = dir / "identities" / n;
    for (const char* f : {"cert.pem", "key.pem", "permissions.p7s"})
      if (!fs::is_regular_file(id / f)) return false;
  }
  return true;
}

/// Makes the security folder with make-security.sh unless it is complete already.
void prepareSecurity(const std::string& dir, const std::string& bin, const std::vector<std::string>& names,
                     const std::string& log) {
  if (securityComplete(dir, names)) {
    std::fprintf(stderr, "walk-launch: DDS Security on, reusing %s\n", dir.c_str());
    return;
  }
  const std::string script = findSecurityScript(bin);
  std::fprintf(stderr, "walk-launch: DDS Security on, making %s with %s\n", dir.c_str(), script.c_str());
  std::vector<launcher::Child> tool{launcher::startChild({"make-security", {"/bin/bash", script, dir}, false}, log)};
  int st = 0;
  while (waitpid(tool[0].pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    throw std::runtime_error("--secure: " + script + " failed (see " + log + ")");
  }
  if (!securityComplete(dir, names)) {
    throw std::runtime_error("--secure: " + dir + " still lacks an identity for one of the services after " + script);
  }
}

/// With DDS Security, starts are serialized: Fast DDS 2.9.1 left a pair of participants whose
/// authentication handshakes overlapped unmatched for good in about one run of three (measured
/// with tests/integration/security/mesh_probe.cc). Waits until the launcher has authenticated
/// every participant of the child `name` (the recorder has two), then lets the child finish its
/// handshakes with the others. Gives up after 15 s (the run then fails on the services' own
/// startup timeouts, with their messages).
void awaitAuthenticated(const dds::Participant& participant, const std::string& name, pid_t pid) {
  const std::size_t want = name == "walk-recorder" ? 2 : 1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  std::uint64_t gen = participant.discoveryGeneration();
  for (;;) {
    std::size_t seen = 0;
    for (const auto& p : participant.participants())
      if (p.name == name || p.name.rfind(name + "-", 0) == 0) ++seen;
    if (seen >= want) break;
    if (std::chrono::steady_clock::now() > deadline || kill(pid, 0) != 0) {
      std::fprintf(stderr, "walk-launch: %s (pid %d) not authenticated after 15 s\n", name.c_str(), pid);
      return;
    }
    gen = participant.waitDiscoveryChange(gen, std::chrono::milliseconds(100));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "walk-launch: runs a scenario's processes (recorder, planner, estimator, MPC, injector, plant) over\n"
      "DDS, waits for them to be ready, runs to the end, stops everything and evaluates the recording."};
  std::string scenario_file, out, bin = service::executableDir();
  int domain = -1;
  bool realtime = false, no_record = false, standby = false, secure = false, describe = false;
  std::string security_dir;
  std::vector<std::string> evaluate_only, wbc_args, plant_args, mpc_args, estimator_args;
  int spin_us = -1;
  int rt_priority = -1;
  double owned_deadline_ms = -1;
  double timeout = 0;
  app.add_option("scenario", scenario_file, "scenario YAML")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "output folder (default out/<scenario>-<time>)");
  app.add_option("--domain", domain, "DDS domain id (default: a fresh one from the pid)")->check(CLI::Range(0, 232));
  app.add_option("--bin", bin, "folder of the walk-* executables")->check(CLI::ExistingDirectory);
  app.add_flag("--realtime", realtime, "pace the plant by the wall clock (default: lockstep)");
  app.add_option("--spin-us", spin_us,
                 "how long every process polls for its next sample before it sleeps, in microseconds (env "
                 "WALK_DDS_SPIN_US of the children; default 500 on the robot, where a tick is a chain of processes "
                 "answering each other and polling takes the wake-up latency off each hop; 0 on the reduced plant, "
                 "whose ticks are so short that polling processes only take the CPU from the others)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--rt-priority", rt_priority,
                 "with --realtime: SCHED_FIFO priority of the 1 kHz chain (plant P, walk-wbc P-1, walk-estimator "
                 "P-2, walk-mpc P-3, walk-recorder P-10; memory locked), so that other programs cannot delay a tick or "
                 "starve the recording; 0 turns it off. Default: 80 on the reduced plant; 0 on the robot, where five "
                 "FIFO processes on two cores (a hot standby's two MPCs among them) missed more deadlines and fell "
                 "where normal scheduling with polling walked (README, \"Real time\"). A process that is not "
                 "allowed warns and runs with normal scheduling")
      ->check(CLI::Range(0, 99));
  app.add_option("--plan-owner-deadline", owned_deadline_ms,
                 "DDS deadline of mpc/com_plan in ms (env WALK_OWNED_DEADLINE_MS of the children): how long a "
                 "silent primary MPC keeps the stream before a hot standby takes over (default 20 with --realtime, "
                 "where the robot walks on during the hand-over; otherwise 0: the QoS file's 50)")
      ->check(CLI::Range(0.0, 60000.0));
  app.add_option("--plant-arg", plant_args,
                 "an extra argument for the plant, repeatable (e.g. --plant-arg=--drop-commands=0.05)");
  app.add_option("--mpc-arg", mpc_args,
                 "an extra argument for the primary walk-mpc, repeatable (e.g. --mpc-arg=--corrupt-at=1.0)");
  app.add_option("--estimator-arg", estimator_args,
                 "an extra argument for walk-estimator, repeatable (e.g. --estimator-arg=--corrupt-at=1.0)");
  app.add_option("--wbc-arg", wbc_args,
                 "an extra argument for walk-wbc, repeatable (e.g. --wbc-arg=--stabilizer, --wbc-arg=--no-pipeline)")
      ->allow_extra_args(false);
  double mpc_die_at = -1.0;
  app.add_option("--mpc-die-at", mpc_die_at,
                 "fault injection for tests: the primary walk-mpc kills itself (SIGKILL) at this plant time [s]");
  app.add_flag("--secure", secure,
               "DDS Security on (authentication, encryption, access control) for every process; makes the "
               "security folder with deploy/security/make-security.sh unless it is complete");
  app.add_option("--security-dir", security_dir,
                 "security folder for --secure (default: env WALK_SECURITY_DIR, else <bin>/../security)");
  app.add_option("--evaluate-only", evaluate_only,
                 "start nothing: evaluate these recordings (one run, in order) of the scenario into --out "
                 "(summary.json, run.png)")
      ->check(CLI::ExistingFile);
  app.add_flag("--describe", describe,
               "start nothing: print the scenario's run as shell words (plant=EXE push=0|1 duration=S ticks=N "
               "require=LIST expect=LIST: the plant's --require and the recorder's --expect)");
  app.add_flag("--no-record", no_record, "do not start the recorder (no evaluation)");
  std::string viz = "auto";
  app.add_option("--viz", viz,
                 "walk-viz, the 3D scene for Foxglove (viz/scene, viz/tf): on, off, or auto (on for robot runs)")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_flag("--standby", standby, "also run a hot-standby MPC (walk-mpc-standby, lower ownership strength)");
  app.add_option("--timeout", timeout, "abort the run after this many wall seconds (default: 60 + 20 x duration)");
  bool ros2 = false;
  app.add_flag("--ros2", ros2,
               "ROS 2 names on the wire for every process (WALK_DDS_NAMING=ros2): topics rt/walk/..., types "
               "walk_msgs::msg::dds_::..._; not with --standby (ROS 2 readers need shared ownership)");
  CLI11_PARSE(app, argc, argv);

  return service::runMain("walk-launch", [&]() -> int {
    if (ros2 && standby) throw std::invalid_argument("--ros2 and --standby: a hot standby needs exclusive ownership, "
                                                     "which ROS 2 readers cannot match");
    if (ros2) {
      // Children inherit it; this process's own participant (status) uses it too.
      setenv("WALK_DDS_NAMING", "ros2", 1);
      dds::setNaming(dds::Naming::kRos2);
    }
    const scenario::Scenario sc = scenario::loadScenarioFile(scenario_file);
    if (domain < 0) domain = 100 + static_cast<int>(getpid() % 120);
    if (out.empty()) out = "out/" + sc.name + "-" + timestamp();
    if (!describe) fs::create_directories(fs::path(out) / "logs");
    if (timeout <= 0) timeout = 60.0 + 20.0 * sc.duration;
    const bool robot = sc.plant.type == "robot";
    const std::string mcap = (fs::path(out) / "run.mcap").string();
    const std::string dom = std::to_string(domain);
    const std::string scen = fs::absolute(scenario_file).string();
    auto exe = [&](const std::string& n) {
      const auto p = fs::path(bin) / n;
      if (!fs::exists(p)) throw std::runtime_error("executable " + p.string() + " not found (build first, or --bin)");
      return p.string();
    };
    // Evaluates the recordings of one run into summary.json and run.png of `out`; 0 survived, 4 did not.
    bool mpc_lost = false;  // the MPC died without a standby: the walk was cut short on purpose
    auto evaluate = [&](const std::vector<std::string>& files) -> int {
      auto ev = launcher::evaluateRecordings(files, sc.mpc.inset, 0.05);
      if (standby && mpc_die_at >= 0 && ev.ticks.count(dds::topics::kComPlan)) {
        // The failover: the longest wait for a new plan tick around the kill (the primary's last
        // plan to the standby's first), in wall time.
        const auto kill_tick = static_cast<std::uint64_t>(std::llround(mpc_die_at / service::kPlantDt));
        ev.failover_ms = static_cast<double>(ev.ticks.at(dds::topics::kComPlan).longestWaitNear(kill_tick, 10)) / 1e6;
        std::fprintf(stderr, "walk-launch: failover at t = %.3f s: %.1f ms of wall time between new plans\n", mpc_die_at,
                     ev.failover_ms);
      }
      {
        std::ofstream js(fs::path(out) / "summary.json");
        js << ev.toJson() << "\n";
      }
      char title[160];
      std::snprintf(title, sizeof title, "%s (%s, %s plant, push %.0f%%)", sc.name.c_str(),
                    lipm::to_string(sc.mpc.scheme), sc.plant.type.c_str(), 100 * sc.push.push.fraction);
      try {
        launcher::plotEvaluation(ev, (fs::path(out) / "run.png").string(), title, sc.mpc.inset);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "walk-launch: figure not written: %s\n", e.what());
      }
      std::printf("%s\n", ev.toJson().c_str());
      bool survived = ev.survived;
      std::string reason = ev.reason;
      if (robot) {
        // On the robot the true support is the soles in contact (walk-robot-eval), not the plan's
        // boxes; it also draws Fig. 2 (multibody CoP against the MPC's LIPM CoP).
        launcher::ProcessSpec eval_spec{"walk-robot-eval",
             {exe("walk-robot-eval"), files.front(), "--png", (fs::path(out) / "fig2.png").string(), "--csv",
              (fs::path(out) / "ticks.csv").string(), "--json", (fs::path(out) / "robot_summary.json").string(),
              "--title", std::string("Fig. 2, ") + sc.name},
             false};
        if (mpc_lost) eval_spec.argv.push_back("--cut-short");
        auto c = launcher::startChild(eval_spec, (fs::path(out) / "logs" / "walk-robot-eval.log").string());
        int st = 0;
        waitpid(c.pid, &st, 0);
        survived = WIFEXITED(st) && WEXITSTATUS(st) == 0;
        std::ifstream js(fs::path(out) / "robot_summary.json");
        std::string line;
        std::getline(js, line);
        std::printf("%s\n", line.c_str());
        reason = survived ? "" : "robot evaluation (logs/walk-robot-eval.log, robot_summary.json) says no";
      }
      std::fprintf(stderr, "walk-launch: %s%s%s; results in %s\n", survived ? "SURVIVED" : "DID NOT SURVIVE",
                   survived ? "" : ": ", reason.c_str(), out.c_str());
      return survived ? 0 : 4;
    };
    if (!evaluate_only.empty()) return evaluate(evaluate_only);
    std::vector<launcher::ProcessSpec> specs;
    // Measured (README, "Real time"): on the robot, FIFO made the pushed walk with a hot standby
    // fall 2 of 3 times where normal scheduling walked 3 of 3; on the reduced plant FIFO is what
    // keeps a restarted recorder gap-free beside two CPU hogs.
    if (rt_priority < 0) rt_priority = robot ? 0 : 80;
    if (rt_priority > 0 && rt_priority < 11) throw std::invalid_argument("--rt-priority must be 0 or 11..99");
    // The recorder, in real time, under the chain but above every normal program: a starved
    // recorder loses the run.
    const auto recorderRt = [&](std::vector<std::string>& argv) {
      if (realtime && rt_priority > 0) argv.insert(argv.end(), {"--rt-priority", std::to_string(rt_priority - 10)});
    };
    std::string require = "walk-estimator,walk-mpc,walk-planner", expect;
    if (!no_record) {
      // The recorder is ready once it has subscribed to every stream of the run, so the lockstep
      // plant, which waits for it, loses no tick.
      expect = "plant/state,plant/ground_truth,estimator/com_state,mpc/com_plan,planner/footstep_plan";
      if (robot) expect += ",wbc/joint_command";
      if (sc.push.push.fraction > 0) expect += ",injector/perturbation";
      specs.push_back({"walk-recorder", {exe("walk-recorder"), "--domain", dom, "--out", mcap, "--expect", expect}, false});
      recorderRt(specs.back().argv);
      require += ",walk-recorder";
    }
    specs.push_back({"walk-planner", {exe("walk-planner"), "--domain", dom, "--scenario", scen}, false});
    specs.push_back({"walk-estimator", {exe("walk-estimator"), "--domain", dom, "--scenario", scen}, false});
    specs.back().argv.insert(specs.back().argv.end(), estimator_args.begin(), estimator_args.end());
    specs.push_back({"walk-mpc", {exe("walk-mpc"), "--domain", dom, "--scenario", scen, "--strength", "100"}, false});
    if (mpc_die_at >= 0) specs.back().argv.insert(specs.back().argv.end(), {"--die-at", std::to_string(mpc_die_at)});
    specs.back().argv.insert(specs.back().argv.end(), mpc_args.begin(), mpc_args.end());
    if (standby) {
      specs.push_back({"walk-mpc-standby",
                       {exe("walk-mpc"), "--domain", dom, "--scenario", scen, "--name", "walk-mpc-standby",
                        "--strength", "50"},
                       false});
      require += ",walk-mpc-standby";
    }
    if (realtime)
      for (auto& sp : specs)
        if (sp.name == "walk-estimator" || sp.name.rfind("walk-mpc", 0) == 0) sp.argv.push_back("--realtime");
    // Real time: the chain that answers each tick runs under SCHED_FIFO, above every normal
    // program; the processes a tick waits on later get lower priorities.
    const auto rtArgs = [&](launcher::ProcessSpec& sp, int below) {
      if (realtime && rt_priority > 0)
        sp.argv.insert(sp.argv.end(), {"--rt-priority", std::to_string(rt_priority - below)});
    };
    for (auto& sp : specs) {
      if (sp.name == "walk-estimator") rtArgs(sp, 2);
      if (sp.name.rfind("walk-mpc", 0) == 0) rtArgs(sp, 3);
    }
    if (sc.push.push.fraction > 0) {
      specs.push_back({"walk-injector", {exe("walk-injector"), "--domain", dom, "--scenario", scen}, false});
      require += ",walk-injector";
    }
    if (robot) {
      specs.push_back({"walk-wbc", {exe("walk-wbc"), "--domain", dom, "--scenario", scen}, false});
      // Real time: an MPC tick's plan may be late by the QoS deadline of mpc/com_plan (50 ms); with
      // a standby, by the ownership hand-over too (the readers' deadline, then the next MPC tick:
      // 65 ms measured), which must not look like a dead MPC.
      if (realtime)
        specs.back().argv.insert(specs.back().argv.end(),
                                 {"--plan-deadline", standby ? "0.15" : "0.05", "--plan-wait", "0.0005"});
      rtArgs(specs.back(), 1);
      specs.back().argv.insert(specs.back().argv.end(), wbc_args.begin(), wbc_args.end());
      require += ",walk-wbc";
    }
    // walk-viz only reads (BEST_EFFORT, so no writer waits for it) and writes viz/* topics no
    // controller reads; it is required so that the scene covers the run from tick 0.
    if (viz == "on" || (viz == "auto" && robot)) {
      specs.push_back({"walk-viz", {exe("walk-viz"), "--domain", dom, "--scenario", scen}, false});
      require += ",walk-viz";
    }
    launcher::ProcessSpec plant{robot ? "walk-plant" : "walk-lipm-plant",
                                {exe(robot ? "walk-plant" : "walk-lipm-plant"), "--domain", dom, "--scenario", scen,
                                 "--require", require},
                                true};
    if (realtime) plant.argv.push_back("--realtime");
    rtArgs(plant, 0);
    plant.argv.insert(plant.argv.end(), plant_args.begin(), plant_args.end());
    specs.push_back(plant);
    if (describe) {
      std::printf("plant=%s push=%d duration=%.6g ticks=%lld require=%s expect=%s\n", plant.name.c_str(),
                  sc.push.push.fraction > 0 ? 1 : 0, sc.duration,
                  static_cast<long long>(std::llround(sc.duration / service::kPlantDt)), require.c_str(),
                  expect.c_str());
      return 0;
    }

    if (secure) {
      if (security_dir.empty()) {
        const char* env = std::getenv("WALK_SECURITY_DIR");
        security_dir = env != nullptr && *env != '\0' ? env : (fs::path(bin) / ".." / "security").string();
      }
      security_dir = fs::weakly_canonical(fs::absolute(security_dir)).string();
      std::vector<std::string> names{"walk-launch"};
      for (const auto& s : specs) names.push_back(s.name);
      prepareSecurity(security_dir, bin, names, (fs::path(out) / "logs" / "make-security.log").string());
      // Children inherit the environment.
      setenv("WALK_SECURITY_DIR", security_dir.c_str(), 1);
    } else if (!security_dir.empty()) {
      throw std::invalid_argument("--security-dir needs --secure");
    } else if (const char* env = std::getenv("WALK_SECURITY_DIR"); env != nullptr && *env != '\0') {
      std::fprintf(stderr, "walk-launch: WALK_SECURITY_DIR=%s is set: every process runs with DDS Security\n", env);
    }

    // On the robot a tick is a chain of processes answering each other; polling briefly before
    // sleeping takes the wake-up latency off each hop (README, speed: lockstep 1.25 -> 1.45x real
    // time; in real time the robot walks with it and falls without). The reduced plant's ticks
    // are ~0.1 ms: there polling only takes the two cores from the processes that work (9.7x ->
    // 6-8x real time).
    // Polling under SCHED_FIFO would keep a core from the processes a tick waits on (and the
    // kernel throttles real-time tasks that use more than 95% of a second): block at once there.
    if (spin_us < 0) spin_us = robot && !(realtime && rt_priority > 0) ? 500 : 0;
    setenv("WALK_DDS_SPIN_US", std::to_string(spin_us).c_str(), 1);
    // In real time the plant runs on while a hot standby takes over; the controller plays the last
    // plan's horizon meanwhile, so the push recovery starts that much later (with 50 ms, killing
    // the primary at the push's very moment made the robot fall 2 of 3 times). The MPC publishes
    // every 5 ms: 20 ms is four plans missed. In lockstep the wall-clock gaps between plans are
    // not the robot's time; the QoS file's 50 ms stays.
    if (owned_deadline_ms < 0) owned_deadline_ms = realtime ? 20.0 : 0.0;
    if (owned_deadline_ms > 0)
      setenv("WALK_OWNED_DEADLINE_MS", std::to_string(owned_deadline_ms).c_str(), 1);
    else
      unsetenv("WALK_OWNED_DEADLINE_MS");

    // Interrupted, the launcher stops the services and then the recorder, each group SIGTERM then
    // SIGKILL after 5 s, and cleans shared memory: up to ~11 s before it can exit 130.
    service::installStopHandlers(20.0, 130);
    // The launcher's own view of the run: statuses, for progress and failures.
    // Destroyed before the last shared-memory cleanup, so that its own segments go too.
    std::optional<dds::Participant> participant(std::in_place, "walk-launch", domain);
    std::optional<dds::Reader<msg::ServiceStatus>> status(std::in_place, *participant, dds::topics::kStatus, 1024);
    std::vector<std::string> recordings{mcap};
    // One attempt: start everything, run to the end, stop everything. Returns the exit code and
    // sets `early` when the run failed before the plant reached 3 s of walk time.
    auto attempt = [&](bool& early) -> int {

    std::vector<launcher::Child> children;
    std::ofstream pids(fs::path(out) / "pids.txt");
    try {
      for (const auto& s : specs) {
        children.push_back(launcher::startChild(s, (fs::path(out) / "logs" / (s.name + ".log")).string()));
        pids << s.name << ' ' << children.back().pid << std::endl;
        std::fprintf(stderr, "walk-launch: started %-16s pid %d\n", s.name.c_str(), children.back().pid);
        if (s.name == "walk-recorder") std::this_thread::sleep_for(std::chrono::milliseconds(200));
        if (secure) awaitAuthenticated(*participant, s.name, children.back().pid);
      }
    } catch (...) {
      launcher::stopChildren(children, 3.0);
      throw;
    }
    std::fprintf(stderr, "walk-launch: scenario %s on domain %d, output %s\n", sc.name.c_str(), domain, out.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    int rc = 0;
    std::string failure;
    double last_progress = -1;
    const std::size_t plant_index = children.size() - 1;
    std::vector<std::string> failovers;
    std::vector<launcher::Child> dead_recorders;
    recordings = {mcap};
    int recorder_restarts = 0;
    double plant_time = -1.0;
    bool broken = false;  // a service reported a secure channel that never delivers
    for (;;) {
      msg::ServiceStatus st;
      while (status->take(st)) {
        if (st.state() == "failed" && failure.empty()) failure = st.who() + " failed: " + st.last_error();
        if (st.state() == "failed" && st.last_error().rfind("secure matching incomplete", 0) == 0) broken = true;
        if (st.who() == children[plant_index].spec.name && st.state() == "running") plant_time = std::max(plant_time, st.time());
        if (st.who() == children[plant_index].spec.name && st.state() == "running" && st.time() >= last_progress + 1.0) {
          last_progress = st.time();
          std::fprintf(stderr, "walk-launch: t = %5.1f / %.1f s\n", st.time(), sc.duration);
        }
      }
      if (broken) {
        rc = 3;
        break;
      }
      const int i = launcher::reapOne(children);
      if (i >= 0) {
        const auto& c = children[static_cast<std::size_t>(i)];
        if (static_cast<std::size_t>(i) == plant_index && c.clean()) break;
        // A dead MPC with its partner alive is a failover, not a failure.
        const bool mpc = c.spec.name == "walk-mpc" || c.spec.name == "walk-mpc-standby";
        bool partner_alive = false;
        for (const auto& o : children)
          if (&o != &c && !o.exited && (o.spec.name == "walk-mpc" || o.spec.name == "walk-mpc-standby"))
            partner_alive = true;
        if (c.spec.name == "walk-recorder" && rc == 0) {
          // The recorder died: what it wrote reads back up to its last flush; start a new file
          // and go on. The new recorder records from its own start (--live): asking the writers
          // for their kept history while they publish at 1 kHz stalled the fast streams for good
          // on a loaded machine (README, "Recorder restart").
          const std::string next = (fs::path(out) / ("run-" + std::to_string(++recorder_restarts) + ".mcap")).string();
          launcher::ProcessSpec spec = c.spec;
          spec.argv = {exe("walk-recorder"), "--domain", dom, "--out", next, "--live", "--verbose"};
          recorderRt(spec.argv);
          std::fprintf(stderr, "walk-launch: RECORDER RESTART: walk-recorder (pid %d) died (%s); recording to %s\n",
                       c.pid, c.describe().c_str(), next.c_str());
          dead_recorders.push_back(c);
          children[static_cast<std::size_t>(i)] =
              launcher::startChild(spec, (fs::path(out) / "logs" / "walk-recorder.log").string());
          pids << "walk-recorder " << children[static_cast<std::size_t>(i)].pid << std::endl;
          recordings.push_back(next);
          continue;
        }
        if ((c.spec.name == "walk-planner" || c.spec.name == "walk-injector") && rc == 0) {
          // Their last samples are TRANSIENT_LOCAL and already delivered: the plan (and a pending
          // push) stay in force; the walk goes on without replanning.
          std::fprintf(stderr, "walk-launch: DEGRADED: %s (pid %d) died (%s); its last plan stays in force\n",
                       c.spec.name.c_str(), c.pid, c.describe().c_str());
          failovers.push_back(c.spec.name);
          continue;
        }
        if (mpc && !partner_alive && robot && rc == 0) {
          // No standby: the whole-body controller plays the rest of the last horizon and brings
          // the robot to rest in double support; the run goes on to its end and the recording says
          // whether the robot stayed up.
          std::fprintf(stderr, "walk-launch: DEGRADED: %s (pid %d) died (%s) and there is no standby; the whole-body "
                       "controller brings the robot to rest\n", c.spec.name.c_str(), c.pid, c.describe().c_str());
          failovers.push_back(c.spec.name);
          mpc_lost = true;
          continue;
        }
        if (mpc && partner_alive) {
          const double at = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          std::fprintf(stderr, "walk-launch: FAILOVER: %s (pid %d) died (%s) at %.2f s wall; the other MPC goes on\n",
                       c.spec.name.c_str(), c.pid, c.describe().c_str(), at);
          failovers.push_back(c.spec.name);
          continue;
        }
        failure = c.spec.name + " (pid " + std::to_string(c.pid) + ") died: " + c.describe();
        rc = 3;
        break;
      }
      if (service::stopRequested()) {
        failure = "interrupted";
        rc = 130;
        break;
      }
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout) {
        failure = "timed out after " + std::to_string(timeout) + " s";
        rc = 3;
        break;
      }
      status->waitFor(std::chrono::milliseconds(20));
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Let the recorder take the last samples, stop the services, the recorder last.
    if (rc == 0) std::this_thread::sleep_for(std::chrono::milliseconds(300));
    std::vector<launcher::Child> services, recorder;
    for (auto& c : children) (c.spec.name == "walk-recorder" ? recorder : services).push_back(c);
    launcher::stopChildren(services, 5.0);
    launcher::stopChildren(recorder, 5.0);
    launcher::cleanSharedMemory();
    for (const auto* group : {&services, &recorder})
      for (const auto& c : *group) {
        const bool failed_over = std::find(failovers.begin(), failovers.end(), c.spec.name) != failovers.end();
        const bool ok = c.clean() || failed_over ||
                        (rc != 0 && c.exited && WIFSIGNALED(c.status) && WTERMSIG(c.status) == SIGTERM);
        std::fprintf(stderr, "walk-launch: %-16s pid %-7d %s\n", c.spec.name.c_str(), c.pid, c.describe().c_str());
        if (!ok && rc == 0) {
          rc = 3;
          failure = c.spec.name + " (pid " + std::to_string(c.pid) + ") ended badly: " + c.describe();
        }
      }
    early = plant_time < 3.0;
    if (rc != 0) {
      std::fprintf(stderr, "walk-launch: FAILED: %s (logs in %s/logs)\n", failure.c_str(), out.c_str());
      return rc;
    }
    std::fprintf(stderr, "walk-launch: run finished in %.2f s wall\n", wall);
    return 0;
    };
    // With DDS Security, Fast DDS 2.9.1 now and then leaves a pair of endpoints unmatched for good
    // (the services then fail at start-up with "secure matching incomplete" or their startup
    // timeout): such a run is started again from scratch, up to 3 attempts, the failed attempt's
    // logs kept in attempt-N/.
    const int attempts = secure ? 3 : 1;
    int rc = 0;
    for (int n = 1; n <= attempts; ++n) {
      bool early = false;
      rc = attempt(early);
      if (rc != 3 || !early || n == attempts || service::stopRequested()) break;
      const fs::path keep = fs::path(out) / ("attempt-" + std::to_string(n));
      std::error_code ec;
      fs::remove_all(keep, ec);
      fs::create_directories(keep, ec);
      fs::rename(fs::path(out) / "logs", keep / "logs", ec);
      fs::create_directories(fs::path(out) / "logs", ec);
      for (const auto& r : recordings) fs::remove(r, ec);
      std::fprintf(stderr, "walk-launch: RESTART: secure start-up did not complete (attempt %d of %d, logs kept in %s); "
                   "starting again\n", n, attempts, keep.c_str());
    }
    status.reset();
    participant.reset();
    launcher::cleanSharedMemory(domain);
    if (rc != 0) return rc;
    if (no_record) return 0;
    return evaluate(recordings);
  });
}
