#pragma once
// walk-wbc: the whole-body controller service. Tracks the MPC's CoM plan, the swing-foot
// trajectories of the footstep plan and an upright trunk with walk::robot::WholeBodyController
// (differential IK + inverse dynamics feed-forward) and sends servo references at 1 kHz.
//
// Topics
//   reads   plant/state            PlantState    every tick (the tick to answer)
//           mpc/com_plan           ComPlan       waits for tick k's plan on ticks k = 0 mod period
//           estimator/com_state    ComState      tick k's state, only with the stabilizer on
//           planner/footstep_plan  FootstepPlan  latest (a new plan id replaces the swing plan)
//   writes  wbc/joint_command      JointCommand  every tick, tick = the plant state's tick
//           system/status          ServiceStatus
//
// CoM reference between MPC ticks: a cart-table state integrated with the plan's constant jerk
// over the ticks since the plan (exact for the model); on each plan it restarts from a blend of
// itself and the plan's horizon[0] (the state the MPC started from), see reference_blend.
// The base pose never comes from ground truth: the IK integrates its own reference configuration,
// reset at tick 0 from the encoders with the soles on the ground around the origin. A plan with
// NaN or out-of-range values is rejected (status degraded) and the last valid plan goes on.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/status_publisher.hpp"
#include "dds/writer.hpp"
#include "lipm/lipm_model.hpp"
#include "robot/wbc.hpp"
#include "scenario/scenario.hpp"

namespace walk::wbc {

struct WbcServiceOptions {
  scenario::Scenario scenario;
  std::string robot_config;          ///< robot YAML ("" = the default robot)
  robot::WbcSettings settings;       ///< stabilizer off by default
  double plan_timeout = 10.0;        ///< [s] stabilizer: longest wait for the CoM state of a tick
  /// [s] wall time an MPC tick's plan may take; past it the controller falls back (below). The
  /// default suits lockstep on a loaded machine; walk-launch --realtime passes 0.05 (the QoS
  /// deadline of mpc/com_plan).
  double plan_deadline = 1.0;
  /// [rad/s] natural frequency of the critically damped CoM motion that brings the robot to rest
  /// over the middle of its feet in the fallback.
  double rest_omega = 2.0;
  /// How the CoM reference restarts on each MPC tick: r <- r + blend (horizon[0] - r), then r is
  /// integrated with the plan's jerk until the next plan. 1: from the plan's own start state
  /// (for the online schemes, the measured state); 0: the controller's own cart-table state
  /// driven by the plans' jerks (the reduced plant's view, which the robot then tracks).
  double reference_blend = 0.0;
  /// Compute the command of tick k+1 right after answering tick k, while the plant steps: it
  /// does not depend on the measured state (the reference is the controller's own) and, with
  /// reference_blend 0, not on tick k+1's plan either (the plan's jerk acts from k+1 on). It is
  /// sent as soon as tick k+1's state (and, on an MPC tick, its plan) has arrived, unless
  /// something it depends on changed: a new footstep plan, a plan rejected or missing (the
  /// fallback), another CoM height; then it is undone and computed again. Never with the
  /// stabilizer (which feeds back the measured CoM) or in the fallback. Same commands either way.
  bool pipeline = true;
  /// [s] Real time: how long an MPC tick waits for its plan before the command goes out with the
  /// plan in force; the late plan is taken on the first tick it is there, and only if none has
  /// come within plan_deadline does the controller fall back. < 0 (lockstep, the default): the
  /// tick waits for its plan up to plan_deadline.
  double plan_wait = -1.0;
  /// CoP tracking (robot::CopTracking): the leg joints' references follow the foot offsets that make
  /// the contact CoP, measured by the ankle sensors of the state answered, follow the CoP the MPC
  /// planned for this tick (in the fallback, the reference's ZMP).
  bool cop_tracking = false;
};

/// Why a ComPlan cannot drive the robot: "" if it can. Checks checkComPlan, a non-empty finite
/// horizon[0] and ranges (|c| <= 100 m, |c'| <= 10 m/s, |c''| <= 100 m/s^2). Loop-safe.
std::string checkPlanForRobot(const msg::ComPlan& p);

/// The CoM reference `elapsed` seconds after the plan's horizon[0] with its jerk held (x, y; z
/// from horizon[0] with zero velocity and acceleration). Loop-safe.
robot::ComReference referenceFromPlan(const msg::ComPlan& p, double elapsed);

/// The jerk (x, y) the plan asks for at time `t` [s, plant time]: its own jerk over its first
/// horizon interval (its control period) and before; past it, the jerk its predicted horizon has
/// over the interval containing t (from the samples' accelerations; the last interval's beyond
/// the end). What a late plan is played with. Loop-safe.
void planJerkAt(const msg::ComPlan& p, double t, double& jx, double& jy);

/// Footstep plan message -> the controller's plan. Throws std::invalid_argument on a bad side,
/// NaN or inverted times.
robot::FootstepPlan toRobotPlan(const msg::FootstepPlan& p);

class WbcService {
 public:
  /// Setup-only: loads the robot model and creates every reader and writer.
  WbcService(dds::Participant& participant, WbcServiceOptions options);
  /// Setup-only: waits for a plant/state writer, a joint command reader and a footstep plan.
  bool waitForPeers(std::chrono::milliseconds timeout);
  /// One tick: waits up to `timeout` for a plant state, answers it. Returns false on timeout.
  /// No plan: when an MPC tick's plan has not arrived within plan_deadline (the MPC died or
  /// stalls), the controller falls back: it keeps every step already in the air, cancels the
  /// steps not yet lifted, plays the last plan's predicted horizon up to its end or the lift-off
  /// of the first cancelled step (the planned CoP stays inside the real support there: the feet
  /// that were to lift stay down), then brings the CoM to rest over the middle of the feet in
  /// double support; status degraded, with the reason. A plan for the current tick (a restarted
  /// MPC) ends the fallback only if no step was cancelled; otherwise the MPC plans for footsteps
  /// that will not be taken, and its plans are ignored: the robot stays at rest (said once on
  /// the status). Throws std::runtime_error only with the stabilizer, when a CoM state never
  /// arrives within plan_timeout.
  bool step(std::chrono::milliseconds timeout);
  dds::StatusPublisher& status() { return status_; }
  std::uint64_t published() const { return published_; }
  std::uint64_t rejectedPlans() const { return rejected_; }

