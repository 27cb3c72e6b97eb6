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
#include <sstream>
#include <string>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

#include "common/lipm/plant_period.hpp"
#include "common/dds/domain_lock.hpp"
#include "common/dds/naming.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/topics.hpp"
#include "common/scenario/scenario.hpp"
#include "common/service/process.hpp"
#include "common/service/realtime.hpp"
#include "services/tools/launcher/evaluate.hpp"
#include "services/tools/launcher/launcher.hpp"
#include "services/tools/launcher/topology.hpp"
#include "services/tools/robot_eval/robot_eval.hpp"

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
  std::vector<launcher::Child> tool{launcher::startChild({"make-security", {"/bin/bash", script, dir}, launcher::Role::Tool, {}}, log)};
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

/// With DDS Security, starts are serialized, because Fast DDS 2.9.1 can leave two participants
/// whose authentication handshakes overlap unmatched for good (tests/integration/security/
/// mesh_probe.cc reproduces it). Waits until the launcher has authenticated every participant of
/// the child `name` (the recorder has two), then lets the child finish its handshakes with the
/// others. Gives up after 15 s (the run then fails on the services' own startup timeouts, with
/// their messages).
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


/// The port of `--foxglove [PORT]`: 8765 without a value. Throws std::invalid_argument.
int foxglovePort(const std::string& arg) {
  if (arg.empty()) return 8765;
  std::size_t used = 0;
  int port = -1;
  try {
    port = std::stoi(arg, &used);
  } catch (const std::exception&) {
  }
  if (used != arg.size() || port < 0 || port > 65535)
    throw std::invalid_argument("--foxglove '" + arg + "': not a TCP port (0..65535)");
  return port;
}

/// A bridge that cannot have its port is a configuration error before anything starts (not a
/// degraded run later). Port 0 is any free one.
void requireFoxglovePortFree(const launcher::LaunchOptions& lo) {
  if (lo.foxglove_port <= 0) return;
  std::string why;
  if (!launcher::tcpPortFree(lo.foxglove_address, lo.foxglove_port, why))
    throw std::invalid_argument("--foxglove " + std::to_string(lo.foxglove_port) + ": cannot listen on " +
                                lo.foxglove_address + ":" + std::to_string(lo.foxglove_port) + ": " + why +
                                " (another bridge running? choose another port)");
}

/// One run: what it was started with and what happened to it.
struct RunContext {
  const scenario::Scenario& sc;
  const launcher::Topology& topo;
  const launcher::LaunchOptions& opt;
  std::string out;
  double timeout = 0;
  double failover_at = -1;   ///< the primary MPC's planned death (--standby --mpc-die-at) [s of plant time]
  bool secure = false;
  bool mpc_lost = false;     ///< the MPC died without a standby: the walk was cut short on purpose
  std::vector<std::string> recordings;  ///< run.mcap, then one file per recorder restart
  std::string path(const std::string& name) const { return (fs::path(out) / name).string(); }
};

