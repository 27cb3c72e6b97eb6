#pragma once
// What every service process shares: stop signals, the standard command line, plan conversions
// between the LIPM core and the topic types, and conversions of the CoM state.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "lipm/plant_period.hpp"
#include "lipm/support.hpp"
#include "scenario/scenario.hpp"
#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "service/realtime.hpp"
#include "walk_types.h"

namespace CLI {
class App;
}

namespace walk::service {

/// Installs SIGINT/SIGTERM handlers that set the stop flag (setup-only). Once a stop is requested
/// the process has `exit_watchdog_s` seconds to shut down, then exits with `watchdog_exit_code`
/// (Fast DDS 2.9 can hang tearing down entities whose peers were SIGKILLed). A process that
/// stops others first (walk-launch: SIGTERM, SIGKILL 5 s later) needs more than the default.
void installStopHandlers(double exit_watchdog_s = 3.0, int watchdog_exit_code = 0);
/// True once SIGINT or SIGTERM arrived. Loop-safe.
bool stopRequested();
/// Sets the stop flag from code (tests, fatal errors).
void requestStop();

/// Options every service takes.
struct CommonOptions {
  int domain = -1;           ///< -1: WALK_DOMAIN_ID or 0
  std::string scenario;      ///< scenario YAML ("" = the canonical walk, qp scheme)
  bool verbose = false;
  double startup_timeout = 30.0;  ///< [s] waiting for peers before failing
  RealtimeOptions realtime;       ///< --rt-priority, --cpu (real-time scheduling, off by default)
};
/// Adds --domain, --scenario, --verbose, --startup-timeout, --rt-priority, --cpu to `app`.
void addCommonOptions(CLI::App& app, CommonOptions& o);
/// Applies o.realtime (applyRealtime) and prints what it got, or its warnings, on stderr prefixed
/// with `who`. Call before the DDS participant exists. Setup only.
void applyRealtimeOptions(const std::string& who, const CommonOptions& o);
/// Loads the scenario named in the options (or the default). Throws scenario::ScenarioError.
scenario::Scenario loadScenario(const CommonOptions& o);

/// Runs `body` and maps its outcome to an exit code: 0 on a clean return, 1 on an exception
/// (message on stderr prefixed with `who`), 2 on a configuration error (std::invalid_argument).
int runMain(const std::string& who, const std::function<int()>& body);

/// The plant's period (walk::kPlantPeriod, 1 kHz) under the name the services use.
constexpr double kPlantDt = kPlantPeriod;
/// Plant ticks per MPC control period.
int ticksPerControl(double control_period);

/// SupportSchedule <-> FootstepPlan. toSchedule throws std::invalid_argument with the reason if
/// the plan is invalid (phases out of order, inverted bounds, NaN).
msg::FootstepPlan toPlanMsg(const lipm::SupportSchedule& s, const lipm::WalkParams& w, std::uint32_t plan_id,
                            std::uint64_t tick);
lipm::SupportSchedule toSchedule(const msg::FootstepPlan& p);
/// One footstep, message <-> LIPM core (no validation; toSchedule validates). Loop-safe.
msg::Footstep toFootstepMsg(const lipm::Footstep& f);
lipm::Footstep toLipmFootstep(const msg::Footstep& f);

/// Validation of incoming samples: "" when valid, otherwise the reason naming the field.
std::string checkComState(const msg::ComState& s);
std::string checkComPlan(const msg::ComPlan& p);
std::string checkPerturbation(const msg::Perturbation& p);
std::string checkWalkCommand(const msg::WalkCommand& c);

/// WalkCommand <-> WalkParams.
lipm::WalkParams toWalkParams(const msg::WalkCommand& c, const lipm::WalkParams& base);
msg::WalkCommand toWalkCommand(const lipm::WalkParams& w, std::uint32_t id);

msg::Vec3 vec3(double x, double y, double z);

/// Ends the process with `code` if it is still alive `seconds` from now (a detached thread):
/// called once a run's results are out, it bounds a hang while tearing down DDS entities whose
/// peers died (seen with Fast DDS 2.9 after a reader was SIGKILLed).
void armExitWatchdog(double seconds, int code);

/// With DDS Security on, makes sure `writer` reaches every remote reader of its topic that
/// discovery has announced: a reader's side may report the match before the writer's side does
/// (each side finishes its own token exchange), and Fast DDS 2.9.1 occasionally never finishes
/// one. Waits up to `timeout`, then throws std::runtime_error "secure matching incomplete: ..."
/// naming the topic and the counts (walk-launch --secure restarts a run that fails so before the
/// walk got going). Without security it does not wait (an unsecured late match is repaired by
/// the reliable protocol) and returns whether every discovered reader is matched now. `who` is
/// the service, for messages.
bool requireMatchedReaders(const std::string& who, const dds::detail::WriterBase& writer,
                           std::chrono::milliseconds timeout);

/// Lockstep flow control of one writer: every `every` samples, wait until every reader has
/// acknowledged everything written, so no reader (the recorder) falls further behind than the
/// writers' history. A reader that died (SIGKILL) stays matched until discovery drops it (its
/// lease, 20 s) and never acknowledges: after one wait timed out (0.5 s) the next ones wait 20 ms
/// only, until one succeeds again; the first few timeouts are logged. Off: no waits (real time).
class FlowControl {
 public:
  FlowControl(std::string who, std::uint64_t every) : who_(std::move(who)), every_(every) {}
  void setEnabled(bool on) { enabled_ = on; }
  /// After the `published`-th sample was written on `writer`. Loop-safe (waits only every
  /// `every` samples; logs only on a timeout).
  void afterWrite(const dds::detail::WriterBase& writer, std::uint64_t published);

 private:
  std::string who_;
  std::uint64_t every_;
  bool enabled_ = true;
  bool timed_out_ = false;  ///< the last wait timed out
  int timeouts_ = 0;        ///< 0.5 s waits that timed out
};

/// Before tick 0 of a plant: waits until every service of `require` said ready (or running) on
/// `status`, then requireMatchedReaders(5 s) for each writer of `writers`. Throws
/// std::runtime_error if a peer reports failed, a stop is requested, or `require` is not ready
/// within `timeout_s`, naming the missing services.
void waitForPeers(const std::string& who, dds::Reader<msg::ServiceStatus>& status,
                  const std::vector<std::string>& require, double timeout_s,
                  const std::vector<const dds::detail::WriterBase*>& writers);

/// "a,b,,c" -> {"a", "b", "c"}: the non-empty items of a comma-separated list.
std::vector<std::string> splitList(const std::string& list);

/// Folder of the running executable (to find the other walk-* programs beside it).
std::string executableDir();

}  // namespace walk::service
