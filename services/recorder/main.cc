// walk-recorder --domain D --out FILE.mcap [--duration s] [--topics a,b] [--profile omgidl|ros2] [--verbose]
#include <csignal>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "services/recorder/recorder.hpp"
#include "common/service/realtime.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Records every topic of a DDS domain (discovered at run time) to an MCAP file, raw CDR."};
  walk::recorder::RecorderConfig cfg;
  cfg.domain = -1;
  app.add_option("--domain", cfg.domain, "DDS domain id (default: env WALK_DOMAIN_ID, else 0)")
      ->check(CLI::Range(-1, 232));
  app.add_option("--out", cfg.out, "output MCAP file")->required();
  app.add_option("--duration", cfg.duration_s, "stop after this many seconds (default: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--topics", cfg.topics, "record only these topics (comma separated)")->delimiter(',');
  app.add_flag("--verbose", cfg.verbose, "print messages per topic to stderr every second");
  app.add_option("--expect", cfg.expect,
                 "announce ready on system/status only once these topics are subscribed (comma separated)")
      ->delimiter(',');
  bool udp_only = false;
  app.add_flag("--udp-only", udp_only, "no shared-memory transport: UDP on loopback only (env WALK_DDS_NO_SHM=1)");
  app.add_flag("--live", cfg.live,
               "record the state streams from now on, without the writers' kept history (for a recorder that "
               "joins a running system; walk-launch restarts a killed recorder so)");
  std::string profile = "omgidl";
  app.add_option("--profile", profile,
                 "omgidl (default): our names and OMG IDL schemas, every topic; ros2: rosbag2's profile (topics "
                 "/walk/..., ros2msg schemas walk_msgs/msg/..., offered_qos_profiles), readable by ros2 bag play; "
                 "only the walk_msgs types")
      ->check(CLI::IsMember({"omgidl", "ros2"}));
  walk::service::RealtimeOptions rt;
  app.add_option("--rt-priority", rt.priority,
                 "SCHED_FIFO priority 1..99 with locked memory, so that a loaded machine cannot starve the recording "
                 "(default 0: normal scheduling; walk-launch --realtime sets it below the 1 kHz chain's)")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", rt.cpu, "pin the process to this CPU (default -1: no pinning)")->check(CLI::Range(-1, 1023));
  CLI11_PARSE(app, argc, argv);
  cfg.no_shm = udp_only;
  cfg.profile = walk::recorder::parseProfile(profile);
  if (!std::isfinite(cfg.duration_s)) {
    std::cerr << "walk-recorder: --duration must be a finite number of seconds >= 0, got " << cfg.duration_s << "\n";
    return 2;
  }

  if (rt.priority > 0 || rt.cpu >= 0) {
    walk::service::applyAndReportRealtime("walk-recorder", rt);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    if (cfg.domain < 0) cfg.domain = walk::dds::domainIdFromEnv();
    walk::recorder::Recorder recorder(cfg);
    recorder.start();
    while (!g_stop && recorder.step()) {
    }
    recorder.finish();
    std::cerr << "walk-recorder: wrote " << recorder.totalMessages() << " messages on " << recorder.counts().size()
              << " topics to " << cfg.out;
    if (recorder.dropped() > 0) std::cerr << " (" << recorder.dropped() << " samples dropped: queue full)";
    std::cerr << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "walk-recorder: " << e.what() << std::endl;
    return 1;
  }
}
