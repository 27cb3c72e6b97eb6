#include "common/service/realtime.hpp"

#include <iostream>
#include <sstream>

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace walk::service {

RealtimeResult applyRealtime(const RealtimeOptions& o) {
  if (o.priority < 0 || o.priority > 99)
    throw std::invalid_argument("real-time priority must be 0 (off) or 1..99 (SCHED_FIFO), got " +
                                std::to_string(o.priority));
  if (o.cpu < -1) throw std::invalid_argument("cpu must be -1 (no pinning) or a CPU number, got " + std::to_string(o.cpu));
  RealtimeResult r;
  if (o.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (o.cpu < CPU_SETSIZE) CPU_SET(o.cpu, &set);
    if (o.cpu < CPU_SETSIZE && sched_setaffinity(0, sizeof(set), &set) == 0) {
      r.pinned = true;
    } else {
      r.warnings += "cannot pin to CPU " + std::to_string(o.cpu) + ": " + std::strerror(errno) + "\n";
    }
  }
  if (o.priority == 0) return r;
  if (o.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.locked = true;
    } else {
      r.warnings += std::string("cannot lock memory (mlockall): ") + std::strerror(errno) +
                    "; page faults may delay ticks\n";
    }
  }
  sched_param sp{};
  sp.sched_priority = o.priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
    r.fifo = true;
  } else {
    r.warnings += "cannot set SCHED_FIFO priority " + std::to_string(o.priority) + ": " + std::strerror(errno) +
                  " (needs root or CAP_SYS_NICE / an rtprio limit); running with normal scheduling, so other "
                  "programs on this machine can delay ticks\n";
  }
  return r;
}

std::string describe(const RealtimeOptions& o, const RealtimeResult& r) {
  std::string s = r.fifo ? "SCHED_FIFO " + std::to_string(o.priority) : std::string("normal scheduling");
  if (r.locked) s += ", memory locked";
  if (r.pinned) s += ", CPU " + std::to_string(o.cpu);
  return s;
}

void applyAndReportRealtime(const std::string& who, const RealtimeOptions& o) {
  const RealtimeResult r = applyRealtime(o);
  std::istringstream lines(r.warnings);
  for (std::string line; std::getline(lines, line);) std::cerr << who << ": warning: " << line << std::endl;
  std::cerr << who << ": " << describe(o, r) << std::endl;
}

}  // namespace walk::service
