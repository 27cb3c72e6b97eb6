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
//   (adaptive scheme: each com_plan's adapted footsteps move the footholds and times of that
//    plan; a foot in the air is re-targeted smoothly, WholeBodyController::replan)
//   writes  wbc/joint_command      JointCommand  every tick, tick = the plant state's tick
//           wbc/diagnostics        WbcDiagnostics every command that is not a hold, same tick:
//                                                Fig. 2's CoPs of the command's reference
//           system/status          ServiceStatus
//
// The CoM reference, its modes (no plan, tracking, plan late, fallback, resting) and their
// transitions are walk::reference::ComReferenceGenerator's (common/reference); this class takes
// the samples, turns what came or did not come into the generator's events, and writes the
// command. The base pose never comes from ground truth: the IK integrates its own reference
// configuration, reset at tick 0 from the encoders with the soles on the ground around the
// origin. A plan with NaN or out-of-range values is rejected (status degraded) and the last valid
// plan goes on.
//
// When is a plan missing? In lockstep (plan_wait < 0) an MPC tick waits for its plan as long as
// the MPC is there: the plant waits too, so a slow MPC costs wall time only. The MPC counts as gone
// when its mpc/com_plan writer is (DDS liveliness lost: no assertion within the writer's lease,
// deploy/qos/walk_qos.xml; or unmatched); then the controller falls back. In real time the plan
// may be late (plan_wait) and is missing after plan_deadline of wall time.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/writer.hpp"
#include "common/reference/com_reference.hpp"
#include "common/robot/wbc.hpp"
#include "common/scenario/scenario.hpp"

