#include "tests/support/test_domain.hpp"

#include <unistd.h>

#include "common/dds/domain_lock.hpp"

namespace walk::testing {

int uniqueTestDomainId() { return dds::reserveDomain(static_cast<unsigned>(getpid())); }

}  // namespace walk::testing
