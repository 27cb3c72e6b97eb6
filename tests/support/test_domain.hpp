#pragma once
// DDS domain ids for tests that run in parallel on one machine.

namespace walk::testing {

/// A domain id in [100, 232] that no other process on the machine holds: each call takes an
/// exclusive flock on /tmp/walk-dds-domains/<id>.lock, released when the process exits (scripts:
/// tests/integration/lib/domain.sh, same locks). Throws std::runtime_error if all are taken.
int uniqueTestDomainId();

}  // namespace walk::testing
