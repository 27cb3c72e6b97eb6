#include "services/tools/sweep/search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace walk::sweep {

namespace {
constexpr double kEps = 1e-9;

// Grid fractions k * step, k = 1 .. up to `hi` (included when on the grid).
int gridCount(double hi, double step) { return static_cast<int>(std::floor(hi / step + kEps)); }

int halvings(double lo, double hi, double tol) {
  int n = 0;
  for (double w = hi - lo; w > tol + kEps && n < 64; w *= 0.5) ++n;
  return n;
}
}  // namespace

const char* to_string(Mode m) {
  switch (m) {
    case Mode::Bisect: return "bisect";
    case Mode::Scan: return "scan";
    case Mode::Verify: return "verify";
  }
  return "?";
}

void SearchSettings::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("search settings: " + what); };
  if (!(max > 0 && std::isfinite(max))) fail("max must be a positive fraction, got " + std::to_string(max));
  if (!(tolerance > 0 && tolerance < max)) fail("tolerance must be in (0, max), got " + std::to_string(tolerance));
  if (!(step > 0 && step <= max)) fail("step must be in (0, max], got " + std::to_string(step));
  if (beyond < 0) fail("beyond must be >= 0, got " + std::to_string(beyond));
}

Outcome analyse(const std::map<double, bool>& results) {
  Outcome o;
  o.runs = static_cast<int>(results.size());
  bool fell = false;
  for (const auto& [f, survived] : results) {
    if (!fell && !survived) {
      fell = true;
      o.first_fall = f;
    } else if (!fell) {
      o.limit = f;
    } else if (survived) {
      o.contradictions.push_back(f);
    }
  }
  return o;
}

std::optional<double> bisectionMidpoint(double lo, double hi, double tolerance) {
  if (hi - lo <= tolerance + kEps) return std::nullopt;
  const double g = tolerance / 2;
  const double mid = std::round(0.5 * (lo + hi) / g) * g;
  if (mid <= lo + kEps || mid >= hi - kEps) return std::nullopt;
  return mid;
}

Search::Search(const SearchSettings& s) : s_(s), lo_(0), hi_(s.max) { s_.validate(); }

double Search::key(double f) { return std::round(f / kEps) * kEps; }

bool Search::bisectionDone() const {
  if (s_.mode == Mode::Scan) return true;
  return max_tried_ && !bisectionMidpoint(lo_, hi_, s_.tolerance);
}

std::optional<double> Search::nextBisection() const {
  if (!max_tried_) return s_.max;
  return bisectionMidpoint(lo_, hi_, s_.tolerance);
}

std::optional<double> Search::nextScan() const {
  const int n = gridCount(s_.max, s_.step);
  const Outcome o = outcome();
  int above = 0;  // grid fractions tried above the first fall
  if (o.first_fall >= 0)
    for (const auto& r : results_)
      if (r.first > o.first_fall + kEps) ++above;
  if (o.first_fall >= 0 && above >= s_.beyond) return std::nullopt;
  for (int k = 1; k <= n; ++k) {
    const double f = key(k * s_.step);
    if (!tried(f)) return f;
  }
  return std::nullopt;
}

std::optional<double> Search::nextVerify() const {
  if (!bisectionDone()) return nextBisection();
  const int n = gridCount(s_.max, s_.step);
  for (int k = 1; k <= n; ++k) {
    const double f = key(k * s_.step);
    if (f >= lo_ - kEps) break;
    if (!tried(f)) return f;
  }
  return std::nullopt;
}

std::optional<double> Search::next() const {
  switch (s_.mode) {
    case Mode::Bisect: return nextBisection();
    case Mode::Scan: return nextScan();
    case Mode::Verify: return nextVerify();
  }
  return std::nullopt;
}

void Search::record(double fraction, bool survived) {
  const double f = key(fraction);
  if (s_.mode != Mode::Scan && !bisectionDone()) {
    const auto expected = nextBisection();
    if (expected && std::abs(*expected - f) < kEps) {
      if (!max_tried_) {
        max_tried_ = true;
        lo_ = survived ? s_.max : 0.0;
        hi_ = s_.max;
      } else {
        (survived ? lo_ : hi_) = f;
      }
    }
  }
  results_[f] = survived;
}

int Search::remainingEstimate() const {
  if (done()) return 0;
  if (s_.mode == Mode::Scan) {
    const Outcome o = outcome();
    if (o.first_fall < 0) return 1 + s_.beyond;
    int above = 0;
    for (const auto& r : results_)
      if (r.first > o.first_fall + kEps) ++above;
    return std::max(1, s_.beyond - above);
  }
  int n = 0;
  if (!bisectionDone()) n += max_tried_ ? halvings(lo_, hi_, s_.tolerance) : 1 + halvings(0, s_.max, s_.tolerance);
  if (s_.mode == Mode::Verify) {
    int below = 0;
    for (int k = 1; k <= gridCount(s_.max, s_.step); ++k) {
      const double f = key(k * s_.step);
      if (f >= lo_ - kEps) break;
      if (!tried(f)) ++below;
    }
    n += below;
  }
  return std::max(1, n);
}

}  // namespace walk::sweep
