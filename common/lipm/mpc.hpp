#pragma once
// The three control schemes of DESIGN.md behind one interface, one instance for both axes:
//   tracking  section IV, Fig. 5: the whole trajectory computed once by preview control from the
//             initial state, then played without looking at the measured state;
//   preview   sections II-III, Figs. 1 and 6: closed form (11) from the measured state every tick;
//   qp        section V, Figs. 7-9: the inequality-constrained QP (15) every tick;
//   adaptive  beyond the paper: the qp scheme's horizon with the footholds and the durations of
//             the current and next single support chosen too (lipm/adaptive.hpp).
//
// The qp scheme samples its horizon on a grid fixed in absolute time (grid points at multiples of
// T), so its first interval T0 = T - (t mod T) shrinks tick after tick and bound changes that lie on
// the grid stay on samples. Its cost is the integral of the squared jerk, sum_i T_i j_i^2, so that
// the short first interval gets no cheap jerk, and besides the N grid samples it constrains the CoP
// at every control tick of the first interval (what gets executed), at every plant tick of the
// next control period, and at the midpoint of every later interval. Variables y_i = sqrt(T_i) j_i make the Hessian the identity.
//
// Model/workspace: MpcParams is immutable; an Mpc owns its preallocated workspace.

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/lipm/adaptive.hpp"
#include "common/lipm/kinematic_limits.hpp"
#include "common/lipm/lipm_model.hpp"
#include "common/lipm/plant_period.hpp"
#include "common/lipm/preview.hpp"
#include "common/lipm/support.hpp"
#include "common/qp/dense_qp.hpp"

namespace walk::lipm {

enum class Scheme { Tracking, Preview, Qp, Adaptive };
const char* to_string(Scheme s);
/// Throws std::invalid_argument listing the accepted names.
Scheme parseScheme(const std::string& name);

struct MpcParams {
  Scheme scheme = Scheme::Qp;
  LipmParams lipm;
  double T = 0.1;                 ///< horizon interval [s]; qp default 0.1, preview default 0.005
  int N = 16;                     ///< horizon intervals; qp default 16, preview default 300
  double r_over_q = 1e-6;         ///< preview/tracking only
  double control_period = 0.005;  ///< [s] the MPC runs every control_period (200 Hz)
  double inset = 0.04;            ///< [m] CoP safety inset inside the feet (online schemes)
  bool midpoint_constraints = true;  ///< qp: also constrain the CoP mid-interval
  /// qp: the plant's period [s]; the CoP is also constrained at the plant ticks inside the next
  /// control period (0 disables). Must divide control_period.
  double plant_period = kPlantPeriod;
  bool predict_horizon = true;    ///< fill the predicted horizon every step
  /// Which CoM acceleration the walk-mpc service feeds back (position and velocity are always the
  /// measured ones): false = the measured one (estimator, from the ankle wrenches), true = the
  /// model's, predicted by the previous plan. Scenario files choose (`mpc.acceleration`; `auto`:
  /// scenario::autoModelAcceleration). Why it matters: the measured acceleration carries the
  /// multibody CoP, which differs from the plan's by the tracking error, so the QP's
  /// first-interval bounds can start outside the inset; on the reduced plant the measured one is
  /// exact. The measurements behind the choice: README, "The distributed system on the robot".
  bool model_acceleration = false;
  qp::Settings qp;
  /// adaptive: the footholds' and timing's limits, and the cost weights.
  KinematicLimits limits;
  AdaptiveWeights adaptive;

  /// The paper's values for a scheme (tracking/preview: T = 5 ms, N = 300; qp: T = 0.1 s, N = 16);
  /// adaptive: T = 0.05 s, N = 32.
  static MpcParams defaults(Scheme s);
  /// Throws std::invalid_argument naming the field, value and allowed range. For qp, T must be a
  /// whole multiple of control_period.
  void validate() const;
};

enum class MpcStatus {
  Ok,           ///< solved
  Relaxed,      ///< qp infeasible; solved with bounds widened by `relaxed_by`
  InvalidInput, ///< NaN/inf state or tick out of range; output jerk is 0 and nothing was updated
  NoSchedule,   ///< setSchedule was never called
  Failed        ///< solver failure even relaxed; output is the previous plan's jerk
};
const char* to_string(MpcStatus s);

/// Predicted trajectory of the current plan, both axes.
struct HorizonPrediction {
  int size = 0;
  std::vector<double> t;                 ///< absolute times [s]
  std::vector<State> x, y;               ///< CoM state per axis at those times
  std::vector<double> cop_x, cop_y;
};

struct MpcResult {
  MpcStatus status = MpcStatus::NoSchedule;
  double jerk_x = 0, jerk_y = 0;          ///< [m/s^3] to apply over the next control period
  State next_x = State::Zero(), next_y = State::Zero();  ///< model state one control period ahead
  qp::Status qp_status_x = qp::Status::NotSetUp, qp_status_y = qp::Status::NotSetUp;
  int iterations = 0;                     ///< qp: both axes
  int active_constraints = 0;             ///< qp: both axes
  double relaxed_by = 0;                  ///< [m] bound widening used (Relaxed)
  double solve_us = 0;                    ///< wall time of the control computation of step()
  double step_us = 0;                     ///< wall time of step(), predicted horizon included
};

class Mpc {
 public:
  /// Setup-only: validates params and allocates everything.
  explicit Mpc(const MpcParams& params);
  ~Mpc();
  Mpc(const Mpc&) = delete;
  Mpc& operator=(const Mpc&) = delete;

