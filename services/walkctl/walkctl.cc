#include "services/walkctl/walkctl.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace walk::walkctl {

namespace {

constexpr double kGravity = 9.81;

void requireRange(const char* field, double v, double lo, double hi, const char* unit) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream os;
    os << field << ": expected a number in [" << lo << ", " << hi << "]" << (*unit ? " " : "") << unit << ", got " << v;
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

walk::msg::WalkCommand makeWalkCommand(const WalkArgs& a, std::uint32_t id) {
  if (a.steps < 1 || a.steps > 1000) {
    throw std::invalid_argument("--steps: expected an integer in [1, 1000], got " + std::to_string(a.steps));
  }
  requireRange("--step-length", a.step_length, -1.0, 1.0, "m");
  requireRange("--step-width", a.step_width, 0.05, 1.0, "m");
  requireRange("--single-support", a.single_support, 0.05, 10.0, "s");
  requireRange("--double-support", a.double_support, 0.0, 10.0, "s");
  requireRange("--start-time", a.start_time, 0.0, 3600.0, "s");
  const double last_touchdown =
      a.start_time + a.steps * a.single_support + (a.steps - 1) * a.double_support;
  requireRange("--end-time", a.end_time, last_touchdown, 3600.0 + last_touchdown, "s (after the last step)");
  if (a.first_stance != "left" && a.first_stance != "right") {
    throw std::invalid_argument("--first-stance: expected left or right, got '" + a.first_stance + "'");
  }
  walk::msg::WalkCommand c;
  c.id(id);
  c.start(true);
  c.steps(a.steps);
  c.step_length(a.step_length);
  c.step_width(a.step_width);
  c.single_support(a.single_support);
  c.double_support(a.double_support);
  c.start_time(a.start_time);
  c.end_time(a.end_time);
  c.first_side(a.first_stance == "left" ? walk::msg::SIDE_LEFT : walk::msg::SIDE_RIGHT);
  return c;
}

walk::msg::WalkCommand makeStopCommand(std::uint32_t id) {
  walk::msg::WalkCommand c;
  c.id(id);
  c.start(false);
  return c;
}

walk::msg::Perturbation makePerturbation(const PushArgs& a, std::uint32_t id) {
  requireRange("--fraction", a.fraction, 1e-6, 2.0, "of the robot mass");
  if (a.dir != 1 && a.dir != -1) {
    throw std::invalid_argument("--dir: expected 1 or -1, got " + std::to_string(a.dir));
  }
  if (a.model != "impulse" && a.model != "impactor") {
    throw std::invalid_argument("--model: expected impulse or impactor, got '" + a.model + "'");
  }
  requireRange("--time", a.time, 0.0, 3600.0, "s");
  requireRange("--robot-mass", a.robot_mass, 1.0, 1000.0, "kg");
  requireRange("--drop-height", a.drop_height, 0.01, 10.0, "m");
  requireRange("--duration", a.duration, 1e-4, 1.0, "s");
  walk::msg::Perturbation p;
  p.id(id);
  p.time(a.time);
  p.body("trunk");
  p.point().x(0.0);
  p.point().y(0.0);
  p.point().z(0.0);
  p.direction().x(0.0);
  p.direction().y(static_cast<double>(a.dir));
  p.direction().z(0.0);
  p.model(a.model);
  p.mass(a.fraction * a.robot_mass);
  p.mass_fraction(a.fraction);
  p.drop_height(a.drop_height);
  p.impulse(p.mass() * std::sqrt(2.0 * kGravity * a.drop_height));
  p.duration(a.duration);
  return p;
}

}  // namespace walk::walkctl
