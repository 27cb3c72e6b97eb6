#pragma once
// Dynamics filter: the second stage of Kajita et al. 2003 ("Biped walking pattern generation by
// using preview control of zero-moment point", ICRA, section IV.C and Fig. 10). The cart-table
// model (1) leaves out the limbs' own momentum (on our robot mostly the swing leg's, 3.7-4.8 cm
// sagittally, README "Fig. 2"). Its error e = CoP(whole model) - CoP(1), evaluated on the
// planned motion, is fed to a second ZMP preview controller whose reference is -e: the
// correction d of the CoM obeys the cart-table model too, its CoP d - (h/g) d'' follows -e, and
// the CoM reference c + d then has a whole-model CoP close to the cart-table CoP of c, the one
// the MPC planned.
//
// The preview controller is Kajita's: infinite-horizon LQ with a finite preview of the reference
// (Katayama et al. 1985), min sum Q (z_k - r_k)^2 + R u_k^2 over the cart-table model (2)-(3)
// sampled at `period`, z = C x with C = (1, 0, -h/g):
//     u_k = -K x_k + sum_{j=1..N} f_j r_{k+j},   K = (R + B'PB)^-1 B'PA,
//     f_j = (R + B'PB)^-1 B' (A - BK)'^(j-1) C'Q,
// P the solution of the discrete Riccati equation; the reference is taken to stay at r_{k+N}
// past the window (f_N carries the gains beyond it). Unlike the paper's receding-horizon form
// (11) (lipm::PreviewGains), whose closed loop (14) is stable only with a horizon of about 1.5 s
// or more (section III; at 5 ms and R/Q 1e-6: largest |eigenvalue| 1.014 with 1.0 s, 0.990 with
// 1.5 s), this one is stable whatever the preview, so the planned motion needs to be evaluated
// only `preview` ahead, where the MPC's prediction is still close to what will be done.
//
// Online: error samples come in one per control tick for the time `preview` ahead (the caller
// evaluates the planned motion there, WholeBodyController's lookahead); every `period` a sample
// enters the preview window of N = preview / period samples (t + period, ..., t + N period) and
// the correction's jerk is recomputed; between, d is integrated with it tick by tick, eq. (3)
// through lipm::integrate (exact). Both axes independently.
// Eigen and common/lipm only. Setup-only: constructor, reset. Loop-safe: tick (no allocation).

#include <vector>

#include <Eigen/Core>

#include "common/lipm/lipm_model.hpp"