  /// Setup-only (on a new footstep plan). The tracking scheme computes its whole trajectory here
  /// from the initial state (x0, y0) by preview control on the model. Throws on an invalid schedule.
  void setSchedule(const SupportSchedule& schedule, const State& x0 = State::Zero(),
                   const State& y0 = State::Zero());

  /// Real-time safe, no allocation, never throws. `tick` counts control periods from t = 0
  /// (t = tick * control_period); (xs, ys) the measured CoM state per axis.
  MpcStatus step(std::int64_t tick, const State& xs, const State& ys, MpcResult& out);

  const MpcParams& params() const { return params_; }
  const HorizonPrediction& horizon() const { return horizon_; }
  const SupportSchedule& schedule() const { return schedule_; }
  /// Qp only: number of constraint rows per axis given to the solver (the N grid samples, one
  /// row bounding the first jerk, which stands for every control and plant tick of the first
  /// interval, and the N-1 midpoints).
  int constraintRows() const;
  /// Qp only, for tests: the last problem solved on an axis (C, lb, ub in scaled variables) and its
  /// solver.
  const qp::DenseQp* solver(Axis a) const;
  const Eigen::MatrixXd& lastC(Axis a) const;
  const Eigen::VectorXd& lastLb(Axis a) const;
  const Eigen::VectorXd& lastUb(Axis a) const;
  /// Adaptive only (else nullptr): the adapted plan, its support and footholds.
  const AdaptiveMpc* adaptive() const { return adaptive_.get(); }
  /// Adaptive only (no effect otherwise), real-time safe: the sensed contacts before the next
  /// step() (AdaptiveMpc::senseContact: an early touchdown ends the single support).
  void senseContact(bool both_feet_down) {
    if (adaptive_) adaptive_->senseContact(both_feet_down);
  }

 private:
  struct QpAxis;
  MpcStatus stepPreview(std::int64_t tick, const State& xs, const State& ys, MpcResult& out);
  MpcStatus stepTracking(std::int64_t tick, MpcResult& out);
  MpcStatus stepQp(std::int64_t tick, const State& xs, const State& ys, MpcResult& out);
  MpcStatus stepAdaptive(std::int64_t tick, const State& xs, const State& ys, MpcResult& out);
  /// horizon_ from (xs, ys) at time t over n intervals (the first `first` long, then T), the
  /// scaled jerks of interval i given by y_at(i) (x, y). Loop-safe.
  template <class ScaledJerk>
  void fillHorizon(double t, const State& xs, const State& ys, int n, double first, const ScaledJerk& y_at);
  void buildQpTables();

  MpcParams params_;
  SupportSchedule schedule_;
  bool have_schedule_ = false;
  HorizonPrediction horizon_;

  // preview / tracking
  std::unique_ptr<PreviewGains> gains_;
  Eigen::VectorXd zref_x_, zref_y_;
  Eigen::MatrixXd preview_err_, preview_jerks_;  // N x 2 (x, y): Px xhat - Zref, and K times it
  std::vector<double> track_jx_, track_jy_;
  std::vector<State> track_x_, track_y_;

  // qp
  int M_ = 0;      // control ticks per interval, T / control_period
  int rows_ = 0;   // solver rows per axis
  int lrows_ = 0;  // logical rows of the tables (first-interval rows included)
  int n_first_ = 0;
  std::vector<double> first_c_, first_lo_x_, first_hi_x_, first_lo_y_, first_hi_y_;
  // Per phase p = tick mod M (first interval T0 = (M - p) dt), in logical order:
  std::vector<Eigen::MatrixXd> px_;   // rows x 3
  std::vector<Eigen::MatrixXd> pu_;   // rows x N, scaled variables
  std::vector<Eigen::VectorXd> tau_;  // row time offsets [s]; NaN for an unused row
  std::vector<Eigen::VectorXi> slot_kind_;  // 0 coarse, 1 fine, 2 midpoint
  std::vector<double> sqrtT0_;
  std::unique_ptr<QpAxis> qx_, qy_;
  std::vector<int> row_slot_, col_slot_;  // logical -> circular slot, this tick
  double last_jx_ = 0, last_jy_ = 0;
  std::chrono::steady_clock::time_point solve_end_;
  std::unique_ptr<AdaptiveMpc> adaptive_;
};

}  // namespace walk::lipm
