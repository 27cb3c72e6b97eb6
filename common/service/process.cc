#include "common/service/process.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include "common/dds/naming.hpp"
#include "common/lipm/plant_period.hpp"

namespace walk::service {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop.store(true); }
}  // namespace

void installStopHandlers(double exit_watchdog_s, int watchdog_exit_code) {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  // Once a stop is requested the process has exit_watchdog_s to shut down: tearing down DDS
  // entities whose peers were SIGKILLed can hang in Fast DDS 2.9, and a stop must not.
  std::thread([exit_watchdog_s, watchdog_exit_code] {
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::this_thread::sleep_for(std::chrono::duration<double>(exit_watchdog_s));
    std::fprintf(stderr, "exit watchdog: shutdown after the stop request took longer than %.0f s, exiting\n",
                 exit_watchdog_s);
    std::fflush(stderr);
    _exit(watchdog_exit_code);
  }).detach();
}
bool stopRequested() { return g_stop.load(std::memory_order_relaxed); }
void requestStop() { g_stop.store(true); }
void clearStopRequest() { g_stop.store(false); }

void addCommonOptions(CLI::App& app, CommonOptions& o) {
  app.add_option("--domain", o.domain, "DDS domain id (default: env WALK_DOMAIN_ID, else 0)")
      ->check(CLI::Range(-1, 232));
  app.add_option("--scenario", o.scenario, "scenario YAML (default: the canonical walk, qp scheme)");
  app.add_flag("--verbose,-v", o.verbose, "print progress to stderr");
  app.add_option("--startup-timeout", o.startup_timeout, "seconds to wait for peers before failing")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--rt-priority", o.realtime.priority,
                 "SCHED_FIFO priority 1..99 with locked memory (default 0: normal scheduling; walk-launch --realtime "
                 "sets it for the 1 kHz chain)")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", o.realtime.cpu, "pin the process to this CPU (default -1: no pinning)")
      ->check(CLI::Range(-1, 1023));
  app.add_flag_callback(
      "--ros2", [] { dds::setNaming(dds::Naming::kRos2); },
      "ROS 2 names on the wire: topics rt/walk/..., types walk_msgs::msg::dds_::..._, shared ownership (no hot "
      "standby); also WALK_DDS_NAMING=ros2");
}

void applyRealtimeOptions(const std::string& who, const CommonOptions& o) {
  if (o.realtime.priority == 0 && o.realtime.cpu < 0) return;
  applyAndReportRealtime(who, o.realtime);
}


scenario::Scenario loadScenario(const CommonOptions& o) {
  if (o.scenario.empty()) return scenario::Scenario{};
  return scenario::loadScenarioFile(o.scenario);
}

int runMain(const std::string& who, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    std::cerr << who << ": configuration error: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << who << ": error: " << e.what() << std::endl;
    return 1;
  }
}

int ticksPerControl(double control_period) {
  const double r = control_period / kPlantPeriod;
  const long n = std::lround(r);
  if (n < 1 || std::fabs(r - static_cast<double>(n)) > 1e-6)
    throw std::invalid_argument("control period " + std::to_string(control_period) +
                                " s must be a whole number of plant ticks (1 ms)");
  return static_cast<int>(n);
}

void armExitWatchdog(double seconds, int code) {
  std::thread([seconds, code] {
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    std::fprintf(stderr, "exit watchdog: shutdown took longer than %.1f s, exiting\n", seconds);
    std::fflush(stderr);
    _exit(code);
  }).detach();
}

std::string executableDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = 0;
  std::string p(buf);
  const auto slash = p.rfind('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}
std::vector<std::string> splitList(const std::string& list) {
  std::vector<std::string> out;
  std::string item;
  for (char c : list + ",") {
    if (c == ',') {
      if (!item.empty()) out.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  return out;
}

}  // namespace walk::service