namespace walk::robot {

struct DynamicsFilterSettings {
  bool enabled = false;       ///< off: WholeBodyController runs no lookahead and no correction
  double preview = 1.6;       ///< [s] how far ahead the planned motion is evaluated (N period; Kajita 2003: 1.6 s)
  double period = 0.005;      ///< [s] sampling of the preview window and of the correction's jerk
  double r_over_q = 1e-6;     ///< R/Q of the second preview controller (the paper's preview value)
  /// |e| above this [m] on either axis is not a whole-model error but a lookahead gone wrong
  /// (e.g. a CoM the legs cannot reach): taken as 0 and counted
  double max_error = 0.1;
  double warmup = 0.1;        ///< [s] errors of the lookahead's first ticks after reset are taken as 0
  double max_correction = 0.05;  ///< [m] per axis: |d| beyond this is clamped (a guard, never reached walking)
  double transfer = 0.1;      ///< [s] the nominal CoP's transfer to the first stance foot
  double final_transfer = 1.0;  ///< [s] and back to the middle of the feet after the last step
  double com_height = 0.8;    ///< [m] h of the correction's cart-table model (the plan's CoM height)
  /// Feedback on what the lookahead did not foresee (the closed loop's own motion: the plan's
  /// reaction to a landing or a push). After each tick, observe() takes the difference r that
  /// remains between the whole model's CoP and (1) on the corrected reference; to first order
  /// (the correction obeys the cart-table model) the uncorrected motion's error now is r less
  /// the correction's cart-table CoP, and its difference m from the error the lookahead
  /// foresaw for now is what the window missed: b <- (1 - gain) b + gain m, and b, fading with
  /// `residual_time` over the window, is added to the window's samples. 0: off.
  double residual_gain = 1.0;
  /// [s] how fast b's share fades over the preview window; 0: 50 ms with the lookahead, 20 ms
  /// without it (the feedback alone; measured on the adaptive walk: with 50 ms a swing foot
  /// grazed the ground 25 ms before it landed)
  double residual_time = 0.0;
  /// false: no lookahead (the footsteps are not known ahead: the adaptive scheme moves them);
  /// the correction then answers the residual feedback alone.
  bool lookahead = true;
};

/// The CoM correction d (x, y) at one tick: position [m], velocity [m/s], acceleration [m/s^2].
struct ComCorrection {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d acceleration = Eigen::Vector2d::Zero();
  /// Its cart-table CoP, d - (h/g) d'' (what it adds to the CoP of (1)).
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();
};

/// A cart-table CoM trajectory (x, y) sampled every `period` from t = 0: state i at i period,
/// jerk i over [i period, (i + 1) period); held at rest past the end.
struct NominalCom {
  double period = 0.005;
  std::vector<lipm::State> x, y;
  std::vector<Eigen::Vector2d> jerk;
  /// State (x, y) at t [s] (exact under eq. (3)); false if the trajectory is empty. Loop-safe.
  bool at(double t, lipm::State& xs, lipm::State& ys) const;
};

class DynamicsFilter {
 public:
  /// `lipm`: gravity and CoM height of (1); `dt` [s] the control period. Throws
  /// std::invalid_argument naming the setting when preview is not a whole number (>= 1) of
  /// periods (N <= 2000), the period not a whole number of control ticks, R/Q not > 0, or the
  /// Riccati iteration does not converge.
  DynamicsFilter(const DynamicsFilterSettings& settings, const lipm::LipmParams& lipm, double dt);
  /// The correction and the preview window back to zero. Setup-only.
  void reset();
  /// One control tick: `error` [m] is CoP(whole) - CoP(1) of the planned motion at the time
  /// `preview` ahead of this tick (non-finite or above max_error: taken as 0 and counted). Returns the correction
  /// at this tick (before the tick's integration: the state the tick's command uses). Loop-safe.
  const ComCorrection& tick(const Eigen::Vector2d& error);
  /// After a tick: `residual` [m] = CoP(whole) - CoP(1 of the plan) of the corrected reference
  /// at this tick, what the correction did not cancel (non-finite or above max_error: ignored).
  /// Updates the bias the next window update adds. Loop-safe.
  void observe(const Eigen::Vector2d& residual);
  /// The bias the residual feedback adds to the window's samples now [m].
  const Eigen::Vector2d& residualBias() const { return s_.bias; }
  const ComCorrection& correction() const { return out_; }
  /// The CoM this preview controller makes of a CoP reference (`cop[i]` at i period, held past
  /// the end), starting at rest over cop[0]: the footstep plan's nominal CoM. Setup-only.
  NominalCom track(const std::vector<Eigen::Vector2d>& cop) const;
  /// The error sample for the current tick's time, received `preview` earlier (0 until then):
  /// CoP(whole) - CoP(1) the uncorrected motion has now, as the lookahead evaluated it.
  Eigen::Vector2d errorNow() const;
  int windowSize() const { return n_; }
  /// The gains: u = -K x + f . (r_{k+1}, ..., r_{k+N}).
  const Eigen::RowVector3d& feedbackGain() const { return k_; }
  const Eigen::VectorXd& previewGains() const { return f_; }
  /// Largest |eigenvalue| of the closed loop A - BK over one period (< 1).
  double closedLoopRadius() const { return radius_; }
  int ticksPerPeriod() const { return per_; }
  long rejectedSamples() const { return s_.rejected; }
  const DynamicsFilterSettings& settings() const { return settings_; }

  /// Everything tick changes, to undo ticks computed ahead (WholeBodyController::Snapshot).
  struct State {
    lipm::State x = lipm::State::Zero(), y = lipm::State::Zero();
    Eigen::Vector2d jerk = Eigen::Vector2d::Zero();
    Eigen::Vector2d bias = Eigen::Vector2d::Zero();  // the residual feedback's (observe)
    std::vector<Eigen::Vector2d> window;   // preview window, ring buffer of n_ samples
    std::vector<Eigen::Vector2d> recent;   // the lookahead's samples of the last `preview` + 1 tick
    int head = 0, recent_head = 0, phase = 0;
    long ticks = 0, rejected = 0;
  };
  void save(State& s) const;
  void restore(const State& s);

 private:
  DynamicsFilterSettings settings_;
  double dt_, h_over_g_;
  int n_ = 1, per_ = 1, warmup_ticks_ = 0;
  Eigen::RowVector3d k_ = Eigen::RowVector3d::Zero();
  Eigen::VectorXd f_;
  double radius_ = 0.0;
  State s_;
  Eigen::VectorXd zref_x_, zref_y_;  // the window in time order (work buffers)
  Eigen::VectorXd fade_;             // residual_time's fading over the window, per sample
  ComCorrection out_;
};

}  // namespace walk::robot