/// Evaluates the recordings of one run into summary.json and run.png (and on the robot fig2.png,
/// ticks.csv, robot_summary.json); prints one verdict. 0 survived, 4 did not.
int evaluateRun(const RunContext& run, const std::vector<std::string>& files, bool cut_short) {
  const auto& sc = run.sc;
  const recording::Recording rec = recording::read(files);
  auto ev = launcher::evaluate(rec, sc.mpc.inset, 0.05);
  if (run.failover_at >= 0 && ev.ticks.count(dds::topics::kComPlan)) {
    // The failover: the longest wait for a new plan tick around the kill (the primary's last plan
    // to the standby's first), in wall time.
    const auto kill_tick = static_cast<std::uint64_t>(std::llround(run.failover_at / kPlantPeriod));
    ev.failover_ms = static_cast<double>(ev.ticks.at(dds::topics::kComPlan).longestWaitNear(kill_tick, 10)) / 1e6;
    std::fprintf(stderr, "walk-launch: failover at t = %.3f s: %.1f ms of wall time between new plans\n",
                 run.failover_at, ev.failover_ms);
  }
  if (run.topo.robot) {
    // On the robot the true support is the soles in contact, not the plan's boxes: the robot
    // evaluation gives the verdict (and Fig. 2).
    const auto e = sim::evaluateRobot(rec, "", 0.05, 0.05, 5e-4, cut_short);
    try {
      sim::plotFig2(e, run.path("fig2.png"), "Fig. 2, " + sc.name);
    } catch (const std::exception& x) {
      std::fprintf(stderr, "walk-launch: fig2.png not written: %s\n", x.what());
    }
    sim::writeCsv(e, run.path("ticks.csv"));
    std::ofstream(run.path("robot_summary.json")) << e.toJson() << "\n";
    ev.plan_check_survived = ev.survived;
    ev.plan_check_reason = ev.reason;
    ev.verdict_by = "robot evaluation (robot_summary.json)";
    ev.survived = e.survived;
    ev.reason = e.reason;
  }
  std::ofstream(run.path("summary.json")) << ev.toJson() << "\n";
  char title[160];
  std::snprintf(title, sizeof title, "%s (%s, %s plant, push %.0f%%)", sc.name.c_str(), lipm::to_string(sc.mpc.scheme),
                sc.plant.type.c_str(), 100 * sc.push.push.fraction);
  try {
    launcher::plotEvaluation(ev, run.path("run.png"), title, sc.mpc.inset);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walk-launch: figure not written: %s\n", e.what());
  }
  std::printf("%s\n", ev.toJson().c_str());
  std::fprintf(stderr, "walk-launch: %s%s%s; results in %s\n", ev.survived ? "SURVIVED" : "DID NOT SURVIVE",
               ev.survived ? "" : ": ", ev.reason.c_str(), run.out.c_str());
  return ev.survived ? 0 : 4;
}

bool otherMpcAlive(const std::vector<launcher::Child>& children, const launcher::Child& dead) {
  for (const auto& o : children)
    if (&o != &dead && !o.exited && o.spec.role == launcher::Role::Mpc) return true;
  return false;
}

