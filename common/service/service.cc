#include "service/service.hpp"

#include "dds/naming.hpp"

#include "dds/status_publisher.hpp"

#include <CLI/CLI.hpp>
#include <csignal>
#include <cmath>
#include <iostream>
#include <sstream>
#include <chrono>
#include <cstdio>
#include <set>
#include <thread>
#include <unistd.h>

namespace walk::service {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop.store(true); }
bool fin(double v) { return std::isfinite(v); }
bool fin(const msg::Vec3& v) { return fin(v.x()) && fin(v.y()) && fin(v.z()); }
}  // namespace

void installStopHandlers(double exit_watchdog_s, int watchdog_exit_code) {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  // Once a stop is requested the process has exit_watchdog_s to shut down: tearing down DDS
  // entities whose peers were SIGKILLed can hang in Fast DDS 2.9, and a stop must not.
  std::thread([exit_watchdog_s, watchdog_exit_code] {
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::this_thread::sleep_for(std::chrono::duration<double>(exit_watchdog_s));
    std::fprintf(stderr, "exit watchdog: shutdown after the stop request took longer than %.0f s, exiting\n",
                 exit_watchdog_s);
    std::fflush(stderr);
    _exit(watchdog_exit_code);
  }).detach();
}
bool stopRequested() { return g_stop.load(std::memory_order_relaxed); }
void requestStop() { g_stop.store(true); }

void addCommonOptions(CLI::App& app, CommonOptions& o) {
  app.add_option("--domain", o.domain, "DDS domain id (default: env WALK_DOMAIN_ID, else 0)")
      ->check(CLI::Range(-1, 232));
  app.add_option("--scenario", o.scenario, "scenario YAML (default: the canonical walk, qp scheme)");
  app.add_flag("--verbose,-v", o.verbose, "print progress to stderr");
  app.add_option("--startup-timeout", o.startup_timeout, "seconds to wait for peers before failing")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--rt-priority", o.realtime.priority,
                 "SCHED_FIFO priority 1..99 with locked memory (default 0: normal scheduling; walk-launch --realtime "
                 "sets it for the 1 kHz chain)")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", o.realtime.cpu, "pin the process to this CPU (default -1: no pinning)")
      ->check(CLI::Range(-1, 1023));
  app.add_flag_callback(
      "--ros2", [] { dds::setNaming(dds::Naming::kRos2); },
      "ROS 2 names on the wire: topics rt/walk/..., types walk_msgs::msg::dds_::..._, shared ownership (no hot "
      "standby); also WALK_DDS_NAMING=ros2");
}

void applyRealtimeOptions(const std::string& who, const CommonOptions& o) {
  if (o.realtime.priority == 0 && o.realtime.cpu < 0) return;
  const RealtimeResult r = applyRealtime(o.realtime);
  std::istringstream lines(r.warnings);
  for (std::string line; std::getline(lines, line);) std::cerr << who << ": warning: " << line << std::endl;
  std::cerr << who << ": " << describe(o.realtime, r) << std::endl;
}

scenario::Scenario loadScenario(const CommonOptions& o) {
  if (o.scenario.empty()) return scenario::Scenario{};
  return scenario::loadScenarioFile(o.scenario);
}

int runMain(const std::string& who, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    std::cerr << who << ": configuration error: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << who << ": error: " << e.what() << std::endl;
    return 1;
  }
}

int ticksPerControl(double control_period) {
  const double r = control_period / kPlantDt;
  const long n = std::lround(r);
  if (n < 1 || std::fabs(r - static_cast<double>(n)) > 1e-6)
    throw std::invalid_argument("control period " + std::to_string(control_period) +
                                " s must be a whole number of plant ticks (1 ms)");
  return static_cast<int>(n);
}

void armExitWatchdog(double seconds, int code) {
  std::thread([seconds, code] {
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    std::fprintf(stderr, "exit watchdog: shutdown took longer than %.1f s, exiting\n", seconds);
    std::fflush(stderr);
    _exit(code);
  }).detach();
}

