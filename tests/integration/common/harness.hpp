#pragma once
// Multi-process test harness: runs deploy/ scripts and programs with a hard timeout, captures
// their output, and kills what it started (by pid) if the timeout passes.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace walk::testing {

struct RunResult {
  int exit_code = -1;   ///< -1 if killed by the timeout or a signal
  bool timed_out = false;
  std::string output;   ///< stdout and stderr, interleaved
};

/// A started process; `wait` reaps it (killing it after `timeout_s`).
struct Proc {
  pid_t pid = -1;
  std::string out_path;
  RunResult wait(double timeout_s) {
    RunResult r;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int st = 0;
    for (;;) {
      const pid_t w = waitpid(pid, &st, WNOHANG);
      if (w == pid) break;
      if (std::chrono::steady_clock::now() > deadline) {
        r.timed_out = true;
        kill(pid, SIGTERM);
        std::this_thread::sleep_for(std::chrono::seconds(3));
        kill(pid, SIGKILL);
        waitpid(pid, &st, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::ifstream f(out_path);
    std::stringstream ss;
    ss << f.rdbuf();
    r.output = ss.str();
    pid = -1;
    return r;
  }
  ~Proc() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

inline Proc start(const std::vector<std::string>& argv, const std::string& out_path) {
  Proc p;
  p.out_path = out_path;
  std::vector<char*> a;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  p.pid = fork();
  if (p.pid == 0) {
    FILE* f = std::fopen(out_path.c_str(), "w");
    if (f) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    execv(a[0], a.data());
    _exit(127);
  }
  return p;
}

inline RunResult run(const std::vector<std::string>& argv, double timeout_s, const std::string& out_path) {
  return start(argv, out_path).wait(timeout_s);
}

inline bool alive(pid_t pid) { return pid > 0 && kill(pid, 0) == 0; }

/// N busy-loop processes (a loaded machine), started here and stopped by pid when this object
/// goes out of scope.
class CpuHogs {
 public:
  explicit CpuHogs(int n) {
    for (int i = 0; i < n; ++i) {
      const pid_t pid = fork();
      if (pid == 0) {
        volatile std::uint64_t spin = 0;
        for (;;) spin = spin + 1;
      }
      if (pid > 0) pids_.push_back(pid);
    }
  }
  ~CpuHogs() {
    for (const pid_t p : pids_) kill(p, SIGKILL);
    for (const pid_t p : pids_) waitpid(p, nullptr, 0);
  }
  CpuHogs(const CpuHogs&) = delete;
  CpuHogs& operator=(const CpuHogs&) = delete;
  std::size_t size() const { return pids_.size(); }

 private:
  std::vector<pid_t> pids_;
};

inline std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// The integer just before `before_word` (after one space) in `text`, e.g. 42 in "published 42
/// plans" for "plans"; 0 if `before_word` is absent.
inline std::uint64_t numberAfter(const std::string& text, const std::string& before_word) {
  const auto pos = text.find(before_word);
  if (pos == std::string::npos || pos < 2) return 0;
  const auto b = text.rfind(' ', pos - 2);
  return std::stoull(text.substr(b + 1, pos - b - 2));
}

/// The pid walk-launch wrote for `name` in its pids.txt, waiting up to `timeout_s` for it; -1 if
/// none.
inline int waitForPid(const std::string& pids_file, const std::string& name, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream f(pids_file);
    std::string n;
    int pid;
    while (f >> n >> pid)
      if (n == name) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return -1;
}

}  // namespace walk::testing