 private:
  void takeFootstepPlans();
  bool waitPlan(std::uint64_t tick, msg::ComPlan& out, double deadline_s);
  void enterFallback(std::uint64_t tick, double t);
  void advanceFallback(double t);
  bool waitComState(std::uint64_t tick, msg::ComState& out);
  void advanceReference(std::uint64_t tick);
  /// With settings.measured_wrenches: cmd_'s feed-forward torques from the state's ankle wrenches.
  void applyMeasuredWrenches(const msg::PlantState& s);
  /// With cop_tracking: cmd_'s servo references with the CoP tracking of the state's ankle wrenches.
  void applyCopTracking(const msg::PlantState& s);
  /// in_ (but the measured CoM) and cmd_ for tick k at plant time t, from the reference at k.
  void computeCommand(std::uint64_t k, double t);
  void publishCommand(std::uint64_t k, double t, std::chrono::steady_clock::time_point t0);
  void computeAhead(std::uint64_t k, double t);
  /// Sends cmd_, computed ahead for the state `s`, and computes the next one ahead.
  void sendAhead(const msg::PlantState& s, std::chrono::steady_clock::time_point t0);
  void undoAhead();
  /// Applies a received plan at tick k (validity, the end of a fallback, the reference); a valid
  /// one is swapped into plan_ (p then holds the old plan). Returns true if a valid plan replaced
  /// a plan in force.
  bool applyPlan(msg::ComPlan& p, std::uint64_t k, double t);

  WbcServiceOptions opt_;
  int period_ticks_;
  robot::WholeBodyController wbc_;
  dds::Reader<msg::PlantState> state_reader_;
  dds::Reader<msg::ComPlan> plan_reader_;
  std::unique_ptr<dds::Reader<msg::ComState>> com_reader_;  // with the stabilizer only
  dds::Reader<msg::FootstepPlan> steps_reader_;
  dds::Writer<msg::JointCommand> command_writer_;
  dds::StatusPublisher status_;
  bool have_steps_ = false;
  std::uint32_t steps_id_ = 0;
  robot::FootstepPlan pending_steps_;
  bool have_plan_ = false;
  bool started_ = false;
  msg::ComPlan plan_;            // last valid plan
  lipm::State ref_x_ = lipm::State::Zero(), ref_y_ = lipm::State::Zero();  // reference now
  double ref_z_ = 0.8;
  std::uint64_t ref_tick_ = 0;   // tick at which ref_x_, ref_y_ hold
  msg::JointCommand cmd_;
  robot::WbcInput in_;
  std::uint64_t published_ = 0;
  std::vector<double> compute_us_ = std::vector<double>();  // WholeBodyController::step times (capacity reserved)
  std::uint64_t rejected_ = 0;
  // Pipeline (options.pipeline): cmd_ holds tick ahead_tick_'s command, computed ahead.
  bool ahead_ = false;
  std::uint64_t ahead_tick_ = 0, ahead_used_ = 0, ahead_undone_ = 0;
  robot::WholeBodyController::Snapshot ahead_wbc_;
  lipm::State ahead_ref_x_ = lipm::State::Zero(), ahead_ref_y_ = lipm::State::Zero();
  std::uint64_t ahead_ref_tick_ = 0;
  // Fallback (no plan): see step().
  bool fallback_ = false;
  double play_end_ = 0.0;        // [s] the horizon is played until then, then the rest motion
  Eigen::Vector2d rest_goal_ = Eigen::Vector2d::Zero();
  std::uint64_t fallbacks_ = 0;
  std::size_t cancelled_steps_ = 0;
  bool overdue_ = false;  // an MPC tick's plan is late (plan_wait): see step()
  std::uint64_t overdue_tick_ = 0, late_plans_ = 0;
  std::chrono::steady_clock::time_point overdue_since_;
  // The newest late plan, a sample being taken, this MPC tick's plan: members, so that taking a
  // plan reuses their buffers (applyPlan swaps a taken plan with plan_).
  msg::ComPlan late_plan_, plan_scratch_, plan_in_;
  bool told_plans_ignored_ = false;
  double fallback_t0_ = 0.0;     // [s] reference time at the fallback
  Eigen::Matrix<double, 2, 2> fallback_offset_ = Eigen::Matrix<double, 2, 2>::Zero();  // (axis, pos/vel)

 public:
  bool inFallback() const { return fallback_; }
  std::uint64_t fallbacks() const { return fallbacks_; }
  /// Median wall time of WholeBodyController::step over the run [us] (0 if none).
  double medianComputeUs() const;
  /// Commands sent as computed ahead, and computed-ahead commands undone (their input changed).
  std::uint64_t aheadUsed() const { return ahead_used_; }
  std::uint64_t aheadUndone() const { return ahead_undone_; }
  /// MPC ticks whose plan was late (plan_wait) and went out with the plan in force.
  std::uint64_t latePlans() const { return late_plans_; }
};

}  // namespace walk::wbc
