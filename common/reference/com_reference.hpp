#pragma once
// The whole-body controller's CoM reference across the MPC's plans, as a System/Context pair:
// ComReferenceGenerator holds the parameters, ReferenceState is a plain value that update() takes
// and changes. Computing ahead is "copy the state, update the copy, keep or drop it".
//
// Between MPC ticks the reference is a cart-table state (x, y; section II) integrated tick by
// tick with the jerk of the plan in force, eq. (3) through lipm::integrate (exact for the model).
// On each plan it restarts from r + blend (horizon[0] - r). Past a plan's first interval (the next
// plan is late) the jerk is the one its horizon predicted for that interval.
//
// Modes and their transitions (all of them in ComReferenceGenerator::update):
//   kNoPlan   --plan-->      kTracking  (the reference starts at the plan's horizon[0])
//   kTracking --plan-->      kTracking  (blend; the plan is in force)
//   kTracking --late-->      kPlanLate  (real time: an MPC tick's plan is late; the plan goes on)
//   kPlanLate --plan-->      kTracking
//   kTracking, kPlanLate --lost--> kFallback (no plan and none to come: the last horizon is
//             played up to its end or the lift-off of the first cancelled step, the controller's
//             offset from it at the fallback decaying over offset_time)
//   kFallback --tick past the end of the horizon played--> kResting (a critically damped motion
//             of natural frequency rest_omega brings the CoM to rest over rest_goal)
//   kFallback, kResting --plan--> kTracking if the fallback cancelled no step; otherwise the plan
//             is ignored (the MPC plans for steps that will not be taken): the robot stays at rest.
// Eigen and common/lipm only: no DDS, no robot model.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "common/lipm/lipm_model.hpp"
#include "common/lipm/plant_period.hpp"

namespace walk::reference {

enum class ReferenceMode {
  kNoPlan,    ///< no valid plan yet (the servos hold the posture)
  kTracking,  ///< the plan in force drives the reference
  kPlanLate,  ///< real time: an MPC tick's plan has not come yet; the plan in force goes on
  kFallback,  ///< no plan: the last plan's horizon is played
  kResting,   ///< no plan, past the horizon played: the CoM comes to rest
};
const char* to_string(ReferenceMode m);

/// One sample of a plan's predicted horizon: time [s, plant time], CoM [m, m/s, m/s^2], world.
struct HorizonSample {
  double t = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

/// An MPC plan: the jerk (x, y) [m/s^3] it applies from horizon[0] (the state it started from) over
/// its control period, and its predicted horizon. The caller checks it (non-empty, finite).
struct ComPlan {
  Eigen::Vector2d jerk = Eigen::Vector2d::Zero();
  std::vector<HorizonSample> horizon;
};

/// The one horizon lookup: the index i of the interval [h[i].t, h[i+1].t) that holds t (bounds
/// taken 1e-9 s early), the first one before the horizon and the last one past it; 0 with fewer
/// than two samples. Loop-safe.
std::size_t horizonInterval(const std::vector<HorizonSample>& h, double t);
/// The constant jerk (x, y) of interval i, from the accelerations at its ends (under eq. (3) the
/// acceleration is linear in time); zero on an interval shorter than 1e-9 s. Needs i + 1 < size.
Eigen::Vector2d intervalJerk(const std::vector<HorizonSample>& h, std::size_t i);
/// The jerk (x, y) the plan asks for at `t`: its own over its first interval (its control period)
/// and before, the horizon's over later intervals (the last one's past the end). Loop-safe.
Eigen::Vector2d planJerkAt(const ComPlan& p, double t);
/// The state (x, y) the horizon predicts at `t`: sample horizonInterval(t) integrated with its
/// interval's jerk, eq. (3); t is clamped to the horizon's end. Needs two samples. Loop-safe.
void horizonStateAt(const std::vector<HorizonSample>& h, double t, lipm::State& x, lipm::State& y);

struct ReferenceParams {
  double dt = kPlantPeriod;   ///< [s] one plant tick, the reference's integration step
  double blend = 0.0;         ///< in [0, 1]: on a plan r <- r + blend (horizon[0] - r)
  /// in [0, 1]: on a plan, the velocity of r (x, y) also moves by velocity_blend times its
  /// difference from horizon[0]'s (after `blend`), in equal parts over the next
  /// velocity_blend_ticks ticks (a step at once is an acceleration impulse the whole-body
  /// controller would turn into a CoP spike); the acceleration stays r's.
  double velocity_blend = 0.0;
  int velocity_blend_ticks = 5;
  double rest_omega = 2.0;    ///< [rad/s] natural frequency of the motion to rest (kResting)
  double offset_time = 0.3;   ///< [s] time constant of the fallback offset's critically damped decay
  /// Throws std::invalid_argument naming the field if a value is out of range.
  void validate() const;
};

/// What the fallback keeps of the walk, from the footstep plan (the caller's): the lift-off of the
/// first step it cancels [s] (the horizon is played until then at most), the point the CoM comes
/// to rest over (x, y) [m], and whether it cancelled any step.
struct FallbackSupport {
  double first_cancelled_liftoff = std::numeric_limits<double>::infinity();
  Eigen::Vector2d rest_goal = Eigen::Vector2d::Zero();
  bool cancels_steps = false;
};

/// The whole state of the reference: a plain value, copyable (copying into a state of the same
/// horizon size allocates nothing).
struct ReferenceState {
  ReferenceMode mode = ReferenceMode::kNoPlan;
  ComPlan plan;                                  ///< the last plan taken (in force)
  lipm::State x = lipm::State::Zero();           ///< reference at `tick`, x axis (c, c', c'')
  lipm::State y = lipm::State::Zero();           ///< reference at `tick`, y axis
  double z = 0.8;                                ///< [m] CoM height: the plan's horizon[0]
  std::uint64_t tick = 0;                        ///< the plant tick x and y hold at
  std::uint64_t late_tick = 0;                   ///< kPlanLate: the MPC tick whose plan is awaited
  double fallback_t0 = 0.0;                      ///< [s] reference time at the fallback
  double play_end = 0.0;                         ///< [s] the horizon is played until then
  Eigen::Vector2d rest_goal = Eigen::Vector2d::Zero();
  Eigen::Matrix2d offset = Eigen::Matrix2d::Zero();  ///< (axis, position/velocity) from the horizon at the fallback
  bool steps_cancelled = false;                  ///< the fallback cancelled steps: plans are ignored
  std::uint64_t fallbacks = 0;                   ///< fallbacks entered
  std::uint64_t late_plans = 0;                  ///< MPC ticks whose plan was late (kPlanLate entered)
  Eigen::Vector2d velocity_step = Eigen::Vector2d::Zero();  ///< velocity_blend: added per tick (x, y) [m/s]
  int velocity_ticks = 0;                        ///< velocity_blend: ticks still to add it
};

/// What drives the reference.
struct Event {
  enum class Kind {
    kTick,  ///< advance the reference to `tick`
    kPlan,  ///< a valid plan (*plan) taken at `tick`
    kLate,  ///< real time: the plan of MPC tick `tick` is late
    kLost,  ///< no plan at `tick` and none to come (the MPC is gone): fall back with `support`
  };
  Kind kind = Kind::kTick;
  std::uint64_t tick = 0;
  const ComPlan* plan = nullptr;
  FallbackSupport support;

