#include "common/lipm/kinematic_limits.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace walk::lipm {

namespace {
[[noreturn]] void fail(const char* key, double value, const std::string& unit, const std::string& what) {
  std::ostringstream os;
  os << "limits." << key << " = " << value << unit << ' ' << what;
  throw std::invalid_argument(os.str());
}
void finiteIn(const char* key, double v, double lo, double hi, const char* unit) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream os;
    os << "is out of range: expected " << lo << ".." << hi << unit;
    fail(key, v, unit, os.str());
  }
}
}  // namespace

void KinematicLimits::validate() const {
  finiteIn("lateral_min", lateral_min, 0.0, 2.0, " m");
  finiteIn("lateral_max", lateral_max, 0.0, 2.0, " m");
  if (lateral_min > lateral_max) {
    std::ostringstream os;
    os << "is above limits.lateral_max = " << lateral_max << " m: no lateral foot placement is allowed";
    fail("lateral_min", lateral_min, " m", os.str());
  }
  finiteIn("step_forward", step_forward, 0.0, 2.0, " m");
  finiteIn("step_backward", step_backward, 0.0, 2.0, " m");
  finiteIn("single_support_min", single_support_min, 0.05, 10.0, " s");
  finiteIn("single_support_max", single_support_max, 0.05, 10.0, " s");
  if (single_support_min > single_support_max) {
    std::ostringstream os;
    os << "is above limits.single_support_max = " << single_support_max << " s: no step duration is allowed";
    fail("single_support_min", single_support_min, " s", os.str());
  }
  finiteIn("single_support_step", single_support_step, 0.005, 10.0, " s");
  if ((single_support_max - single_support_min) / single_support_step > 1000.0)
    fail("single_support_step", single_support_step, " s",
         "gives more than 1000 candidate durations between single_support_min and single_support_max");
  finiteIn("double_support", double_support, 0.0, 5.0, " s");
}

void KinematicLimits::checkWalk(const WalkParams& w) const {
  validate();
  std::ostringstream os;
  if (w.steps == 0) return;
  if (w.step_width < lateral_min - 1e-12) {
    os << "is above the walk's step_width " << w.step_width << " m: the walk itself breaks the limits";
    fail("lateral_min", lateral_min, " m", os.str());
  }
  if (w.step_width > lateral_max + 1e-12) {
    os << "is below the walk's step_width " << w.step_width << " m: the walk itself breaks the limits";
    fail("lateral_max", lateral_max, " m", os.str());
  }
  if (w.step_length > step_forward + 1e-12) {
    os << "is below the walk's step_length " << w.step_length << " m: the walk itself breaks the limits";
    fail("step_forward", step_forward, " m", os.str());
  }
  if (-w.step_length > step_backward + 1e-12) {
    os << "is below the walk's backward step_length " << w.step_length << " m: the walk itself breaks the limits";
    fail("step_backward", step_backward, " m", os.str());
  }
  if (w.single_support < single_support_min - 1e-9) {
    os << "is above the walk's single_support " << w.single_support << " s: the walk itself breaks the limits";
    fail("single_support_min", single_support_min, " s", os.str());
  }
  if (w.single_support > single_support_max + 1e-9) {
    os << "is below the walk's single_support " << w.single_support << " s: the walk itself breaks the limits";
    fail("single_support_max", single_support_max, " s", os.str());
  }
  if (w.steps > 1 && std::fabs(w.double_support - double_support) > 1e-9) {
    os << "differs from the walk's double_support " << w.double_support
       << " s: timing adaptation keeps every double support at limits.double_support";
    fail("double_support", double_support, " s", os.str());
  }
}

std::vector<double> KinematicLimits::singleSupportGrid() const {
  std::vector<double> g;
  for (int i = 0;; ++i) {
    const double d = single_support_min + i * single_support_step;
    if (d > single_support_max + 1e-9) break;
    g.push_back(std::min(d, single_support_max));
  }
  return g;
}

}  // namespace walk::lipm
