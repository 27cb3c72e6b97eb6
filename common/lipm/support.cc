#include "common/lipm/support.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace walk::lipm {

const char* to_string(Stance s) {
  switch (s) {
    case Stance::Left: return "left";
    case Stance::Right: return "right";
    case Stance::Double: return "double";
  }
  return "unknown";
}

Box Box::inset(double d) const {
  Box b;
  auto shrink = [d](double lo, double hi, double& olo, double& ohi) {
    if (hi - lo >= 2.0 * d) {
      olo = lo + d;
      ohi = hi - d;
    } else {
      olo = ohi = 0.5 * (lo + hi);
    }
  };
  shrink(x_min, x_max, b.x_min, b.x_max);
  shrink(y_min, y_max, b.y_min, b.y_max);
  return b;
}

Box Box::intersect(const Box& o) const {
  Box b{std::max(x_min, o.x_min), std::min(x_max, o.x_max), std::max(y_min, o.y_min), std::min(y_max, o.y_max)};
  // Disjoint supports cannot happen between consecutive phases of a valid plan; keep the result
  // well formed anyway by collapsing to the midpoint.
  if (b.x_min > b.x_max) b.x_min = b.x_max = 0.5 * (b.x_min + b.x_max);
  if (b.y_min > b.y_max) b.y_min = b.y_max = 0.5 * (b.y_min + b.y_max);
  return b;
}

Box footBox(double x, double y, double length, double width) {
  return Box{x - 0.5 * length, x + 0.5 * length, y - 0.5 * width, y + 0.5 * width};
}

namespace {
void require(bool ok, const std::string& field, double value, const std::string& range) {
  if (!ok) {
    std::ostringstream os;
    os << "walk." << field << " = " << value << " is out of range: expected " << range;
    throw std::invalid_argument(os.str());
  }
}
}  // namespace

void WalkParams::validate() const {
  require(steps >= 0 && steps <= 1000, "steps", steps, "0..1000");
  require(std::isfinite(step_length) && std::fabs(step_length) <= 0.6, "step_length", step_length,
          "-0.6..0.6 m");
  require(std::isfinite(foot_width) && foot_width > 0.0 && foot_width <= 0.5, "foot_width", foot_width, "(0, 0.5] m");
  require(std::isfinite(foot_length) && foot_length > 0.0 && foot_length <= 0.6, "foot_length", foot_length,
          "(0, 0.6] m");
  require(std::isfinite(step_width) && step_width >= foot_width && step_width <= 0.6, "step_width", step_width,
          "[foot_width, 0.6] m (feet must not overlap)");
  require(std::isfinite(single_support) && single_support >= 0.1 && single_support <= 5.0, "single_support",
          single_support, "0.1..5 s");
  require(std::isfinite(double_support) && double_support >= 0.0 && double_support <= 5.0, "double_support",
          double_support, "0..5 s");
  require(std::isfinite(start_time) && start_time >= 0.0, "start_time", start_time, ">= 0 s");
  const double walk_end = start_time + steps * single_support + std::max(0, steps - 1) * double_support;
  require(std::isfinite(end_time) && end_time >= walk_end, "end_time", end_time,
          ">= end of the last step (" + std::to_string(walk_end) + " s)");
  require(first_stance != Stance::Double, "first_stance", static_cast<int>(first_stance), "left or right");
}

SupportSchedule::SupportSchedule(std::vector<SupportPhase> phases, std::vector<Footstep> steps)
    : phases_(std::move(phases)), steps_(std::move(steps)) {
  const std::string err = check(phases_);
  if (!err.empty()) throw std::invalid_argument(err);
}

std::string SupportSchedule::check(const std::vector<SupportPhase>& phases) {
  if (phases.empty()) return "support schedule is empty: expected at least one phase";
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const auto& p = phases[i];
    std::ostringstream os;
    os << "support phase " << i << " [" << p.t_start << ", " << p.t_end << ") s: ";
    if (!std::isfinite(p.t_start) || !std::isfinite(p.t_end) || !(p.t_end > p.t_start))
      return os.str() + "times must be finite with t_end > t_start";
    const Box& b = p.bounds;
    if (!std::isfinite(b.x_min) || !std::isfinite(b.x_max) || !std::isfinite(b.y_min) || !std::isfinite(b.y_max))
      return os.str() + "bounds must be finite";
    if (b.x_min > b.x_max || b.y_min > b.y_max) {
      os << "lower bound above upper (x " << b.x_min << ".." << b.x_max << ", y " << b.y_min << ".." << b.y_max
         << ")";
      return os.str();
    }
    if (i > 0 && std::fabs(p.t_start - phases[i - 1].t_end) > 1e-9) {
      os << "must start where phase " << (i - 1) << " ends (" << phases[i - 1].t_end << " s): phases out of order, "
         << "overlapping or with a gap";
      return os.str();
    }
  }
  return "";
}

