#pragma once
// The decision logic of walk-sweep, without running anything: which push fraction to try next
// and what the results so far say about the largest survivable push of one combination (scheme x
// model x direction). Three modes:
//   - Bisect: the largest fraction tried first; if it falls, bisection on [0, max] to the
//     tolerance, the trial fractions on a tolerance/2 grid;
//   - Scan: every fraction k * step, k = 1, 2, ..., upward until the first fall, then `beyond`
//     more above it (whether survival comes back: a non-monotonic result), or up to max;
//   - Verify: Bisect, then every fraction k * step below the bisection's result.
// Setup/offline use only.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace walk::sweep {

enum class Mode { Bisect, Scan, Verify };

const char* to_string(Mode m);

struct SearchSettings {
  Mode mode = Mode::Bisect;
  double max = 0.5;         ///< largest fraction tried (mass fraction, > 0)
  double tolerance = 0.01;  ///< bisection: stops when the bracket is no wider
  double step = 0.01;       ///< scan and verify: the grid k * step (> 0)
  int beyond = 2;           ///< scan: fractions run above the first fall (>= 0)
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// What a set of results (fraction -> survived) says, whatever the order they came in.
struct Outcome {
  /// The largest fraction f tried such that every fraction tried up to f survived (0 if the
  /// smallest one tried fell or nothing was tried).
  double limit = 0;
  /// The smallest fraction tried that fell; negative if none fell.
  double first_fall = -1;
  /// The fractions tried above first_fall that survived (ascending): survival is not monotonic.
  std::vector<double> contradictions;
  int runs = 0;
  bool monotonic() const { return contradictions.empty(); }
};

/// Outcome of results keyed by fraction.
Outcome analyse(const std::map<double, bool>& results);

/// The bisection's next fraction from the bracket (survives at lo, falls at hi): the midpoint
/// rounded to the tolerance/2 grid, or nothing when hi - lo <= tolerance (or the rounded midpoint
/// is not strictly inside the bracket).
std::optional<double> bisectionMidpoint(double lo, double hi, double tolerance);

/// The search of one combination: next() says what to run, record() takes its result.
class Search {
 public:
  explicit Search(const SearchSettings& s);  ///< throws like SearchSettings::validate()

  /// The next fraction to run; nothing when the search is over.
  std::optional<double> next() const;
  /// Records one run's result. A fraction is rounded to 1e-9 (the grid's key).
  void record(double fraction, bool survived);
  bool done() const { return !next(); }

  Outcome outcome() const { return analyse(results_); }
  const std::map<double, bool>& results() const { return results_; }
  /// The bisection's bracket (Bisect and Verify; lo == hi == max when max survived).
  double bisectionLo() const { return lo_; }
  double bisectionHi() const { return hi_; }
  /// True once the bisection is over (always true for Scan).
  bool bisectionDone() const;
  /// A rough number of runs still to come (for progress lines).
  int remainingEstimate() const;

 private:
  std::optional<double> nextScan() const;
  std::optional<double> nextVerify() const;
  std::optional<double> nextBisection() const;
  bool tried(double f) const { return results_.count(key(f)) > 0; }
  static double key(double f);

  SearchSettings s_;
  std::map<double, bool> results_;
  bool max_tried_ = false;
  double lo_ = 0, hi_ = 0;
};

}  // namespace walk::sweep
