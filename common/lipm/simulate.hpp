#pragma once
// The closed loop on the LIPM itself (no DDS, no robot): a scheme drives the cart-table model of
// both axes every control period along a support schedule, with an optional push. Used by
// walk-lipm, the LIPM sweep and the tests.

#include <limits>
#include <string>
#include <vector>

#include "common/lipm/mpc.hpp"
#include "common/lipm/support.hpp"

namespace walk::lipm {

/// An instantaneous horizontal CoM velocity change along `axis`: dv = fraction * sqrt(2 g
/// drop_height) * direction (the momentum M v of the falling mass over the robot mass
/// m = M / fraction, DESIGN.md).
struct Push {
  double fraction = 0.0;     ///< M / m
  double time = 2.5;         ///< [s]
  int direction = 1;         ///< +1 pushes toward +axis (+y: left, +x: forward), -1 toward -axis
  Axis axis = Axis::Y;       ///< Y: side push (the paper's), X: from the back (+x) or the front (-x)
  double drop_height = 0.5;  ///< [m]
  double deltaV(double g) const;
  void validate() const;     ///< throws std::invalid_argument naming the field
  /// "+y", "-y", "+x" or "-x".
  std::string directionName() const;
  /// Sets axis and direction from "+y", "-y", "+x", "-x", or "1" / "-1" (lateral, as before);
  /// throws std::invalid_argument listing the accepted names.
  void setDirection(const std::string& name);
};

struct LipmRunConfig {
  MpcParams mpc = MpcParams::defaults(Scheme::Qp);
  WalkParams walk;
  Push push;
  double duration = 10.0;  ///< [s]
};

struct TickRecord {
  double t = 0;
  State x, y;              ///< CoM state per axis
  double cop_x = 0, cop_y = 0;
  Box bounds;              ///< with the run's inset
  Box bounds_true;         ///< the feet
  double jerk_x = 0, jerk_y = 0;
  MpcStatus status = MpcStatus::Ok;
  double solve_us = 0;
  int iterations = 0;
  int active = 0;
  static constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();
  /// adaptive only (NaN otherwise): the feet on the ground (x, y) [m], the next foothold chosen
  /// (x, y) [m] and the current and next single-support durations chosen [s].
  double left_x = kNoValue, left_y = kNoValue, right_x = kNoValue, right_y = kNoValue;
  double next_x = kNoValue, next_y = kNoValue, ss_current = kNoValue, ss_next = kNoValue;
};

struct RunSummary {
  std::string scheme;
  double min_margin_inset = 0;  ///< [m] smallest distance of the CoP inside the inset bounds, both axes
  double min_margin_true = 0;   ///< [m] same, inside the feet
  double min_margin_inset_y = 0, min_margin_true_y = 0;
  double max_com_abs_y = 0;
  double solve_us_median = 0, solve_us_p99 = 0, solve_us_max = 0;
  double iterations_mean = 0;
  int relaxed_ticks = 0, failed_ticks = 0, ticks = 0;
  bool com_in_final_support = false;
  bool survived = false;        ///< CoP inside the feet at every tick and CoM over the final support
  std::string toJson() const;
};

struct RunResult {
  std::vector<TickRecord> ticks;
  RunSummary summary;
};

/// Runs the closed loop; throws std::invalid_argument on an invalid configuration. For the
/// adaptive scheme the support in force (bounds, the survival judgement, the final support) is the
/// adapted plan's, not the schedule's.
RunResult runLipmWalk(const LipmRunConfig& cfg, const SupportSchedule* schedule = nullptr);

/// Largest push fraction the configuration survives in direction `dir`, by bisection on [0, hi]
/// to `tol` (survival is assumed monotonic in the fraction). Returns 0 if even `tol` falls.
double largestSurvivablePush(LipmRunConfig cfg, int dir, double hi = 1.0, double tol = 0.01,
                             int* runs = nullptr);

/// Writes the per-tick CSV of walk-lipm (header line first). Throws std::runtime_error on I/O error.
void writeCsv(const std::string& path, const std::vector<TickRecord>& ticks);

/// Summary statistics over the tick records (used for LIPM runs and for runs of the full system).
RunSummary summarize(const std::string& scheme, const std::vector<TickRecord>& ticks, const Box& final_support);

}  // namespace walk::lipm