std::string executableDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = 0;
  std::string p(buf);
  const auto slash = p.rfind('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

msg::Vec3 vec3(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

msg::FootstepPlan toPlanMsg(const lipm::SupportSchedule& s, const lipm::WalkParams& w, std::uint32_t plan_id,
                            std::uint64_t tick) {
  msg::FootstepPlan p;
  p.tick(tick);
  p.plan_id(plan_id);
  p.foot_length(w.foot_length);
  p.foot_width(w.foot_width);
  // A plan built by makeWalk starts with the feet side by side at x = 0.
  p.initial_left(vec3(0.0, 0.5 * w.step_width, 0));
  p.initial_right(vec3(0.0, -0.5 * w.step_width, 0));
  for (const auto& f : s.footsteps()) p.footsteps().push_back(toFootstepMsg(f));
  for (const auto& ph : s.phases()) {
    msg::SupportPhase m;
    m.t_start(ph.t_start);
    m.t_end(ph.t_end);
    m.stance(static_cast<int32_t>(ph.stance));
    m.x_min(ph.bounds.x_min);
    m.x_max(ph.bounds.x_max);
    m.y_min(ph.bounds.y_min);
    m.y_max(ph.bounds.y_max);
    p.phases().push_back(m);
  }
  return p;
}

msg::Footstep toFootstepMsg(const lipm::Footstep& f) {
  msg::Footstep m;
  m.side(f.side == lipm::Stance::Left ? msg::SIDE_LEFT : msg::SIDE_RIGHT);
  m.position(vec3(f.x, f.y, 0));
  m.yaw(f.yaw);
  m.liftoff_time(f.liftoff_time);
  m.touchdown_time(f.touchdown_time);
  return m;
}

lipm::Footstep toLipmFootstep(const msg::Footstep& f) {
  return lipm::Footstep{f.side() == msg::SIDE_LEFT ? lipm::Stance::Left : lipm::Stance::Right,
                        f.position().x(), f.position().y(), f.yaw(), f.liftoff_time(), f.touchdown_time()};
}

lipm::SupportSchedule toSchedule(const msg::FootstepPlan& p) {
  std::vector<lipm::SupportPhase> phases;
  for (const auto& m : p.phases()) {
    if (m.stance() < 0 || m.stance() > 2)
      throw std::invalid_argument("footstep plan " + std::to_string(p.plan_id()) + ": stance " +
                                  std::to_string(m.stance()) + " must be 0 (left), 1 (right) or 2 (double)");
    phases.push_back(lipm::SupportPhase{m.t_start(), m.t_end(), static_cast<lipm::Stance>(m.stance()),
                                        lipm::Box{m.x_min(), m.x_max(), m.y_min(), m.y_max()}});
  }
  std::vector<lipm::Footstep> steps;
  for (const auto& f : p.footsteps()) {
    if (!fin(f.position()) || !fin(f.liftoff_time()) || !fin(f.touchdown_time()) ||
        f.touchdown_time() <= f.liftoff_time())
      throw std::invalid_argument("footstep plan " + std::to_string(p.plan_id()) +
                                  ": a footstep has non-finite values or touches down before lifting off");
    steps.push_back(toLipmFootstep(f));
  }
  const std::string err = lipm::SupportSchedule::check(phases);
  if (!err.empty()) throw std::invalid_argument("footstep plan " + std::to_string(p.plan_id()) + ": " + err);
  return lipm::SupportSchedule(std::move(phases), std::move(steps));
}

std::string checkComState(const msg::ComState& s) {
  if (!fin(s.time()) || s.time() < 0) return "com_state.time = " + std::to_string(s.time()) + " must be finite and >= 0";
  if (!fin(s.com_position())) return "com_state.com_position is not finite";
  if (!fin(s.com_velocity())) return "com_state.com_velocity is not finite";
  if (!fin(s.com_acceleration())) return "com_state.com_acceleration is not finite";
  if (std::fabs(s.com_position().x()) > 1e3 || std::fabs(s.com_position().y()) > 1e3)
    return "com_state.com_position is out of range (|x|, |y| <= 1000 m)";
  if (std::fabs(s.com_velocity().x()) > 100 || std::fabs(s.com_velocity().y()) > 100)
    return "com_state.com_velocity is out of range (|v| <= 100 m/s)";
  if (std::fabs(s.com_acceleration().x()) > 1e3 || std::fabs(s.com_acceleration().y()) > 1e3)
    return "com_state.com_acceleration is out of range (|a| <= 1000 m/s^2)";
  return "";
}

std::string checkComPlan(const msg::ComPlan& p) {
  if (!fin(p.jerk())) return "com_plan.jerk is not finite";
  if (!fin(p.next_com_position()) || !fin(p.next_com_velocity()) || !fin(p.next_com_acceleration()))
    return "com_plan.next_com state is not finite";
  if (std::fabs(p.jerk().x()) > 1e5 || std::fabs(p.jerk().y()) > 1e5)
    return "com_plan.jerk is out of range (|j| <= 1e5 m/s^3)";
  return "";
}

std::string checkPerturbation(const msg::Perturbation& p) {
  std::ostringstream os;
  if (!fin(p.time())) os << "perturbation.time is not finite";
  else if (p.model() != "impulse" && p.model() != "impactor") os << "perturbation.model = '" << p.model() << "': expected impulse or impactor";
  else if (!fin(p.mass()) || p.mass() < 0 || p.mass() > 500) os << "perturbation.mass = " << p.mass() << " kg out of range [0, 500]";
  else if (!fin(p.impulse()) || p.impulse() < 0 || p.impulse() > 5000) os << "perturbation.impulse = " << p.impulse() << " N s out of range [0, 5000]";
  else if (!fin(p.duration()) || p.duration() < 1e-4 || p.duration() > 1.0) os << "perturbation.duration = " << p.duration() << " s out of range [1e-4, 1]";
  else if (!fin(p.direction())) os << "perturbation.direction is not finite";
  else {
    const double n = std::sqrt(p.direction().x() * p.direction().x() + p.direction().y() * p.direction().y() +
                               p.direction().z() * p.direction().z());
    if (std::fabs(n - 1.0) > 1e-3) os << "perturbation.direction must be a unit vector, its norm is " << n;
  }
  return os.str();
}

std::string checkWalkCommand(const msg::WalkCommand& c) {
  try {
    toWalkParams(c, lipm::WalkParams{}).validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

lipm::WalkParams toWalkParams(const msg::WalkCommand& c, const lipm::WalkParams& base) {
  lipm::WalkParams w = base;
  w.steps = c.steps();
  w.step_length = c.step_length();
  w.step_width = c.step_width();
  w.single_support = c.single_support();
  w.double_support = c.double_support();
  w.start_time = c.start_time();
  w.end_time = c.end_time();
  w.first_stance = c.first_side() == msg::SIDE_LEFT ? lipm::Stance::Left : lipm::Stance::Right;
  return w;
}

msg::WalkCommand toWalkCommand(const lipm::WalkParams& w, std::uint32_t id) {
  msg::WalkCommand c;
  c.id(id);
  c.start(true);
  c.steps(w.steps);
  c.step_length(w.step_length);
  c.step_width(w.step_width);
  c.single_support(w.single_support);
  c.double_support(w.double_support);
  c.start_time(w.start_time);
  c.end_time(w.end_time);
  c.first_side(w.first_stance == lipm::Stance::Left ? msg::SIDE_LEFT : msg::SIDE_RIGHT);
  return c;
}

void FlowControl::afterWrite(const dds::detail::WriterBase& writer, std::uint64_t published) {
  if (!enabled_ || published % every_ != 0) return;
  const bool acked = writer.waitForAcknowledgments(std::chrono::milliseconds(timed_out_ ? 20 : 500));
  if (!acked && !timed_out_ && ++timeouts_ <= 3)
    std::fprintf(stderr,
                 "%s: flow control: not every reader of %s acknowledged within 0.5 s (one that died?); waiting "
                 "20 ms only until they do\n",
                 who_.c_str(), writer.topicName().c_str());
  timed_out_ = !acked;
}

void waitForPeers(const std::string& who, dds::Reader<msg::ServiceStatus>& status,
                  const std::vector<std::string>& require, double timeout_s,
                  const std::vector<const dds::detail::WriterBase*>& writers) {
  using namespace std::chrono;
  std::set<std::string> missing(require.begin(), require.end());
  const auto deadline = steady_clock::now() + duration<double>(timeout_s);
  while (!missing.empty()) {
    msg::ServiceStatus s;
    while (status.take(s)) {
      if (s.state() == dds::status::kReady || s.state() == dds::status::kRunning) missing.erase(s.who());
      if (s.state() == dds::status::kFailed)
        throw std::runtime_error("peer " + s.who() + " failed before the start: " + s.last_error());
    }
    if (missing.empty()) break;
    if (stopRequested()) throw std::runtime_error("stopped while waiting for peers");
    if (steady_clock::now() > deadline) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      std::ostringstream os;
      os << "peers not ready after " << timeout_s << " s: " << list;
      throw std::runtime_error(os.str());
    }
    status.waitFor(milliseconds(50));
  }
  for (const auto* w : writers) {
    if (w->secure()) {
      requireMatchedReaders(who, *w, milliseconds(5000));
    } else if (!w->waitForDiscoveredReaders(milliseconds(5000))) {
      std::cerr << who << ": warning: '" << w->topicName() << "' matched " << w->matched() << " of "
                << w->discoveredRemoteReaders() << " discovered readers after 5 s; starting anyway" << std::endl;
    }
  }
}

bool requireMatchedReaders(const std::string& who, const dds::detail::WriterBase& writer,
                           std::chrono::milliseconds timeout) {
  (void)who;
  if (!writer.secure()) return writer.matched() >= writer.discoveredRemoteReaders();
  if (writer.waitForDiscoveredReaders(timeout)) return true;
  std::ostringstream os;
  os << "secure matching incomplete: '" << writer.topicName() << "' matched " << writer.matched() << " of "
     << writer.discoveredRemoteReaders() << " discovered readers after " << timeout.count() << " ms";
  throw std::runtime_error(os.str());
}

std::vector<std::string> splitList(const std::string& list) {
  std::vector<std::string> out;
  std::string item;
  for (char c : list + ",") {
    if (c == ',') {
      if (!item.empty()) out.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  return out;
}

}  // namespace walk::service
