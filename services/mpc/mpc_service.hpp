#pragma once
// walk-mpc: one of the schemes (the paper's tracking, preview, qp; adaptive) every control period.
//
// Topics
//   reads   estimator/com_state    ComState      every tick; answers ticks k = 0 mod period
//           planner/footstep_plan  FootstepPlan  latest (replans when a new plan id arrives)
//   writes  mpc/com_plan           ComPlan       one per control period, tick = the state's tick;
//                                                adaptive: with the adapted footsteps and timing
//           system/status          ServiceStatus
//
// mpc/com_plan has EXCLUSIVE ownership: a hot standby (a second walk-mpc with a lower
// --strength) computes the same plans, and readers take the strongest live writer's. While the
// pipeline waits (no new CoM state for `repeat_after`), the MPC repeats its last plan, so that
// after a failover the standby's answer to the pending tick reaches the plant.
//
// A CoM state with NaN or out-of-range values is rejected: the plan for that tick repeats the
// last valid plan's jerk (status "invalid_input"), so the lockstep plant never waits forever, and
// system/status says degraded with the reason.

#include <memory>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/writer.hpp"
#include "common/lipm/mpc.hpp"
#include "common/scenario/scenario.hpp"
#include "common/service/matching.hpp"

namespace walk::mpc {

/// One MPC step's answer into the plan message: the jerk, the state one control period ahead,
/// the predicted horizon (CoM at `com_height` [m]) and, for the adaptive scheme, the adapted
/// footsteps (through `adapted`, a buffer) with `plan_id`. Tick, time, status and the solver's
/// numbers are the caller's. Loop-safe once `out` and `adapted` have held a plan of the same
/// horizon length and step count (no allocation).
void toComPlanMsg(const lipm::Mpc& mpc, const lipm::MpcResult& r, double com_height, std::uint32_t plan_id,
                  std::vector<lipm::Footstep>& adapted, msg::ComPlan& out);

class MpcService {
 public:
  /// Setup-only. Allocates the MPC workspace.
  MpcService(dds::Participant& participant, const scenario::Scenario& sc, const std::string& name = "walk-mpc",
             int strength = 100);
  /// Setup-only: waits for the CoM state writer, the plan's reader and a footstep plan.
  bool waitForPeers(std::chrono::milliseconds timeout);
  /// One tick. Loop-safe (the MPC step allocates nothing; a new footstep plan reallocates).
  bool step(std::chrono::milliseconds timeout);
  dds::StatusPublisher& status() { return status_; }
  std::uint64_t plansPublished() const { return published_; }
  std::uint64_t plansRepeated() const { return repeated_; }
  /// estimator/com_state samples that did not deserialize (a foreign or broken writer), refused.
  std::uint64_t malformedStates() const;
  /// Adaptive scheme with sensed touchdowns: the feet that landed before their planned time.
  int earlyTouchdowns() const { return mpc_.adaptive() ? mpc_.adaptive()->earlyTouchdowns() : 0; }

 private:
  void takePlans();
  scenario::Scenario sc_;
  int period_ticks_;
  lipm::Mpc mpc_;
  dds::Reader<msg::ComState> com_reader_;
  dds::Reader<msg::FootstepPlan> plan_reader_;
  dds::Writer<msg::ComPlan> plan_writer_;
  dds::StatusPublisher status_;
  bool have_schedule_ = false;
  std::uint32_t plan_id_ = 0;
  lipm::MpcResult result_;
  msg::ComPlan out_;
  std::vector<lipm::Footstep> adapted_;  ///< adaptive: the adapted walk of the last step
  msg::ComState last_state_;
  bool have_state_ = false;
  std::uint64_t published_ = 0;
  service::FlowControl flow_{"walk-mpc", 200};
  std::uint64_t repeated_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t malformed_reported_ = 0;
  bool have_out_ = false;
  bool sensed_touchdown_ = false;
 public:
  /// Fault injection for tests: the process kills itself (SIGKILL) on the first CoM state of an
  /// MPC tick at or after plant time `t` [s]; < 0 never.
  void setDieAt(double t) { die_at_ = t; }
  /// Adaptive scheme: the swing foot lands when the estimator sees both feet down
  /// (ComState.stance == 2 after half the single support), not only at the planned touchdown
  /// (lipm::AdaptiveMpc::senseContact). Meant for the robot, whose estimator reports the ankle
  /// sensors' contacts; the reduced plant's reports the nominal schedule.
  void setSensedTouchdown(bool on) { sensed_touchdown_ = on; }
  /// Fault injection (tests): the plan of the MPC tick at this plant time [s] goes out with a NaN
  /// jerk and first horizon state, as a broken writer would send it.
  void setCorruptAt(double t) { corrupt_at_ = t; }
  /// Lockstep (default): every 200 plans, wait up to 0.5 s until every reader has acknowledged.
  /// Off in real time, where a dead reader would hold the loop that long.
  void setFlowControl(bool on) { flow_.setEnabled(on); }

 private:
  double die_at_ = -1.0;
  double corrupt_at_ = -1.0;
};

}  // namespace walk::mpc