/// One attempt: start every process, supervise them to the end of the run (the table of
/// launcher::onDeath), stop everything. Returns the exit code; `early` when the run failed before
/// the plant reached 3 s of walk time.
int runOnce(RunContext& run, dds::Participant& participant, dds::Reader<msg::ServiceStatus>& status, bool& early) {
  const auto& topo = run.topo;
  std::vector<launcher::Child> children;
  std::ofstream pids(run.path("pids.txt"));
  try {
    for (const auto& s : topo.processes) {
      children.push_back(launcher::startChild(s, run.path("logs/" + s.name + ".log")));
      pids << s.name << ' ' << children.back().pid << std::endl;
      std::fprintf(stderr, "walk-launch: started %-16s pid %d\n", s.name.c_str(), children.back().pid);
      if (s.role == launcher::Role::Recorder) std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (run.secure) awaitAuthenticated(participant, s.name, children.back().pid);
    }
  } catch (...) {
    launcher::stopChildren(children, 3.0);
    throw;
  }
  std::fprintf(stderr, "walk-launch: scenario %s on domain %d, output %s\n", run.sc.name.c_str(), run.opt.domain,
               run.out.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  int rc = 0;
  std::string failure;
  double last_progress = -1, plant_time = -1.0;
  const std::string& plant_name = topo.plant().name;
  std::vector<std::string> tolerated;  // deaths the table allowed (failed over, degraded)
  run.recordings = {run.opt.mcap};
  int recorder_restarts = 0;
  for (;;) {
    msg::ServiceStatus st;
    bool broken = false;  // a service reported a secure channel that never delivers
    while (status.take(st)) {
      if (st.state() == "failed" && failure.empty()) failure = st.who() + " failed: " + st.last_error();
      if (st.state() == "failed" && st.last_error().rfind("secure matching incomplete", 0) == 0) broken = true;
      if (st.who() == plant_name && st.state() == "running") {
        plant_time = std::max(plant_time, st.time());
        if (st.time() >= last_progress + 1.0) {
          last_progress = st.time();
          std::fprintf(stderr, "walk-launch: t = %5.1f / %.1f s\n", st.time(), run.sc.duration);
        }
      }
    }
    if (broken) {
      rc = 3;
      break;
    }
    const int i = launcher::reapOne(children);
    if (i >= 0) {
      auto& c = children[static_cast<std::size_t>(i)];
      const double lived = c.livedSeconds();
      const auto action =
          launcher::onDeath(c.spec.role, c.clean(), otherMpcAlive(children, c), topo.robot, rc != 0, lived);
      if (action == launcher::OnDeath::Finish) break;
      if (action == launcher::OnDeath::Restart) {
        // What the dead recorder wrote reads back up to its last flush; the new one records from
        // its own start (--live), without asking the writers for their kept history, which they
        // would have to resend while they publish at 1 kHz (README, "Known problems").
        const std::string next = run.path("run-" + std::to_string(++recorder_restarts) + ".mcap");
        launcher::ProcessSpec spec = c.spec;
        // Over UDP alone: the dead recorder's shared-memory port is still held when the new one
        // takes the same participant id, and a restart over it discovered nothing at all now and
        // then (2 of 8 runs of LipmSystem.RecorderKilledMidRun...; over UDP none).
        spec.argv = {spec.argv.front(), "--domain", std::to_string(run.opt.domain), "--out", next, "--live", "--verbose"};
        const auto& extra = run.opt.recorder_args;
        if (std::find(extra.begin(), extra.end(), "--udp-only") == extra.end()) spec.argv.push_back("--udp-only");
        spec.argv.insert(spec.argv.end(), extra.begin(), extra.end());
        if (run.opt.realtime && topo.rt_priority > 0)
          spec.argv.insert(spec.argv.end(), {"--rt-priority", std::to_string(topo.rt_priority - 10)});
        std::fprintf(stderr, "walk-launch: RECORDER RESTART: %s (pid %d) died (%s); recording to %s\n",
                     c.spec.name.c_str(), c.pid, c.describe().c_str(), next.c_str());
        c = launcher::startChild(spec, run.path("logs/" + spec.name + ".log"));
        pids << spec.name << ' ' << c.pid << std::endl;
        run.recordings.push_back(next);
        continue;
      }
      if (action == launcher::OnDeath::Degrade) {
        if (c.spec.role == launcher::Role::Mpc) {
          std::fprintf(stderr, "walk-launch: DEGRADED: %s (pid %d) died (%s) and there is no standby; the whole-body "
                       "controller brings the robot to rest\n", c.spec.name.c_str(), c.pid, c.describe().c_str());
          run.mpc_lost = true;
        } else if (c.spec.role == launcher::Role::Bridge) {
          std::fprintf(stderr, "walk-launch: DEGRADED: %s (pid %d) died (%s); the walk goes on without live Foxglove "
                       "(see logs/%s.log)\n", c.spec.name.c_str(), c.pid, c.describe().c_str(), c.spec.name.c_str());
        } else {
          // Their last samples are TRANSIENT_LOCAL and already delivered: the plan (and a pending
          // push) stay in force; the walk goes on without replanning.
          std::fprintf(stderr, "walk-launch: DEGRADED: %s (pid %d) died (%s); its last plan stays in force\n",
                       c.spec.name.c_str(), c.pid, c.describe().c_str());
        }
        tolerated.push_back(c.spec.name);
        continue;
      }
      if (action == launcher::OnDeath::FailOver) {
        const double at = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "walk-launch: FAILOVER: %s (pid %d) died (%s) at %.2f s wall; the other MPC goes on\n",
                     c.spec.name.c_str(), c.pid, c.describe().c_str(), at);
        tolerated.push_back(c.spec.name);
        continue;
      }
      failure = c.spec.name + " (pid " + std::to_string(c.pid) + ") died: " + c.describe();
      if (c.spec.role == launcher::Role::Recorder)
        failure += ", " + std::to_string(lived).substr(0, 4) + " s after its start: not restarted";
      rc = 3;
      break;
    }
    if (service::stopRequested()) {
      failure = "interrupted";
      rc = 130;
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > run.timeout) {
      failure = "timed out after " + std::to_string(run.timeout) + " s";
      rc = 3;
      break;
    }
    status.waitFor(std::chrono::milliseconds(20));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Let the recorder take the last samples, stop the services, the recorder last.
  if (rc == 0) std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::vector<launcher::Child> services, recorder;
  for (auto& c : children) (c.spec.role == launcher::Role::Recorder ? recorder : services).push_back(c);
  launcher::stopChildren(services, 5.0);
  launcher::stopChildren(recorder, 5.0);
  launcher::cleanSharedMemory();
  for (const auto* group : {&services, &recorder})
    for (const auto& c : *group) {
      const bool was_tolerated = std::find(tolerated.begin(), tolerated.end(), c.spec.name) != tolerated.end();
      const bool ok = c.clean() || was_tolerated ||
                      (rc != 0 && c.exited && WIFSIGNALED(c.status) && WTERMSIG(c.status) == SIGTERM);
      std::fprintf(stderr, "walk-launch: %-16s pid %-7d %s", c.spec.name.c_str(), c.pid, c.describe().c_str());
      if (c.cpu_s >= 0) std::fprintf(stderr, ", %.2f CPU s", c.cpu_s);
      std::fprintf(stderr, "\n");
      if (!ok && rc == 0) {
        rc = 3;
        failure = c.spec.name + " (pid " + std::to_string(c.pid) + ") ended badly: " + c.describe();
      }
    }
  early = plant_time < 3.0;
  if (rc != 0) {
    std::fprintf(stderr, "walk-launch: FAILED: %s (logs in %s/logs)\n", failure.c_str(), run.out.c_str());
    return rc;
  }
  std::fprintf(stderr, "walk-launch: run finished in %.2f s wall\n", wall);
  return 0;
}

/// With DDS Security, Fast DDS 2.9.1 can leave a pair of endpoints unmatched for good (the
/// services then fail at start-up with "secure matching incomplete" or their startup timeout):
/// such a run is started again from scratch, up to 3 attempts, the failed attempt's logs kept in
/// attempt-N/. Without security: one attempt.
int runAttempts(RunContext& run) {
  // The launcher's own view of the run: statuses, for progress and failures; destroyed before the
  // last shared-memory cleanup, so that its own segments go too.
  dds::ParticipantOptions dds_options = dds::optionsFromEnvironment();
  dds_options.domain_id = run.opt.domain;
  if (!run.opt.security_dir.empty()) dds_options.security_dir = run.opt.security_dir;
  dds::Participant participant("walk-launch", dds_options);
  dds::Reader<msg::ServiceStatus> status(participant, dds::topics::kStatus, 1024);
  const int attempts = run.secure ? 3 : 1;
  int rc = 0;
  for (int n = 1; n <= attempts; ++n) {
    bool early = false;
    rc = runOnce(run, participant, status, early);
    if (rc != 3 || !early || n == attempts || service::stopRequested()) break;
    const fs::path keep = fs::path(run.out) / ("attempt-" + std::to_string(n));
    std::error_code ec;
    fs::remove_all(keep, ec);
    fs::create_directories(keep, ec);
    fs::rename(fs::path(run.out) / "logs", keep / "logs", ec);
    fs::create_directories(fs::path(run.out) / "logs", ec);
    for (const auto& r : run.recordings) fs::remove(r, ec);
    std::fprintf(stderr, "walk-launch: RESTART: secure start-up did not complete (attempt %d of %d, logs kept in %s); "
                 "starting again\n", n, attempts, keep.c_str());
  }
  return rc;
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
  std::vector<std::string> evaluate_only, wbc_args, plant_args, mpc_args, estimator_args, recorder_args;
  int spin_us = -1;
  int rt_priority = -1;
  double owned_deadline_ms = -1;
  double timeout = 0;
  app.add_option("scenario", scenario_file, "scenario YAML")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "output folder (default out/<scenario>-<time>)");
  app.add_option("--domain", domain,
                 "DDS domain id (default: one in 100..232 that no other run on this machine holds, held until the "
                 "run ends: /tmp/walk-dds-domains)")->check(CLI::Range(0, 232));
  app.add_option("--bin", bin, "folder of the walk-* executables")->check(CLI::ExistingDirectory);
  app.add_flag("--realtime", realtime, "pace the plant by the wall clock (default: lockstep)");
  app.add_option("--spin-us", spin_us,
                 "how long every process polls for its next sample before it sleeps, in microseconds (env "
                 "WALK_DDS_SPIN_US of the children; default 500 on the robot in --realtime, where a tick is a chain "
                 "of processes answering each other within 1 ms and polling takes the wake-up latency off each hop; "
                 "0 in lockstep and on the reduced plant, where polling processes only take the CPU from the working "
                 "ones: the robot's lockstep walk runs 10% faster without)")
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
  app.add_option("--recorder-arg", recorder_args,
                 "an extra argument for walk-recorder, repeatable, kept when it is restarted (e.g. "
                 "--recorder-arg=--profile=ros2: the recording in rosbag2's profile)");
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
               "start nothing: print the scenario's run: first as shell words (plant=EXE push=0|1 duration=S ticks=N "
               "require=LIST expect=LIST: the plant's --require and the recorder's --expect), then one line per "
               "process (process NAME ROLE ARGV...) and per variable of the children's environment (env NAME=VALUE)");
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
  std::string foxglove, foxglove_address = "127.0.0.1";
  auto* foxglove_opt =
      app.add_option("--foxglove", foxglove,
                     "also run walk-foxglove-bridge: every topic of the run, live, to Foxglove over its WebSocket "
                     "protocol (Open connection -> Foxglove WebSocket -> ws://localhost:PORT); PORT defaults to 8765, 0 "
                     "takes any free port (logged in logs/walk-foxglove-bridge.log). Give it after the scenario")
          ->expected(0, 1)
          ->type_name("[PORT]");
  std::vector<std::string> bridge_args;
  app.add_option("--foxglove-arg", bridge_args,
                 "an extra argument for walk-foxglove-bridge, repeatable (e.g. --foxglove-arg=--client-queue-mb=0.5)")
      ->allow_extra_args(false);
  app.add_option("--foxglove-address", foxglove_address,
                 "with --foxglove: the address the bridge listens on (default 127.0.0.1: this machine only)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  return service::runMain("walk-launch", [&]() -> int {
    const scenario::Scenario sc = scenario::loadScenarioFile(scenario_file);
    // Default: a domain no other run on this machine holds, held until this launcher exits (two
    // walks on one domain read each other's samples). An explicit --domain is the caller's.
    if (domain < 0) domain = dds::reserveDomain(static_cast<unsigned>(getpid()));
    if (out.empty()) out = "out/" + sc.name + "-" + timestamp();
    if (timeout <= 0) timeout = 60.0 + 20.0 * sc.duration;
    launcher::LaunchOptions lo;
    lo.bin = bin;
    lo.scenario_path = fs::absolute(scenario_file).string();
    lo.mcap = (fs::path(out) / "run.mcap").string();
    lo.domain = domain;
    lo.realtime = realtime;
    lo.record = !no_record;
    lo.standby = standby;
    lo.viz = viz;
    lo.rt_priority = rt_priority;
    lo.spin_us = spin_us;
    lo.owned_deadline_ms = owned_deadline_ms;
    lo.mpc_die_at = mpc_die_at;
    lo.ros2 = ros2;
    if (secure) {
      if (security_dir.empty()) {
        security_dir = dds::optionsFromEnvironment().security_dir;
        if (security_dir.empty()) security_dir = (fs::path(bin) / ".." / "security").string();
      }
      lo.security_dir = fs::weakly_canonical(fs::absolute(security_dir)).string();
    } else if (!security_dir.empty()) {
      throw std::invalid_argument("--security-dir needs --secure");
    }
    if (foxglove_opt->count() > 0) {
      lo.foxglove_port = foxglovePort(foxglove);
      lo.foxglove_address = foxglove_address;
      lo.bridge_args = bridge_args;
    }
    lo.plant_args = plant_args;
    lo.wbc_args = wbc_args;
    lo.mpc_args = mpc_args;
    lo.estimator_args = estimator_args;
    lo.recorder_args = recorder_args;
    const launcher::Topology topo = launcher::makeTopology(sc, lo);
    if (describe) {
      std::printf("%s", launcher::describe(sc, topo).c_str());
      return 0;
    }
    if (realtime && topo.rt_priority > 0 && evaluate_only.empty()) {
      // walk-launch reads every service's status: starved beside CPU hogs, it held the chain up
      // too (topology.cc). Its children inherit this until they set their own priority.
      service::RealtimeOptions self;
      self.priority = std::max(1, topo.rt_priority - launcher::kBelowChain);
      self.lock_memory = false;
      service::applyAndReportRealtime("walk-launch", self);
      std::ifstream throttle("/proc/sys/kernel/sched_rt_runtime_us");
      long runtime_us = -1;
      if (throttle >> runtime_us && runtime_us >= 0)
        std::fprintf(stderr,
                     "walk-launch: warning: Linux's real-time throttling is on (kernel.sched_rt_runtime_us = %ld): "
                     "when the SCHED_FIFO processes of a core use that much of a second, all of them stop for the "
                     "rest of it (50 ms stalls, late commands); real-time deployments switch it off (sysctl "
                     "kernel.sched_rt_runtime_us=-1)\n",
                     runtime_us);
    }
    if (evaluate_only.empty()) requireFoxglovePortFree(lo);
    fs::create_directories(fs::path(out) / "logs");
    RunContext run{sc, topo, lo, out, timeout, standby && mpc_die_at >= 0 ? mpc_die_at : -1.0, false, false, {}};
    if (!evaluate_only.empty()) return evaluateRun(run, evaluate_only, false);
    for (const auto& p : topo.processes)
      if (!fs::exists(p.argv.front()))
        throw std::runtime_error("executable " + p.argv.front() + " not found (build first, or --bin)");
    if (ros2) dds::setNaming(dds::Naming::kRos2);  // the launcher's own participant; children: topo.env
    if (secure) {
      // The launcher's participant (runAttempts) and, through topo.env, the children use it.
      std::vector<std::string> names{"walk-launch"};
      for (const auto& p : topo.processes) names.push_back(p.name);
      prepareSecurity(lo.security_dir, bin, names, (fs::path(out) / "logs" / "make-security.log").string());
      run.secure = true;
    } else if (const std::string env = dds::optionsFromEnvironment().security_dir; !env.empty()) {
      std::fprintf(stderr, "walk-launch: WALK_SECURITY_DIR=%s is set: every process runs with DDS Security\n",
                   env.c_str());
    }
    // Interrupted, the launcher stops the services and then the recorder, each group SIGTERM then
    // SIGKILL after 5 s, and cleans shared memory: up to ~11 s before it can exit 130.
    service::installStopHandlers(20.0, 130);
    const int rc = runAttempts(run);
    launcher::cleanSharedMemory(domain);
    if (rc != 0) return rc;
    if (no_record) return 0;
    return evaluateRun(run, run.recordings, run.mpc_lost);
  });
}