namespace walk::wbc {

struct WbcServiceOptions {
  scenario::Scenario scenario;
  std::string robot_config;          ///< robot YAML ("" = the default robot)
  robot::WbcSettings settings;       ///< stabilizer off by default
  double plan_timeout = 10.0;        ///< [s] the first plan's longest wait; stabilizer: a CoM state's
  /// [s] wall time an MPC tick's plan may take once walking; past it the controller falls back
  /// (step()). 0 (the default, for lockstep): no wall-clock limit, the plan is waited for while
  /// the MPC's writer is alive. walk-launch --realtime passes 0.05 (the QoS deadline of
  /// mpc/com_plan).
  double plan_deadline = 0.0;
  /// [rad/s] natural frequency of the critically damped CoM motion that brings the robot to rest
  /// over the middle of its feet in the fallback.
  double rest_omega = 2.0;
  /// How the CoM reference restarts on each MPC tick: r <- r + blend (horizon[0] - r), then r is
  /// integrated with the plan's jerk until the next plan. 1: from the plan's own start state
  /// (for the online schemes, the measured state); 0: the controller's own cart-table state
  /// driven by the plans' jerks (the reduced plant's view, which the robot then tracks).
  double reference_blend = 0.0;
  /// The same for the reference's velocity alone (reference::ReferenceParams::velocity_blend):
  /// v_r <- v_r + b (v_horizon[0] - v_r) on each plan, position and acceleration kept. With 0 a
  /// push's velocity never enters the reference: the stiff servos pull the robot back onto the
  /// pre-push motion, the contact CoP saturates at a sole's edge and the robot rolls over it
  /// (README, "The fourth scheme on the robot"); the adaptive scheme, which answers the push by
  /// stepping, wants the reference to take it (autoVelocityBlend).
  double reference_velocity_blend = 0.0;
  /// Compute the command of tick k+1 right after answering tick k, while the plant steps: it
  /// does not depend on the measured state (the reference is the controller's own) and, with
  /// reference_blend 0, not on tick k+1's plan either (the plan's jerk acts from k+1 on). It is
  /// sent as soon as tick k+1's state (and, on an MPC tick, its plan) has arrived, unless
  /// something it depends on changed: a new footstep plan, a plan rejected or missing (the
  /// fallback), another CoM height; then it is dropped and computed again. Never with the
  /// stabilizer (which feeds back the measured CoM) or in the fallback. Same commands either way.
  bool pipeline = true;
  /// [s] Real time: how long an MPC tick waits for its plan before the command goes out with the
  /// plan in force; the late plan is taken on the first tick it is there, and only if none has
  /// come within plan_deadline does the controller fall back. < 0 (lockstep, the default): the
  /// tick waits for its plan (see plan_deadline).
  double plan_wait = -1.0;
  /// CoP tracking (robot::CopTracking): the leg joints' references follow the foot offsets that make
  /// the contact CoP, measured by the ankle sensors of the state answered, follow the CoP the MPC
  /// planned for this tick (in the fallback, the reference's ZMP).
  bool cop_tracking = false;
  /// Sensed touchdowns (robot::WholeBodyController::landOnContact): a swing foot past half its
  /// swing whose vertical load exceeds touchdown_force lands where it is, then. walk-wbc's
  /// default: on for the adaptive scheme (whose MPC ends the single support at the touchdown the
  /// estimator reports, with the same 10 N), off for the paper's fixed-timing schemes.
  bool land_on_contact = false;
  double touchdown_force = 10.0;  ///< [N] the estimator's ComState.stance threshold (touch_on)
  double touchdown_settle = 0.0;    ///< [s] the landed foot's target at rest in x, y, yaw (landOnContact)
  double touchdown_settle_z = 0.01; ///< [s] and in height
};

/// Why a ComPlan cannot drive the robot: "" if it can. Checks checkComPlan, a non-empty finite
/// horizon[0] and ranges (|c| <= 100 m, |c'| <= 10 m/s, |c''| <= 100 m/s^2). Loop-safe.
std::string checkPlanForRobot(const msg::ComPlan& p);

/// The plan message as the reference generator's plan (x, y jerk; every horizon sample). Loop-safe
/// once `out` holds a horizon as long.
void toReferencePlan(const msg::ComPlan& p, reference::ComPlan& out);

/// Footstep plan message -> the controller's plan. Throws std::invalid_argument on a bad side,
/// NaN or inverted times.
robot::FootstepPlan toRobotPlan(const msg::FootstepPlan& p);
/// The same for a list of footsteps (a footstep plan's, or the adapted ones of a ComPlan): "" or
/// the reason, prefixed with `what`. Loop-safe once `out` holds as many steps (no allocation
/// unless it reports an error).
std::string toRobotSteps(const std::vector<msg::Footstep>& steps, const char* what, robot::FootstepPlan& out);

/// The fallback's cut of a footstep plan at time `t` [s]: the steps already lifted are kept (the
/// one in the air lands), the others cancelled (the feet that were to lift stay down, so the
/// support only grows). `feet_now` are the feet's (x, y) at t (any value for a foot in the air).
/// Gives the first cancelled lift-off and the rest goal, the middle of the feet once every
/// kept step has landed.
reference::FallbackSupport cutFootstepPlan(const robot::FootstepPlan& plan, double t,
                                           const Eigen::Vector2d feet_now[2], robot::FootstepPlan& kept);

/// walk-wbc's default reference_velocity_blend: 0.05 for the adaptive scheme without CoP
/// tracking, 0 otherwise (the paper's schemes unchanged).
double autoVelocityBlend(lipm::Scheme scheme, bool cop_tracking);

class WbcService {
 public:
  /// Setup-only: loads the robot model and creates every reader and writer.
  WbcService(dds::Participant& participant, WbcServiceOptions options);
  /// Setup-only: waits for a plant/state writer, a joint command reader and a footstep plan.
  bool waitForPeers(std::chrono::milliseconds timeout);
  /// One tick: waits up to `timeout` for a plant state, answers it. Returns false on timeout.
  /// No plan (the MPC is gone, or in real time silent for plan_deadline): the controller falls
  /// back: it keeps every step already in the air, cancels the steps not yet lifted, plays the
  /// last plan's predicted horizon up to its end or the lift-off of the first cancelled step (the
  /// planned CoP stays inside the real support there: the feet that were to lift stay down),
  /// then brings the CoM to rest over the middle of the feet in double support; status degraded,
  /// with the reason. A plan for the current tick (a restarted MPC) ends the fallback only if no
  /// step was cancelled; otherwise the MPC plans for footsteps that will not be taken, and its
  /// plans are ignored: the robot stays at rest (said once on the status). Throws
  /// std::runtime_error when the first plan (or, with the stabilizer, a CoM state) never arrives
  /// within plan_timeout.
  bool step(std::chrono::milliseconds timeout);
  dds::StatusPublisher& status() { return status_; }
  std::uint64_t published() const { return published_; }
  std::uint64_t rejectedPlans() const { return rejected_; }
  reference::ReferenceMode mode() const { return ref_.mode; }
  bool inFallback() const {
    return ref_.mode == reference::ReferenceMode::kFallback || ref_.mode == reference::ReferenceMode::kResting;
  }
  std::uint64_t fallbacks() const { return ref_.fallbacks; }
  /// Median wall time of WholeBodyController::step over the run [us] (0 if none).
  double medianComputeUs() const;
  /// Commands sent as computed ahead, and computed-ahead commands dropped (their input changed).
  std::uint64_t aheadUsed() const { return ahead_used_; }
  std::uint64_t aheadUndone() const { return ahead_undone_; }
  /// MPC ticks whose plan was late (plan_wait) and went out with the plan in force.
  std::uint64_t latePlans() const { return ref_.late_plans; }

