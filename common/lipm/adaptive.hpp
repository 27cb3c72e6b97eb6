#pragma once
// The fourth scheme, `adaptive`: the qp scheme's horizon (fixed absolute-time grid, first
// interval T0 = T - (t mod T), N intervals of T; by default T = 0.05 s, N = 32) with the positions of the footsteps that land
// inside the horizon as extra QP variables (Herdt, Diedam, Wieber 2010) and the durations of the
// current and the next single support chosen among candidates (PUSH-RECOVERY.md, "Timing
// adaptation"). Per axis and candidate timing, one QP in v = [y (N scaled jerks y_i = sqrt(T_i)
// j_i, as the qp scheme), F_0, F_1, F_2 (footholds of the current step and the two after it)]:
//
//   min  gamma |y|^2 + beta sum_k (z_k - c_k)^2 + delta |F - F_ref|^2
//   s.t. z(s) - F_j(s) in [-a, a] at the grid samples, the midpoints, the plant ticks of the next
//        control period (the stance foot in single support; in double support the box around
//        both feet: laterally [F_right - a, F_left + a], sagittally [F_older - a, F_newer + a] when
//        stepping forward, mirrored backward, which lies inside the box),
//        xi(t + T0 + (N-1) T) inside the support in force then (a capture condition that makes
//        the end of the horizon viable),
//        F_j - F_(j-1) inside the kinematic box (lateral separation with the side's sign, no
//        crossing; forward/backward reach), F_0 fixed in the last `freeze` seconds of its swing.
//
// a = half sole minus the inset; z_k the CoP at the grid samples from (9); c_k the centre of the
// support at sample k from the previous tick's footholds (so the Hessian depends on the phase of
// the grid only and is factored once per phase at setup); F_ref the walk's footsteps, so the walk
// ends where it was planned. The candidate timings each tick: every grid duration of the current
// single support with the next one kept, then every grid duration of the next with the best
// current one; the lowest cost feasible (plus rho (d - d_nominal)^2 per duration) is kept with
// hysteresis. When no candidate is feasible, the sole bounds are widened by quarters of the inset
// (spending the inset first), then beyond, and all candidates are tried again.
//
// Model/workspace: AdaptiveParams is immutable; AdaptiveMpc owns its preallocated workspace.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/lipm/kinematic_limits.hpp"
#include "common/lipm/lipm_model.hpp"
#include "common/lipm/plant_period.hpp"
#include "common/lipm/support.hpp"
#include "common/qp/dense_qp.hpp"

namespace walk::lipm {

struct AdaptiveWeights {
  double jerk = 1.0;       ///< gamma, on sum_i T_i j_i^2 [(m/s^3)^2 s]
  double centring = 100;   ///< beta [1/m^2 per sample], CoP centring at the N grid samples
  double footstep = 1e5;   ///< delta [1/m^2], footholds to the walk's footsteps
  double timing = 1000;    ///< rho [1/s^2], each adapted duration to the walk's
  double hysteresis = 0.02;  ///< a new timing must lower the cost by this fraction (plus 1e-4)
  double freeze = 0.08;    ///< [s] timing and foothold frozen this long before touchdown
};

struct AdaptiveParams {
  LipmParams lipm;
  KinematicLimits limits;
  AdaptiveWeights weights;
  double T = 0.1;
  int N = 16;
  double control_period = 0.005;
  double plant_period = kPlantPeriod;
  double inset = 0.04;
  qp::Settings qp;
};

/// The adapted plan after a step(): the feet on the ground, the step in progress and the
/// footholds and timing chosen. Index j of footholds = the walk's step `current_step` + j.
struct AdaptivePlan {
  int current_step = 0;      ///< the walk's step now in (or next in) single support; = steps when done
  int steps = 0;
  double liftoff = 0;        ///< [s] lift-off of current_step
  double single_support = 0, next_single_support = 0;  ///< [s] chosen durations
  bool frozen = false;
  std::array<double, 2> left{}, right{};  ///< feet on the ground (x, y) [m]
  std::array<std::array<double, 2>, 3> footholds{};  ///< chosen (x, y) of steps current_step + j
  int footholds_used = 0;    ///< how many of them land inside the horizon
  double touchdown() const { return liftoff + single_support; }
};

class AdaptiveMpc {
 public:
  /// Setup-only: allocates everything. Throws std::invalid_argument on invalid parameters.
  explicit AdaptiveMpc(const AdaptiveParams& p);
  ~AdaptiveMpc();
  AdaptiveMpc(const AdaptiveMpc&) = delete;
  AdaptiveMpc& operator=(const AdaptiveMpc&) = delete;

