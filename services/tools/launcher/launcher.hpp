#pragma once
// walk-launch: starts a scenario's processes, waits for them to be ready, runs to the end, stops
// everything, evaluates the recording. Every child gets PR_SET_PDEATHSIG, so none outlives the
// launcher even if it is killed; on SIGINT/SIGTERM the launcher stops its children (SIGTERM, then
// SIGKILL after a grace period) and removes stale Fast DDS shared-memory segments.

#include <map>
#include <chrono>
#include <string>
#include <sys/types.h>
#include <vector>

namespace walk::launcher {

/// What a process is to the run (the supervision policy is keyed on it, see topology.hpp).
enum class Role { Recorder, Planner, Estimator, Mpc, Injector, Controller, Viz, Bridge, Plant, Tool };
const char* toString(Role r);

struct ProcessSpec {
  std::string name;               ///< service name, e.g. walk-mpc
  std::vector<std::string> argv;  ///< argv[0] is the executable path
  Role role = Role::Tool;
  /// Set in the child before it starts ("" unsets); on top of the launcher's environment.
  std::map<std::string, std::string> env;
};

struct Child {
  ProcessSpec spec;
  pid_t pid = -1;
  bool exited = false;
  int status = 0;                 ///< waitpid status
  double cpu_s = -1.0;            ///< user + system CPU time of the process once reaped [s], else -1
  std::chrono::steady_clock::time_point started{};  ///< when startChild forked it
  std::chrono::steady_clock::time_point died{};     ///< when it was reaped
  double livedSeconds() const;    ///< from its start to now (to its death once reaped) [s]
  std::string describe() const;   ///< "exit code 0", "killed by signal 9 (Killed)"
  bool clean() const;             ///< exited with code 0
};

/// Starts `spec` with stdout and stderr appended to `log_path`. Throws std::runtime_error.
Child startChild(const ProcessSpec& spec, const std::string& log_path);

/// Sends SIGTERM to every running child, waits up to `grace_s`, then SIGKILLs what is left and
/// reaps everything.
void stopChildren(std::vector<Child>& children, double grace_s);

/// Reaps children that exited (non-blocking). Returns the index of one that exited, or -1.
int reapOne(std::vector<Child>& children);

/// Removes Fast DDS shared-memory segments whose owners are gone (`fastdds shm clean`), then every
/// Fast DDS file in /dev/shm that no live process maps or holds open and that is older than 10 s.
/// With `domain` >= 0 (a run's domain, once its processes are gone), that domain's port segments
/// (fastrtps_port<P>, P in [7400 + 250 domain, 7400 + 250 domain + 249], RTPS's port mapping)
/// that no live process maps or holds open go whatever their age.
void cleanSharedMemory(int domain = -1);

/// Whether a TCP server could listen on `address`:`port` now (binds a socket and closes it);
/// false with the reason in `why` (e.g. "Address already in use"). For a clear error before a run.
bool tcpPortFree(const std::string& address, int port, std::string& why);

}  // namespace walk::launcher
