#pragma once
// Kinematic limits of footstep and step-timing adaptation (DESIGN.md): how far the feet may be
// placed from each other and how long a single support may last. Used by the viability limits
// (common/viability) and by schemes that move the feet. Scenario key: `limits:`.

#include <vector>

#include "common/lipm/support.hpp"

namespace walk::lipm {

struct KinematicLimits {
  /// [m] lateral distance between the feet centres, left minus right, of a foot placed and the
  /// stance foot: in [lateral_min, lateral_max]; lateral_min >= 0 means the feet never cross.
  double lateral_min = 0.12;
  double lateral_max = 0.40;
  /// [m] a footstep lands at most this far ahead of / behind the stance foot (sagittal).
  double step_forward = 0.30;
  double step_backward = 0.30;
  /// [s] single-support durations the timing adaptation may choose, on a grid of this step.
  double single_support_min = 0.3;
  double single_support_max = 1.0;
  double single_support_step = 0.05;
  /// [s] every double support between two single supports lasts this long.
  double double_support = 0.1;

  /// Throws std::invalid_argument naming the key ("limits.<key> = value ...") when a value is not
  /// finite, out of its range, or inconsistent with another (e.g. lateral_min > lateral_max).
  void validate() const;
  /// Throws std::invalid_argument naming the limits key that the nominal walk `w` breaks (its step
  /// width, step length, single- or double-support duration), so that a walk the limits forbid
  /// never starts.
  void checkWalk(const WalkParams& w) const;
  /// The candidate single-support durations: single_support_min, + step, ..., up to
  /// single_support_max (included within 1e-9 s).
  std::vector<double> singleSupportGrid() const;
};

}  // namespace walk::lipm
