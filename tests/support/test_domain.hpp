#pragma once
// DDS domain ids for tests that run in parallel on one machine.

namespace walk::testing {

/// A domain id in [100, 232] that no other process on the machine holds, a new one on each call
/// (dds::reserveDomain: the flock files walk-launch takes too; scripts:
/// tests/integration/lib/domain.sh, same locks). Throws std::runtime_error if all are taken.
int uniqueTestDomainId();

}  // namespace walk::testing
