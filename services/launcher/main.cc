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
#include <climits>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "walk-launch: runs a scenario's processes (recorder, planner, estimator, MPC, injector, plant) over\n"
      "DDS, waits for them to be ready, runs to the end, stops everything and evaluates the recording."};
  std::string scenario_file, out, bin = service::executableDir();
  int domain = -1;
  bool realtime = false, no_record = false, standby = false;
  double timeout = 0;
  app.add_option("scenario", scenario_file, "scenario YAML")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "output folder (default out/<scenario>-<time>)");
  app.add_option("--domain", domain, "DDS domain id (default: a fresh one from the pid)")->check(CLI::Range(0, 232));
  app.add_option("--bin", bin, "folder of the walk-* executables")->check(CLI::ExistingDirectory);
  app.add_flag("--realtime", realtime, "pace the plant by the wall clock (default: lockstep)");
  app.add_flag("--no-record", no_record, "do not start the recorder (no evaluation)");
  app.add_flag("--standby", standby, "also run a hot-standby MPC (walk-mpc-standby, lower ownership strength)");
  app.add_option("--timeout", timeout, "abort the run after this many wall seconds (default: 60 + 20 x duration)");
  CLI11_PARSE(app, argc, argv);

  return service::runMain("walk-launch", [&]() -> int {
    const scenario::Scenario sc = scenario::loadScenarioFile(scenario_file);
    if (domain < 0) domain = 100 + static_cast<int>(getpid() % 120);
    if (out.empty()) out = "out/" + sc.name + "-" + timestamp();
    fs::create_directories(fs::path(out) / "logs");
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
    std::vector<launcher::ProcessSpec> specs;
    std::string require = "walk-estimator,walk-mpc,walk-planner";
    if (!no_record) {
      // The recorder is ready once it has subscribed to every stream of the run, so the lockstep
      // plant, which waits for it, loses no tick.
      std::string expect = "plant/state,plant/ground_truth,estimator/com_state,mpc/com_plan,planner/footstep_plan";
      if (robot) expect += ",wbc/joint_command";
      if (sc.push.push.fraction > 0) expect += ",injector/perturbation";
      specs.push_back({"walk-recorder", {exe("walk-recorder"), "--domain", dom, "--out", mcap, "--expect", expect}, false});
      require += ",walk-recorder";
    }
    specs.push_back({"walk-planner", {exe("walk-planner"), "--domain", dom, "--scenario", scen}, false});
    specs.push_back({"walk-estimator", {exe("walk-estimator"), "--domain", dom, "--scenario", scen}, false});
    specs.push_back({"walk-mpc", {exe("walk-mpc"), "--domain", dom, "--scenario", scen, "--strength", "100"}, false});
    if (standby) {
      specs.push_back({"walk-mpc-standby",
                       {exe("walk-mpc"), "--domain", dom, "--scenario", scen, "--name", "walk-mpc-standby",
                        "--strength", "50"},
                       false});
      require += ",walk-mpc-standby";
    }
    if (sc.push.push.fraction > 0) {
      specs.push_back({"walk-injector", {exe("walk-injector"), "--domain", dom, "--scenario", scen}, false});
      require += ",walk-injector";
    }
    if (robot) {
      specs.push_back({"walk-wbc", {exe("walk-wbc"), "--domain", dom, "--scenario", scen}, false});
      require += ",walk-wbc";
    }
    launcher::ProcessSpec plant{robot ? "walk-plant" : "walk-lipm-plant",
                                {exe(robot ? "walk-plant" : "walk-lipm-plant"), "--domain", dom, "--scenario", scen,
                                 "--require", require},
                                true};
    if (realtime) plant.argv.push_back("--realtime");
    specs.push_back(plant);

    service::installStopHandlers();
    // The launcher's own view of the run: statuses, for progress and failures.
    dds::Participant participant("walk-launch", domain);
    dds::Reader<msg::ServiceStatus> status(participant, dds::topics::kStatus, 1024);

    std::vector<launcher::Child> children;
    std::ofstream pids(fs::path(out) / "pids.txt");
    try {
      for (const auto& s : specs) {
        children.push_back(launcher::startChild(s, (fs::path(out) / "logs" / (s.name + ".log")).string()));
        pids << s.name << ' ' << children.back().pid << std::endl;
        std::fprintf(stderr, "walk-launch: started %-16s pid %d\n", s.name.c_str(), children.back().pid);
        if (s.name == "walk-recorder") std::this_thread::sleep_for(std::chrono::milliseconds(200));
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
    std::vector<std::string> recordings{mcap};
    int recorder_restarts = 0;
    for (;;) {
      msg::ServiceStatus st;
      while (status.take(st)) {
        if (st.state() == "failed" && failure.empty()) failure = st.who() + " failed: " + st.last_error();
        if (st.who() == children[plant_index].spec.name && st.state() == "running" && st.time() >= last_progress + 1.0) {
          last_progress = st.time();
          std::fprintf(stderr, "walk-launch: t = %5.1f / %.1f s\n", st.time(), sc.duration);
        }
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
          // and go on.
          const std::string next = (fs::path(out) / ("run-" + std::to_string(++recorder_restarts) + ".mcap")).string();
          launcher::ProcessSpec spec = c.spec;
          spec.argv = {exe("walk-recorder"), "--domain", dom, "--out", next};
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
      status.waitFor(std::chrono::milliseconds(20));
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
    if (rc != 0) {
      std::fprintf(stderr, "walk-launch: FAILED: %s (logs in %s/logs)\n", failure.c_str(), out.c_str());
      return rc;
    }
    std::fprintf(stderr, "walk-launch: run finished in %.2f s wall\n", wall);
    if (no_record) return 0;
    const auto ev = launcher::evaluateRecordings(recordings, sc.mpc.inset, 0.05);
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
      auto c = launcher::startChild(
          {"walk-robot-eval",
           {exe("walk-robot-eval"), mcap, "--png", (fs::path(out) / "fig2.png").string(), "--csv",
            (fs::path(out) / "ticks.csv").string(), "--json", (fs::path(out) / "robot_summary.json").string(),
            "--title", std::string("Fig. 2, ") + sc.name},
           false},
          (fs::path(out) / "logs" / "walk-robot-eval.log").string());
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
  });
}
