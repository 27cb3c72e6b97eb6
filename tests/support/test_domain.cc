#include "support/test_domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <mutex>
#include <stdexcept>
#include <string>

namespace walk::testing {

int uniqueTestDomainId() {
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  const std::string dir = "/tmp/walk-dds-domains";
  ::mkdir(dir.c_str(), 0777);
  ::chmod(dir.c_str(), 01777);
  constexpr int kFirst = 100;
  constexpr int kCount = 133;
  const int start = static_cast<int>(static_cast<unsigned>(getpid()) % kCount);
  for (int i = 0; i < kCount; ++i) {
    const int d = kFirst + (start + i) % kCount;
    const std::string path = dir + "/" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open: held until exit
    ::close(fd);
  }
  throw std::runtime_error("walk_test_support: every test domain id in [100, 232] is locked in /tmp/walk-dds-domains");
}

}  // namespace walk::testing
