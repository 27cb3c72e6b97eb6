#pragma once
// The physical push limit of the cart-table model (PUSH-RECOVERY.md): per horizontal axis, the
// interval [xi_min, xi_max] of capture-point values xi = c + cdot / omega at a time t0 from which
// SOME admissible CoP trajectory (and, in the adaptive classes, some footstep placement and step
// timing within the kinematic limits) keeps the LIPM c'' = omega^2 (c - z) (eq. (1)) viable. No
// controller of the LIPM can do better; a pre-push state xi then allows the pushes
// dv+ = omega (xi_max - xi) and dv- = omega (xi - xi_min).
//
// Viability (capture-point form of (1), xi' = omega (xi - z)): the motion stays bounded iff
//     xi(t0) = omega * integral_{t0}^{inf} exp(-omega (s - t0)) z(s) ds
// for some z(s) in the support in force at s. The CoP is piecewise constant on slots of at most
// Problem::slot seconds, each inside one support phase, so the integral is the weighted sum
// sum_k w_k z_k with w_k = exp(-omega (a_k - t0)) - exp(-omega (b_k - t0)) for slot [a_k, b_k);
// after the last touchdown t_end the CoP stays in the final double support for good, which adds
// exp(-omega (t_end - t0)) z_end. xi_max (xi_min) is the largest (smallest) such sum: a linear
// program per axis and end (GLPK's simplex), the footholds being LP variables in the adaptive
// classes, with linear kinematic limits between consecutive footholds.
//
// Double support: the PER-AXIS PROJECTION of the hull of both soles, i.e. the axis-aligned box
// around both feet. That is the box lipm::makeWalk gives every double support and by which the
// LIPM simulation (walk-lipm) judges survival, so these limits bound what walk-lipm can survive;
// for the true 2D hull (a hexagon inside that box when the feet are offset in x and y) it is an
// UPPER BOUND, the exact coupled limit being smaller. Every class and column uses it.
//   Laterally the box's edges are the left sole's outer edge and the right sole's (the feet never
//   cross, lateral_min >= 0). Sagittally, with footholds as variables, the edge on the side being
//   optimised is the foot that has just landed and the opposite edge the stance foot: an inner
//   approximation of the box (every LP solution keeps the CoP inside the box), exact at the
//   optimum because every slot's bound is nondecreasing in the foot positions and the footstep
//   chain that steps as far as the limits allow toward that side dominates every other chain and
//   puts the foot just landed in front.
//
// Classes (FootstepClass):
//   Fixed           the walk's footholds and timing: xi_max/xi_min are the two edge sums; solved
//                   by the same LP (footholds fixed) so that one code path serves every class;
//   Steps           the footholds not yet on the ground at t0 are variables within the limits;
//   StepsAndTiming  Steps, and the durations of the current single support (the one in force at
//                   t0, or the next one if t0 is in a double support) and of the next one are
//                   enumerated on the limits' grid (plus the walk's own duration), double supports
//                   kept at limits.double_support; one LP per candidate and end, the best kept.
//
// Setup/offline code: allocates, calls GLPK; not for a control loop.

#include <vector>

#include "common/lipm/kinematic_limits.hpp"
#include "common/lipm/lipm_model.hpp"
#include "common/lipm/support.hpp"

namespace walk::viability {

enum class FootstepClass { Fixed, Steps, StepsAndTiming };
const char* to_string(FootstepClass c);

/// What the limit is computed for. Defaults: the canonical walk of DESIGN.md, the push at 2.5 s,
/// 10 ms CoP slots, the true soles.
struct Problem {
  lipm::LipmParams lipm;
  lipm::WalkParams walk;
  lipm::KinematicLimits limits;
  double push_time = 2.5;  ///< t0 [s]
  double slot = 0.01;      ///< [s] longest CoP slot, in [0.001, 0.05]
  double inset = 0.0;      ///< [m] the CoP kept this far inside every sole edge (0: the true soles)
  /// Throws std::invalid_argument naming the key (lipm.*, walk.*, limits.*, push_time, slot,
  /// inset), including limits the walk itself breaks.
  void validate() const;
  double omega() const;    ///< sqrt(g / h) [1/s]
};

struct Interval {
  double min = 0, max = 0;  ///< [m]
  double width() const { return max - min; }
};

/// A foothold of the walk. Order: the first swing foot's initial place, the first stance foot's,
/// then one per step.
struct Foothold {
  lipm::Stance side = lipm::Stance::Left;
  double x = 0, y = 0;      ///< the walk's (nominal) centre [m]
  double touchdown = 0;     ///< [s]; -infinity for the initial feet
};

/// A support phase on [t_start, t_end): single support on feet[stance] (stance >= 0), or double
/// support on feet[older] and feet[newer] (stance < 0). The last phase is the final double
/// support, t_end = +infinity.
struct Phase {
  double t_start = 0, t_end = 0;
  int stance = -1;
  int older = 0, newer = 1;
};

/// The walk's footholds and phases for given single-support durations.
struct Timeline {
  std::vector<Foothold> feet;
  std::vector<Phase> phases;
  std::vector<double> single_support;  ///< [s] the duration of each step's single support
  /// Throws std::invalid_argument if single_support does not have one duration > 0 per step.
  static Timeline make(const lipm::WalkParams& w, const std::vector<double>& single_support, double double_support);
  /// The walk's own timing.
  static Timeline nominal(const lipm::WalkParams& w);
};

/// An extreme motion (the LP's optimum) along one axis.
struct Motion {
  double xi = 0;                            ///< the capture point at t0 it keeps viable [m]
  std::vector<double> slot_start, slot_end; ///< [s] the CoP slots from t0 to the final support
  std::vector<double> z;                    ///< [m] the CoP on each slot
  double z_final = 0;                       ///< [m] the CoP in the final support, from t_final on
  double t_final = 0;                       ///< [s] start of the final support (or t0, if later)
  std::vector<double> footholds;            ///< [m] this axis's coordinate of every foothold
  std::vector<double> single_support;       ///< [s] the single-support durations used
};

struct AxisLimit {
  Interval xi;
  Motion at_min, at_max;
};

struct Result {
  FootstepClass cls = FootstepClass::Fixed;
  AxisLimit x, y;
  int lps = 0;  ///< linear programs solved
  const AxisLimit& axis(lipm::Axis a) const { return a == lipm::Axis::X ? x : y; }
};

/// The viability interval of both axes for one class. Throws std::invalid_argument for a bad
/// problem (Problem::validate) and std::runtime_error if GLPK fails or no candidate is feasible.
Result computeLimits(const Problem& p, FootstepClass c);

/// The largest CoM velocity change [m/s] at t0 in `direction` (+1 toward +axis, -1 toward -axis)
/// that some admissible motion of class `c` survives from the pre-push capture point xi_pre,
/// solved as its own LP (dv a variable, xi_pre + direction dv / omega = the weighted CoP sum);
/// negative when xi_pre is already outside the interval. Throws as computeLimits.
double largestPush(const Problem& p, FootstepClass c, lipm::Axis axis, int direction, double xi_pre,
                   int* lps = nullptr);

}  // namespace walk::viability
