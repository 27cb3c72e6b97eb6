#pragma once
// The process side of every walk-* program: stop signals, the standard command line, the exit
// code of main, the exit watchdog, where the other programs are.

#include <functional>
#include <string>
#include <vector>

#include "common/scenario/scenario.hpp"
#include "common/service/realtime.hpp"

namespace CLI {
class App;
}

namespace walk::service {

/// Installs SIGINT/SIGTERM handlers that set the stop flag (setup-only). Once a stop is requested
/// the process has `exit_watchdog_s` seconds to shut down, then exits with `watchdog_exit_code`
/// (Fast DDS 2.9 can hang tearing down entities whose peers were SIGKILLed). A process that
/// stops others first (walk-launch: SIGTERM, SIGKILL 5 s later) needs more than the default.
void installStopHandlers(double exit_watchdog_s = 3.0, int watchdog_exit_code = 0);
/// True once SIGINT or SIGTERM arrived. Loop-safe.
bool stopRequested();
/// Sets the stop flag from code (tests, fatal errors).
void requestStop();
/// Clears the stop flag: for a test that runs several service loops in one process.
void clearStopRequest();

/// Options every service takes.
struct CommonOptions {
  int domain = -1;           ///< -1: WALK_DOMAIN_ID or 0
  std::string scenario;      ///< scenario YAML ("" = the canonical walk, qp scheme)
  bool verbose = false;
  double startup_timeout = 30.0;  ///< [s] waiting for peers before failing
  RealtimeOptions realtime;       ///< --rt-priority, --cpu (real-time scheduling, off by default)
};
/// Adds --domain, --scenario, --verbose, --startup-timeout, --rt-priority, --cpu, --ros2 to `app`.
void addCommonOptions(CLI::App& app, CommonOptions& o);
/// Applies o.realtime (applyRealtime) and prints what it got, or its warnings, on stderr prefixed
/// with `who`. Call before the DDS participant exists. Setup only.
void applyRealtimeOptions(const std::string& who, const CommonOptions& o);
/// Loads the scenario named in the options (or the default). Throws scenario::ScenarioError.
scenario::Scenario loadScenario(const CommonOptions& o);

/// Runs `body` and maps its outcome to an exit code: 0 on a clean return, 1 on an exception
/// (message on stderr prefixed with `who`), 2 on a configuration error (std::invalid_argument).
int runMain(const std::string& who, const std::function<int()>& body);

/// Plant ticks (walk::kPlantPeriod, 1 kHz) per MPC control period; throws std::invalid_argument
/// unless the period is a whole number of ticks.
int ticksPerControl(double control_period);

/// Ends the process with `code` if it is still alive `seconds` from now (a detached thread):
/// called once a run's results are out, it bounds a hang while tearing down DDS entities whose
/// peers died (seen with Fast DDS 2.9 after a reader was SIGKILLed).
void armExitWatchdog(double seconds, int code);

/// "a,b,,c" -> {"a", "b", "c"}: the non-empty items of a comma-separated list.
std::vector<std::string> splitList(const std::string& list);

/// Folder of the running executable (to find the other walk-* programs beside it).
std::string executableDir();

}  // namespace walk::service