  /// Setup-only: the walk (its footsteps, timing, feet sizes) to adapt. Throws
  /// std::invalid_argument if the schedule has no footsteps list consistent with its phases.
  void setSchedule(const SupportSchedule& s);

  struct Output {
    double jerk_x = 0, jerk_y = 0;
    bool ok = false;          ///< a QP was solved (possibly relaxed)
    double relaxed_by = 0;    ///< [m]
    int iterations = 0, active = 0, candidates = 0;
    qp::Status status_x = qp::Status::NotSetUp, status_y = qp::Status::NotSetUp;
  };
  /// Real-time safe, no allocation, never throws. Advances the plan to t = tick * control_period
  /// (a foot whose touchdown time has come lands at its chosen foothold), then chooses timing and
  /// footholds and the jerks for the next control period.
  void step(std::int64_t tick, const State& xs, const State& ys, Output& out);

  /// Real-time safe. What the sensors say before the next step(): both feet on the ground
  /// (ComState.stance == 2, the ankle forces on the robot). When the walk is in single support
  /// and at least half of it has passed, the next step() lands the swing foot then, at its chosen
  /// foothold, instead of at the planned touchdown (an early touchdown: the double support starts
  /// when the foot carries load, not when the plan said), and the double support lasts as much
  /// longer, so that the next lift-off keeps its planned time. Off until called: the LIPM and the
  /// reduced plant's estimator report the nominal schedule, which the adapted timing leaves.
  void senseContact(bool both_feet_down) {
    sensing_ = true;
    both_down_ = both_feet_down;
  }
  /// How many touchdowns came before their planned time (senseContact).
  int earlyTouchdowns() const { return early_touchdowns_; }

  /// Real-time safe. The true support (the feet themselves) in force at time t >= the last
  /// step()'s time, on the current plan.
  Box supportAt(double t) const;
  /// Real-time safe. Support box of both feet now on the ground.
  Box doubleSupportBox() const;
  const AdaptivePlan& plan() const { return plan_; }
  /// Real-time safe once `out` holds the walk's step count (no allocation then). The walk as
  /// adapted after the last step(): the steps already taken where and when they landed, the
  /// current and the next one at the chosen footholds and durations, the later ones at their
  /// planned footholds with the walk's durations, chained after the adapted ones (double
  /// support unchanged). Sides and yaws are the walk's.
  void adaptedFootsteps(std::vector<Footstep>& out) const;
  /// Real-time safe. The last solution of an axis (v = [y, F]) and the grid phase it was for.
  const Eigen::VectorXd& solution(Axis a) const { return a == Axis::X ? best_x_ : best_y_; }
  double firstInterval() const { return T0_; }
  int variables() const { return nv_; }
  int rows() const { return rows_; }

 private:
  struct Timeline;
  bool buildAndSolve(int p, double t, const State& xs, const State& ys, double d1, double d2, double widen,
                     double& cost, Output& out);

  AdaptiveParams p_;
  int M_ = 0, N_ = 0, nv_ = 0, npts_ = 0, rows_ = 0, n_sub_ = 0;
  // Per grid phase p: prediction rows of the CoP at every point (npts x 3, npts x N scaled) and
  // of the capture point at the horizon's end, point times from now, the Hessian's solvers.
  std::vector<Eigen::MatrixXd> px_, pu_;
  std::vector<Eigen::RowVector3d> xi_px_;
  std::vector<Eigen::RowVectorXd> xi_pu_;
  std::vector<Eigen::VectorXd> tau_;
  std::vector<double> sqrtT0_;
  std::vector<std::unique_ptr<qp::DenseQp>> sx_, sy_;
  Eigen::MatrixXd Cx_, Cy_;
  Eigen::VectorXd gx_, gy_, lbx_, ubx_, lby_, uby_, ex_, ey_;
  Eigen::VectorXd best_x_, best_y_, cur_x_, cur_y_;

  // The walk.
  std::vector<Footstep> steps_;
  std::vector<double> ss_nominal_;
  double ds_ = 0.1, half_len_ = 0.12, half_wid_ = 0.07;
  bool have_ = false;
  AdaptivePlan plan_;
  std::vector<std::array<double, 2>> planned_;  ///< per walk step: the last chosen foothold
  std::vector<std::array<double, 2>> landed_;   ///< per step taken: its lift-off and touchdown times
  double T0_ = 0;
  double last_jx_ = 0, last_jy_ = 0;
  bool sensing_ = false, both_down_ = false;
  int early_touchdowns_ = 0;
};

}  // namespace walk::lipm
