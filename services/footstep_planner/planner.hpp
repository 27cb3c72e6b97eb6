#pragma once
// walk-planner: turns walk commands into footstep plans (footsteps, support phases, CoP bounds).
//
// Topics
//   reads   walk/command           WalkCommand   on change
//           estimator/com_state    ComState      for the current time
//   writes  planner/footstep_plan  FootstepPlan  TRANSIENT_LOCAL: late joiners get the latest
//           system/status          ServiceStatus
//
// At start it publishes the scenario's walk (plan 1). A walk command replans: the new walk
// starts at the command's start time, or 0.5 s from now rounded up to 0.1 s if that has passed,
// from the feet where the current plan leaves them at that time, which must be a double support.
// A stop command keeps the current plan up to the end of the current step, then stands.
// Infeasible commands (feet crossing, times going backwards, steps beyond reach) are refused
// with a reason on system/status; the current plan stays. walk/command passes a ControlGate
// (common/service/control_gate.hpp): a command is taken 50 ms after it arrived if none follows,
// and a flood (more than 10 in a second) is refused and counted, degraded on system/status.

#include <array>
#include <cstddef>
#include <string>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/writer.hpp"
#include "common/lipm/support.hpp"
#include "common/service/control_gate.hpp"
#include "common/scenario/scenario.hpp"

namespace walk::planner {

/// Builds the plan for a command at time `now` given the current schedule. Throws
/// std::invalid_argument with the reason if the command is infeasible.
lipm::SupportSchedule planFor(const msg::WalkCommand& cmd, const lipm::WalkParams& base,
                              const lipm::SupportSchedule* current, double now);

/// `s` without what ended before `cut`: the phases that ended by then (the phase in force at `cut`
/// comes first; before it the schedule's bounds are the first phase's, as phaseAt clamps) and the
/// footsteps that landed by then, except each foot's last (where that foot stands). Keeps a long
/// session's plans from growing with every leg (README, "Soak").
lipm::SupportSchedule trimPast(const lipm::SupportSchedule& s, double cut);

class Planner {
 public:
  Planner(dds::Participant& participant, const scenario::Scenario& sc);
  /// Publishes the scenario's plan (setup).
  void publishInitial();
  /// Handles pending commands; waits up to `timeout`. Loop-safe.
  void step(std::chrono::milliseconds timeout);
  dds::StatusPublisher& status() { return status_; }
  std::uint32_t planId() const { return plan_id_; }
  /// The walk/command gate's counts; `refused` includes what the reader's queue dropped.
  service::ControlGateCounts commandCounts() const;

 private:
  void publish(const lipm::SupportSchedule& s, const lipm::WalkParams& w);
  void apply(const msg::WalkCommand& cmd);
  void reportFlood();
  scenario::Scenario sc_;
  dds::Reader<msg::WalkCommand> cmd_reader_;
  dds::Reader<msg::ComState> com_reader_;
  dds::Writer<msg::FootstepPlan> plan_writer_;
  dds::StatusPublisher status_;
  service::ControlGate<msg::WalkCommand> gate_;
  std::uint64_t refused_reported_ = 0;
  std::array<std::uint32_t, 16> applied_ids_{};  // the ids of the last commands acted on
  std::size_t next_applied_ = 0;
  lipm::SupportSchedule current_;
  bool have_current_ = false;
  std::uint32_t plan_id_ = 0;
  double now_ = 0;
  std::uint64_t tick_ = 0;
};

}  // namespace walk::planner
