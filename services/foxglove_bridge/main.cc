// walk-foxglove-bridge: the topics of a running system, live, to Foxglove (WebSocket protocol
// foxglove.websocket.v1). See bridge.hpp.
//
//   walk-foxglove-bridge --domain D [--port 8765] [--address 127.0.0.1]
//
// Exit codes: 0 stopped by SIGINT/SIGTERM; 2 bad arguments; 1 the port or the DDS participant
// could not be had (the message names it).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <sys/resource.h>

#include "common/dds/participant.hpp"
#include "common/service/process.hpp"
#include "services/foxglove_bridge/bridge.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "walk-foxglove-bridge: serves every topic of a running walk (discovered at run time) to Foxglove over its "
      "WebSocket protocol (foxglove.websocket.v1): one channel per topic, CDR messages with their OMG IDL schema. In "
      "Foxglove: Open connection -> Foxglove WebSocket -> ws://localhost:8765"};
  walk::foxglove_bridge::BridgeConfig cfg;
  cfg.domain = -1;
  app.add_option("--domain", cfg.domain, "DDS domain id (default: env WALK_DOMAIN_ID, else 0)")->check(CLI::Range(-1, 232));
  app.add_option("--port", cfg.server.port, "TCP port to listen on (0: any free port, printed at start)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--address", cfg.server.address,
                 "address to listen on: loopback by default, so only this machine can connect; 0.0.0.0 opens it to "
                 "every network the machine is on")
      ->capture_default_str();
  app.add_option("--topics", cfg.topics, "bridge only these topics (comma separated; default: every topic)")
      ->delimiter(',');
  double queue_mb = static_cast<double>(cfg.server.client_queue_bytes) / (1 << 20);
  app.add_option("--client-queue-mb", queue_mb,
                 "MiB queued for one client beyond which its messages are dropped until it reads again (a slow client "
                 "loses messages; nothing waits for it)")
      ->check(CLI::Range(0.01, 1024.0))
      ->capture_default_str();
  int pump_us = static_cast<int>(cfg.server.pump_period.count());
  app.add_option("--pump-us", pump_us, "how often the server takes the received samples and sends them [us]")
      ->check(CLI::Range(100, 100000))
      ->capture_default_str();
  int nice = 19;
  app.add_option("--nice", nice,
                 "CPU priority (nice value) of the bridge and its threads: 19, the lowest, lets the control loop's "
                 "processes have the cores first")
      ->check(CLI::Range(0, 19))
      ->capture_default_str();
  bool shm = false;
  app.add_flag("--shm", shm,
               "receive over shared memory too (default: UDP on loopback only, as env WALK_DDS_NO_SHM=1 would make it: "
               "a writer hands a sample to a shared-memory reader under a lock that reader also takes, so a bridge "
               "descheduled by the load would hold up the loop's writers; over UDP the kernel queues it)");
  app.add_flag("--verbose", cfg.verbose, "print the channels and, every 2 s, the clients and their counts");
  CLI11_PARSE(app, argc, argv);
  cfg.server.client_queue_bytes = static_cast<std::size_t>(queue_mb * (1 << 20));
  cfg.server.pump_period = std::chrono::microseconds(pump_us);
  cfg.no_shm = !shm;
  // Before any thread exists, so the DDS threads and the server's inherit it.
  if (setpriority(PRIO_PROCESS, 0, nice) != 0) std::perror("walk-foxglove-bridge: setpriority");
  return walk::service::runMain("walk-foxglove-bridge", [&] {
    walk::service::installStopHandlers();
    if (cfg.domain < 0) cfg.domain = walk::dds::domainIdFromEnv();
    walk::foxglove_bridge::Bridge bridge(cfg);
    std::cerr << "walk-foxglove-bridge: listening on ws://" << cfg.server.address << ":" << bridge.port()
              << " (domain " << cfg.domain << ")" << std::endl;
    bridge.start();
    while (!walk::service::stopRequested()) bridge.step();
    bridge.finish();
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    const double cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    std::fprintf(stderr, "walk-foxglove-bridge: %.2f CPU s (all threads)\n", cpu);
    return 0;
  });
}