int SupportSchedule::phaseAt(double t) const {
  // Few phases (tens): a binary search on t_end keeps this O(log n) and allocation-free.
  const auto it = std::upper_bound(phases_.begin(), phases_.end(), t,
                                   [](double v, const SupportPhase& p) { return v < p.t_end; });
  if (it == phases_.end()) return static_cast<int>(phases_.size()) - 1;
  return static_cast<int>(it - phases_.begin());
}

Box SupportSchedule::sampleBounds(double t, double tol) const {
  const int i = phaseAt(t);
  const auto& ph = phases_[static_cast<std::size_t>(i)];
  Box b = ph.bounds;
  if (i > 0 && std::fabs(t - ph.t_start) <= tol) b = b.intersect(phases_[static_cast<std::size_t>(i - 1)].bounds);
  if (i + 1 < static_cast<int>(phases_.size()) && std::fabs(t - ph.t_end) <= tol)
    b = b.intersect(phases_[static_cast<std::size_t>(i + 1)].bounds);
  return b;
}

SupportSchedule makeWalk(const WalkParams& w) {
  w.validate();
  const double L = w.foot_length, W = w.foot_width;
  double left_x = 0.0, right_x = 0.0;
  const double left_y = 0.5 * w.step_width, right_y = -0.5 * w.step_width;
  auto dsBox = [&]() {
    Box a = footBox(left_x, left_y, L, W), b = footBox(right_x, right_y, L, W);
    return Box{std::min(a.x_min, b.x_min), std::max(a.x_max, b.x_max), std::min(a.y_min, b.y_min),
               std::max(a.y_max, b.y_max)};
  };
  std::vector<SupportPhase> ph;
  std::vector<Footstep> steps;
  double t = 0.0;
  if (w.start_time > 0.0) ph.push_back({0.0, w.start_time, Stance::Double, dsBox()});
  t = w.start_time;
  Stance stance = w.first_stance;
  double last_x = 0.0;  // x of the most recent footprint
  for (int k = 0; k < w.steps; ++k) {
    const bool last = (k == w.steps - 1);
    const Box stance_box = stance == Stance::Right ? footBox(right_x, right_y, L, W) : footBox(left_x, left_y, L, W);
    ph.push_back({t, t + w.single_support, stance, stance_box});
    Footstep fs;
    fs.side = stance == Stance::Right ? Stance::Left : Stance::Right;
    fs.liftoff_time = t;
    fs.touchdown_time = t + w.single_support;
    const double nx = last ? last_x : last_x + w.step_length;
    fs.x = nx;
    fs.y = fs.side == Stance::Left ? left_y : right_y;
    (fs.side == Stance::Left ? left_x : right_x) = nx;
    last_x = nx;
    steps.push_back(fs);
    t += w.single_support;
    const double ds_end = last ? w.end_time : t + w.double_support;
    if (ds_end > t + 1e-12) ph.push_back({t, ds_end, Stance::Double, dsBox()});
    t = ds_end;
    stance = stance == Stance::Right ? Stance::Left : Stance::Right;
  }
  if (w.steps == 0 && w.end_time > t) {
    if (!ph.empty())
      ph.back().t_end = w.end_time;
    else
      ph.push_back({0.0, w.end_time, Stance::Double, dsBox()});
  }
  return SupportSchedule(std::move(ph), std::move(steps));
}

SupportSchedule scheduleFromFootsteps(const std::array<double, 2>& left, const std::array<double, 2>& right,
                                      const std::vector<Footstep>& steps, double foot_length, double foot_width,
                                      double end_time) {
  std::array<double, 2> feet[2] = {left, right};
  const auto box = [&](int i) { return footBox(feet[i][0], feet[i][1], foot_length, foot_width); };
  const auto both = [&] {
    const Box a = box(0), b = box(1);
    return Box{std::min(a.x_min, b.x_min), std::max(a.x_max, b.x_max), std::min(a.y_min, b.y_min),
               std::max(a.y_max, b.y_max)};
  };
  std::vector<SupportPhase> ph;
  double t = 0.0;
  for (const Footstep& f : steps) {
    if (f.liftoff_time < t - 1e-9 || !(f.touchdown_time > f.liftoff_time))
      throw std::invalid_argument("scheduleFromFootsteps: a step lifts off at " + std::to_string(f.liftoff_time) +
                                  " s, before the previous phase ends (" + std::to_string(t) + " s)");
    if (f.liftoff_time > t + 1e-12) ph.push_back({t, f.liftoff_time, Stance::Double, both()});
    const int swing = f.side == Stance::Left ? 0 : 1;
    ph.push_back({f.liftoff_time, f.touchdown_time, swing == 0 ? Stance::Right : Stance::Left, box(1 - swing)});
    feet[swing] = {f.x, f.y};
    t = f.touchdown_time;
  }
  ph.push_back({t, std::max(end_time, t + 1.0), Stance::Double, both()});
  return SupportSchedule(std::move(ph), steps);
}

}  // namespace walk::lipm