  static Event advanceTo(std::uint64_t k) { return Event{Kind::kTick, k, nullptr, {}}; }
  static Event planAt(std::uint64_t k, const ComPlan& p) { return Event{Kind::kPlan, k, &p, {}}; }
  static Event lateAt(std::uint64_t k) { return Event{Kind::kLate, k, nullptr, {}}; }
  static Event lostAt(std::uint64_t k, const FallbackSupport& s) { return Event{Kind::kLost, k, nullptr, s}; }
};

/// What an update did, beyond the reference's motion.
enum class Outcome {
  kNone,            ///< nothing to tell (a tick; a late or lost plan in a mode it does not change)
  kStarted,         ///< the first plan: the reference starts at its horizon[0]
  kPlanTaken,       ///< a plan replaced the plan in force
  kLateEntered,     ///< kTracking -> kPlanLate
  kFallbackEntered, ///< -> kFallback: the caller cancels the steps not lifted (support)
  kFallbackEnded,   ///< a plan ended the fallback
  kPlanIgnored,     ///< a plan in the fallback after steps were cancelled
};
const char* to_string(Outcome o);

class ComReferenceGenerator {
 public:
  /// Setup-only: validates the parameters.
  explicit ComReferenceGenerator(const ReferenceParams& params);
  const ReferenceParams& params() const { return params_; }

  /// Applies `e` to `s`: every mode transition happens here. A kTick event integrates the
  /// reference tick by tick up to e.tick (no-op in kNoPlan or if s already holds it); the other
  /// events act at s.tick, which must be e.tick (advance first). Loop-safe (no allocation once
  /// s.plan has the capacity of the plans taken).
  Outcome update(ReferenceState& s, const Event& e) const;

 private:
  void advanceOneTick(ReferenceState& s) const;
  void takePlan(ReferenceState& s, const ComPlan& p, double blend) const;
  void enterFallback(ReferenceState& s, const FallbackSupport& support) const;

  ReferenceParams params_;
};

}  // namespace walk::reference
