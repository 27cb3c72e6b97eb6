// Lockstep round trip over walk_dds between two processes: the "plant" publishes PlantState of
// tick k and waits for the JointCommand of tick k from the "controller" (another process).
// walk_dds_pingpong [--ticks N] [--joints J] [--domain D]; prints median, p99, max [us].
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/writer.hpp"
#include "tests/support/test_domain.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;
namespace dds = walk::dds;

int controller(int domain, int ticks) {
  dds::Participant p("pingpong-controller", domain);
  dds::Reader<walk::msg::PlantState> in(p, dds::topics::kPlantState, 64);
  dds::Writer<walk::msg::JointCommand> out(p, dds::topics::kJointCommand);
  walk::msg::PlantState s;
  walk::msg::JointCommand c;
  for (int i = 0; i < ticks; ++i) {
    if (!in.waitForSample(s, 10s)) return 1;
    c.tick(s.tick());
    c.time(s.time());
    c.q_ref(s.q());
    c.qd_ref(s.qd());
    c.tau_ff(s.q());
    out.write(c);
  }
  out.waitForAcknowledgments(2s);
  return 0;
}

double pct(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  int ticks = 3000;
  int joints = 30;
  int domain = walk::testing::uniqueTestDomainId();
  bool is_controller = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--ticks" && i + 1 < argc) ticks = std::stoi(argv[++i]);
    else if (a == "--joints" && i + 1 < argc) joints = std::stoi(argv[++i]);
    else if (a == "--domain" && i + 1 < argc) domain = std::stoi(argv[++i]);
    else if (a == "--controller") is_controller = true;
    else {
      std::fprintf(stderr, "usage: %s [--ticks N] [--joints J] [--domain D]\n", argv[0]);
      return 2;
    }
  }
  const int warmup = 200;
  if (is_controller) return controller(domain, ticks + warmup);

  dds::Participant p("pingpong-plant", domain);
  dds::Writer<walk::msg::PlantState> out(p, dds::topics::kPlantState);
  dds::Reader<walk::msg::JointCommand> in(p, dds::topics::kJointCommand, 64);

  const std::string dom = std::to_string(domain);
  const std::string tk = std::to_string(ticks);
  char exe[4096] = {0};
  if (readlink("/proc/self/exe", exe, sizeof(exe) - 1) < 0) return 1;
  std::vector<char*> args = {exe, const_cast<char*>("--controller"), const_cast<char*>("--domain"),
                             const_cast<char*>(dom.c_str()), const_cast<char*>("--ticks"),
                             const_cast<char*>(tk.c_str()), nullptr};
  pid_t child = 0;
  if (posix_spawn(&child, exe, nullptr, nullptr, args.data(), environ) != 0) return 1;

  int rc = 0;
  if (!out.waitForMatched(1, 10s) || !in.waitForWriters(1, 10s)) {
    std::fprintf(stderr, "pingpong: controller did not match\n");
    rc = 1;
  }
  std::vector<double> rtt;
  walk::msg::PlantState s;
  for (int j = 0; j < joints; ++j) {
    s.joint_names().push_back("joint_" + std::to_string(j));
    s.q().push_back(0.01 * j);
    s.qd().push_back(0.0);
  }
  walk::msg::JointCommand c;
  for (int k = 0; rc == 0 && k < ticks + warmup; ++k) {
    s.tick(static_cast<std::uint64_t>(k));
    const auto t0 = std::chrono::steady_clock::now();
    out.write(s);
    bool got = false;
    while (in.waitForSample(c, 2s)) {
      if (c.tick() == static_cast<std::uint64_t>(k)) {
        got = true;
        break;
      }
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (!got) {
      std::fprintf(stderr, "pingpong: no answer for tick %d\n", k);
      rc = 1;
      break;
    }
    if (k >= warmup) rtt.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  int status = 0;
  if (rc != 0) kill(child, SIGTERM);
  waitpid(child, &status, 0);
  if (rc == 0) {
    std::printf("lockstep round trip plant/state -> wbc/joint_command, %d joints, %zu ticks, 2 processes:\n"
                "  median %.1f us  p99 %.1f us  max %.1f us\n",
                joints, rtt.size(), pct(rtt, 0.5), pct(rtt, 0.99), *std::max_element(rtt.begin(), rtt.end()));
  }
  return rc;
}