 private:
  enum class LateNews { kNone, kArrived, kGone };
  void takeFootstepPlans();
  void start(const msg::PlantState& s);
  /// kPlanLate: takes a late plan that has come; kGone once none can come.
  LateNews takeLatePlan();
  /// An MPC tick's plan as the mode asks (waited for, late, missing); false on a stop request.
  bool takeTickPlan(std::uint64_t k, double t, reference::Outcome& outcome);
  /// Waits up to deadline_s [s wall] (infinite: while the MPC is alive) for tick's plan or a later one.
  bool waitPlan(std::uint64_t tick, msg::ComPlan& out, double deadline_s);
  /// The MPC's com_plan writer is there: matched, and its liveliness not lost.
  bool mpcAlive() const;
  reference::Outcome onPlan(const msg::ComPlan& p, std::uint64_t k, double t);
  reference::Outcome onLate(std::uint64_t k);
  /// `waited`: the wall time [s] the plan was waited for (said in the status).
  reference::Outcome onLost(std::uint64_t k, double t, double waited);
  bool waitComState(std::uint64_t tick, msg::ComState& out);
  /// With settings.measured_wrenches: cmd_'s feed-forward torques from the state's ankle wrenches.
  void applyMeasuredWrenches(const msg::PlantState& s);
  /// With cop_tracking: cmd_'s servo references with the CoP tracking of the state's ankle wrenches.
  void applyCopTracking(const msg::PlantState& s);
  /// in_ (but the measured CoM) and cmd_ for tick k at plant time t, from the reference r.
  void computeCommand(std::uint64_t k, double t, const reference::ReferenceState& r);
  void holdPosture(std::uint64_t k, double t);
  void publishCommand(std::uint64_t k, double t, std::chrono::steady_clock::time_point t0);
  /// Pipeline: copies the reference, steps the copy to tick k+1 and computes that tick's command.
  void computeAhead(std::uint64_t k, double t);
  /// The command computed ahead stands for tick k if nothing it depends on changed (a late plan
  /// taken or missing, a new footstep plan): the reference stepped ahead becomes this tick's.
  /// Otherwise the copy is dropped (dropAhead). Returns whether it stands.
  bool keepAhead(std::uint64_t k, LateNews late, bool landed);
  /// Sensed touchdowns of the state `s` (options.land_on_contact) while a plan is followed:
  /// whether a foot landed (the plan in force changed).
  bool landOnContact(const msg::PlantState& s);
  /// Drops the command computed ahead: the whole-body controller goes back to its state before.
  void dropAhead();
  /// Sends cmd_, computed ahead for the state `s`, and computes the next one ahead.
  void sendAhead(const msg::PlantState& s, std::chrono::steady_clock::time_point t0);
  /// The adapted footsteps of the last plan taken (adaptive scheme), from the next command on:
  /// the whole-body controller re-targets the swing foot (WholeBodyController::replan).
  void applyAdaptedSteps(double t);

  WbcServiceOptions opt_;
  int period_ticks_;
  robot::WholeBodyController wbc_;
  reference::ComReferenceGenerator generator_;
  dds::Reader<msg::PlantState> state_reader_;
  dds::Reader<msg::ComPlan> plan_reader_;
  std::unique_ptr<dds::Reader<msg::ComState>> com_reader_;  // with the stabilizer only
  dds::Reader<msg::FootstepPlan> steps_reader_;
  dds::Writer<msg::JointCommand> command_writer_;
  dds::Writer<msg::WbcDiagnostics> diagnostics_writer_;
  dds::StatusPublisher status_;
  bool have_steps_ = false;
  std::uint32_t steps_id_ = 0;
  robot::FootstepPlan pending_steps_;
  bool started_ = false;
  reference::ReferenceState ref_;    // the reference now
  reference::ComPlan plan_taken_;    // a plan message converted for the generator (buffer reused)
  msg::JointCommand cmd_;
  msg::WbcDiagnostics diag_;  // Fig. 2's quantities of cmd_'s reference
  robot::WbcInput in_;
  std::uint64_t published_ = 0;
  std::vector<double> compute_us_ = std::vector<double>();  // WholeBodyController::step times (capacity reserved)
  std::uint64_t rejected_ = 0;
  // Pipeline (options.pipeline): cmd_ holds tick ahead_tick_'s command, computed ahead from
  // ahead_ref_; ahead_wbc_ is the whole-body controller's state before it.
  bool ahead_ = false;
  std::uint64_t ahead_tick_ = 0, ahead_used_ = 0, ahead_undone_ = 0;
  reference::ReferenceState ahead_ref_;
  robot::WholeBodyController::Snapshot ahead_wbc_;
  std::size_t cancelled_steps_ = 0;
  bool told_plans_ignored_ = false;
  std::chrono::steady_clock::time_point late_since_;  // kPlanLate: when the late plan was due
  // The newest late plan, a sample being taken, this MPC tick's plan: members, so that taking a
  // plan reuses their buffers.
  msg::ComPlan late_plan_, plan_scratch_, plan_in_;
  // Adaptive scheme: the adapted footsteps of the last plan taken, waiting for applyAdaptedSteps.
  robot::FootstepPlan adapted_;
  bool adapted_pending_ = false;
  std::uint64_t adapted_applied_ = 0;
  std::uint64_t early_landings_ = 0;
 public:
  /// Swing feet landed on their sensed touchdown before the planned time (land_on_contact).
  std::uint64_t earlyLandings() const { return early_landings_; }
  /// Plans whose adapted footsteps changed the footstep plan in force (adaptive scheme).
  std::uint64_t adaptedPlans() const { return adapted_applied_; }
};

}  // namespace walk::wbc
