#pragma once
// Support phases and the CoP bounds they give (eq. (5)), for both horizontal axes.

#include <array>
#include <string>
#include <vector>

namespace walk::lipm {

enum class Stance { Left = 0, Right = 1, Double = 2 };
const char* to_string(Stance s);

enum class Axis { X = 0, Y = 1 };

/// The admissible CoP interval on both axes [m], world frame.
struct Box {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  double min(Axis a) const { return a == Axis::X ? x_min : y_min; }
  double max(Axis a) const { return a == Axis::X ? x_max : y_max; }
  /// Shrinks the box by `inset` on every side (the paper's 4 cm safety margin). A side too short
  /// for the inset collapses to its midpoint.
  Box inset(double inset) const;
  Box intersect(const Box& o) const;
};

/// One contact phase on [t_start, t_end) and its true CoP bounds (the feet themselves).
struct SupportPhase {
  double t_start = 0, t_end = 0;
  Stance stance = Stance::Double;
  Box bounds;
};

/// A footstep of the plan: the swing foot `side` lifts off and touches down at `position`.
struct Footstep {
  Stance side = Stance::Left;  ///< Left or Right
  double x = 0, y = 0, yaw = 0;
  double liftoff_time = 0, touchdown_time = 0;
};

/// The canonical walk of DESIGN.md and its variations.
struct WalkParams {
  int steps = 6;                   ///< number of single-support phases
  double step_length = 0.2;        ///< [m] forward advance of each footprint over the previous one
  double step_width = 0.2;         ///< [m] lateral distance between the feet centres
  double single_support = 0.7;     ///< [s]
  double double_support = 0.1;     ///< [s] between single supports
  double start_time = 2.5;         ///< [s] first lift-off
  double end_time = 10.0;          ///< [s] end of the final double support
  double foot_length = 0.24;       ///< [m]
  double foot_width = 0.14;        ///< [m]
  Stance first_stance = Stance::Right;
  /// Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

/// An ordered, gap-free list of support phases. Time before the first phase uses the first, time
/// after the last uses the last (the robot stands).
class SupportSchedule {
 public:
  SupportSchedule() = default;
  /// Throws std::invalid_argument if phases are empty, out of order, overlapping or with gaps,
  /// or if a box is inverted or not finite (the message names the phase).
  explicit SupportSchedule(std::vector<SupportPhase> phases, std::vector<Footstep> steps = {});

  /// Checks the same things as the constructor without throwing; returns "" when valid.
  static std::string check(const std::vector<SupportPhase>& phases);

  const std::vector<SupportPhase>& phases() const { return phases_; }
  const std::vector<Footstep>& footsteps() const { return steps_; }
  bool empty() const { return phases_.empty(); }
  double endTime() const { return phases_.empty() ? 0.0 : phases_.back().t_end; }

  /// Index of the phase containing t (phases are [t_start, t_end)). Real-time safe.
  int phaseAt(double t) const;
  /// True bounds at time t. Real-time safe.
  const Box& boundsAt(double t) const { return phases_[static_cast<std::size_t>(phaseAt(t))].bounds; }
  /// Bounds valid at a sample time t for planning: where t lies on a phase boundary (within
  /// `tol`), the intersection of the phases on both sides, since the CoP is continuous.
  Box sampleBounds(double t, double tol = 1e-9) const;

 private:
  std::vector<SupportPhase> phases_;
  std::vector<Footstep> steps_;
};

/// Builds the walk: double support until start_time, `steps` single supports alternating from
/// `first_stance`, double supports between, final double support until end_time. Footprints advance
/// by step_length each; the last step brings the swing foot alongside the other.
SupportSchedule makeWalk(const WalkParams& w);

/// Support box of one foot centred at (x, y), axis-aligned (zero yaw).
Box footBox(double x, double y, double length, double width);

/// The support phases a list of footsteps gives, from feet at `left` and `right` (x, y): double
/// support until the first lift-off, each step's single support on the other foot, double support
/// between a touchdown and the next lift-off, and after the last touchdown until `end_time` (or
/// 1 s after it if that is later). For a plan whose steps moved (the adaptive scheme's adapted
/// footsteps). Throws std::invalid_argument if the steps overlap or are out of order.
SupportSchedule scheduleFromFootsteps(const std::array<double, 2>& left, const std::array<double, 2>& right,
                                      const std::vector<Footstep>& steps, double foot_length, double foot_width,
                                      double end_time);

}  // namespace walk::lipm
