#include "common/dds/domain_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

namespace walk::dds {
namespace {

const char* const kLockDir = "/tmp/walk-dds-domains";

std::mutex& lockMutex() {
  static std::mutex m;
  return m;
}

// The domains this process holds (their lock files stay open until exit).
std::set<int>& held() {
  static std::set<int> s;
  return s;
}

bool tryHold(int domain) {
  if (held().count(domain) != 0) return true;
  ::mkdir(kLockDir, 0777);
  ::chmod(kLockDir, 01777);  // every user's runs share the directory
  const std::string path = std::string(kLockDir) + "/" + std::to_string(domain) + ".lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) return false;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return false;
  }
  held().insert(domain);  // fd deliberately left open: the lock lasts until the process exits
  return true;
}

}  // namespace

bool holdDomain(int domain) {
  if (domain < 0 || domain > kLastRunDomain)
    throw std::invalid_argument("DDS domain " + std::to_string(domain) + " out of range [0, 232]");
  const std::lock_guard<std::mutex> lock(lockMutex());
  return tryHold(domain);
}

int reserveDomain(unsigned seed) {
  const std::lock_guard<std::mutex> lock(lockMutex());
  constexpr int kCount = kLastRunDomain - kFirstRunDomain + 1;
  const int start = static_cast<int>(seed % static_cast<unsigned>(kCount));
  for (int i = 0; i < kCount; ++i) {
    const int d = kFirstRunDomain + (start + i) % kCount;
    if (held().count(d) == 0 && tryHold(d)) return d;
  }
  throw std::runtime_error(std::string("every DDS domain in [100, 232] is held by a run on this machine (") + kLockDir +
                           ")");
}

}  // namespace walk::dds
