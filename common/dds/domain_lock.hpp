#pragma once
// DDS domain ids held for the life of a process, so that runs started side by side on one machine
// (walk-sweep's parallel runs, a test beside a user's walk) never share a domain: two walks on one
// domain read each other's samples, and a lockstep controller then waits for a tick that never
// comes. A domain is held by an exclusive flock on /tmp/walk-dds-domains/<id>.lock, released by
// the kernel when the process exits, however it exits.

namespace walk::dds {

inline constexpr int kFirstRunDomain = 100;  ///< run domains are [kFirstRunDomain, kLastRunDomain]
inline constexpr int kLastRunDomain = 232;

/// Holds `domain` for this process: true if it was free (or already held by this process), false
/// if another process holds it. Throws std::invalid_argument outside [0, 232].
bool holdDomain(int domain);
/// The first free domain in [kFirstRunDomain, kLastRunDomain] from a start derived from `seed`
/// (e.g. the pid), held for this process. Throws std::runtime_error if every one is held.
int reserveDomain(unsigned seed);

}  // namespace walk::dds
