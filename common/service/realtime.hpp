#pragma once
// Real-time scheduling of a service process: SCHED_FIFO priority, locked memory, CPU affinity.
// Used by the 1 kHz chain (plants, whole-body controller, estimator, MPC) in --realtime runs, so
// that other programs on a loaded machine (SCHED_OTHER) cannot delay a tick.

#include <string>

namespace walk::service {

/// What a process asks for. priority 0 leaves the scheduling as it is.
struct RealtimeOptions {
  int priority = 0;  ///< SCHED_FIFO priority 1..99 (0: SCHED_OTHER, unchanged)
  int cpu = -1;      ///< pin every thread to this CPU (-1: no pinning)
  bool lock_memory = true;  ///< with priority > 0: mlockall(MCL_CURRENT | MCL_FUTURE)
};

/// What applyRealtime obtained: each part either took effect or has a warning.
struct RealtimeResult {
  bool fifo = false;    ///< SCHED_FIFO set
  bool locked = false;  ///< memory locked
  bool pinned = false;  ///< affinity set
  std::string warnings;  ///< one line per part that was asked for and refused, empty if none
};

/// Applies `o` to the calling process. Call it in main() before any thread is started (before
/// the DDS participant): threads created later inherit the policy and the affinity. A part the
/// system refuses (no permission, no such CPU) is not an error: the process goes on with the
/// scheduling it has and the result says why (callers print it as a warning). Setup only.
/// Throws std::invalid_argument on a priority outside 0..99 or a cpu below -1.
RealtimeResult applyRealtime(const RealtimeOptions& o);

/// "SCHED_FIFO 80, memory locked, CPU 1" or "normal scheduling": for logs.
std::string describe(const RealtimeOptions& o, const RealtimeResult& r);

/// applyRealtime(o), then its warnings and what it obtained on stderr, each line "who: ...".
void applyAndReportRealtime(const std::string& who, const RealtimeOptions& o);

}  // namespace walk::service
