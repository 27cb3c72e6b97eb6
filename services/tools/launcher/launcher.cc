#include "services/tools/launcher/launcher.hpp"

#include <cctype>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <set>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace walk::launcher {

double Child::livedSeconds() const {
  return std::chrono::duration<double>((exited ? died : std::chrono::steady_clock::now()) - started).count();
}

std::string Child::describe() const {
  if (!exited) return "running";
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  return "unknown status";
}

bool Child::clean() const { return exited && WIFEXITED(status) && WEXITSTATUS(status) == 0; }

const char* toString(Role r) {
  switch (r) {
    case Role::Recorder: return "recorder";
    case Role::Planner: return "planner";
    case Role::Estimator: return "estimator";
    case Role::Mpc: return "mpc";
    case Role::Injector: return "injector";
    case Role::Controller: return "controller";
    case Role::Viz: return "viz";
    case Role::Bridge: return "bridge";
    case Role::Plant: return "plant";
    case Role::Tool: return "tool";
  }
  return "?";
}

Child startChild(const ProcessSpec& spec, const std::string& log_path) {
  Child c;
  c.spec = spec;
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open log file " + log_path + ": " + std::strerror(errno));
  std::vector<char*> argv;
  for (const auto& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The child's environment, built here: between fork and exec only async-signal-safe calls.
  std::vector<std::string> env_strings;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string kv(*e);
    if (spec.env.count(kv.substr(0, kv.find('='))) == 0) env_strings.push_back(kv);
  }
  for (const auto& [k, v] : spec.env)
    if (!v.empty()) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    ::close(fd);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    execve(argv[0], argv.data(), envp.data());
    dprintf(STDERR_FILENO, "cannot start %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  ::close(fd);
  c.pid = pid;
  c.started = std::chrono::steady_clock::now();
  return c;
}

namespace {
double cpuSeconds(const rusage& ru) {
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}
}  // namespace

int reapOne(std::vector<Child>& children) {
  for (std::size_t i = 0; i < children.size(); ++i) {
    auto& c = children[i];
    if (c.exited || c.pid <= 0) continue;
    int st = 0;
    rusage ru{};
    const pid_t r = wait4(c.pid, &st, WNOHANG, &ru);
    if (r == c.pid) {
      c.exited = true;
      c.status = st;
      c.cpu_s = cpuSeconds(ru);
      c.died = std::chrono::steady_clock::now();
      return static_cast<int>(i);
    }
  }
  return -1;
}

void stopChildren(std::vector<Child>& children, double grace_s) {
  for (auto& c : children)
    if (!c.exited && c.pid > 0) kill(c.pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  for (;;) {
    while (reapOne(children) >= 0) {
    }
    bool any = false;
    for (const auto& c : children) any = any || (!c.exited && c.pid > 0);
    if (!any) return;
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& c : children)
    if (!c.exited && c.pid > 0) kill(c.pid, SIGKILL);
  for (auto& c : children) {
    if (c.exited || c.pid <= 0) continue;
    int st = 0;
    rusage ru{};
    if (wait4(c.pid, &st, 0, &ru) == c.pid) {
      c.exited = true;
      c.status = st;
      c.cpu_s = cpuSeconds(ru);
      c.died = std::chrono::steady_clock::now();
    }
  }
}

namespace {

// fastrtps_port<P>, fastrtps_port<P>_el or sem.fastrtps_port<P>_mutex with P one of the domain's
// ports (RTPS: port base 7400, domain gain 250).
bool isPortSegmentOf(const std::string& name, int domain) {
  for (const char* prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
    const std::string pre(prefix);
    if (name.rfind(pre, 0) != 0) continue;
    std::size_t end = pre.size();
    while (end < name.size() && std::isdigit(static_cast<unsigned char>(name[end]))) ++end;
    if (end == pre.size() || end - pre.size() > 6) return false;
    const long port = std::stol(name.substr(pre.size(), end - pre.size()));
    const long first = 7400 + 250L * domain;
    return port >= first && port < first + 250;
  }
  return false;
}

}  // namespace

void cleanSharedMemory(int domain) {
  // Fast DDS's own tool removes the transport segments whose owner processes are gone.
  if (std::system("command -v fastdds >/dev/null 2>&1 && fastdds shm clean >/dev/null 2>&1") != 0) {
    // Nothing to clean or the tool is missing: both are fine.
  }
  // Segments of killed processes that it leaves (port segments without their lock files, their
  // semaphores, data-sharing segments): remove those no live process maps or holds open, and only when older
  // than 10 s (one being created is not mapped yet).
  namespace fs = std::filesystem;
  std::set<std::string> mapped;
  std::error_code ec;
  for (const auto& p : fs::directory_iterator("/proc", ec)) {
    std::error_code fd_ec;
    for (const auto& fd : fs::directory_iterator(p.path() / "fd", fd_ec)) {
      std::error_code l_ec;
      const auto target = fs::read_symlink(fd.path(), l_ec).string();
      if (!l_ec && target.rfind("/dev/shm/", 0) == 0) mapped.insert(fs::path(target).filename().string());
    }
    std::ifstream maps(p.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find("/dev/shm/");
      if (at != std::string::npos) mapped.insert(fs::path(line.substr(at)).filename().string());
    }
  }
  const auto now = fs::file_time_type::clock::now();
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) {
    const std::string name = e.path().filename().string();
    const bool ours = name.rfind("fast_datasharing_", 0) == 0 || name.rfind("fastrtps_", 0) == 0 ||
                      name.rfind("sem.fastrtps_", 0) == 0;
    if (!ours || mapped.count(name)) continue;
    if (domain >= 0 && isPortSegmentOf(name, domain)) {
      fs::remove(e.path(), ec);
      continue;
    }
    const auto age = now - fs::last_write_time(e.path(), ec);
    if (!ec && age > std::chrono::seconds(10)) fs::remove(e.path(), ec);
  }
}

bool tcpPortFree(const std::string& address, int port, std::string& why) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, address.c_str(), &sa.sin_addr) != 1) {
    why = "'" + address + "' is not an IPv4 address";
    return false;
  }
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    why = std::strerror(errno);
    return false;
  }
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);  // as the bridge does
  const bool ok = ::bind(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) == 0 && ::listen(fd, 1) == 0;
  if (!ok) why = std::strerror(errno);
  ::close(fd);
  return ok;
}

}  // namespace walk::launcher
