#include "common/service/validate.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/service/convert.hpp"

namespace walk::service {

namespace {
bool fin(double v) { return std::isfinite(v); }
bool fin(const msg::Vec3& v) { return fin(v.x()) && fin(v.y()) && fin(v.z()); }
}  // namespace

std::string checkComState(const msg::ComState& s) {
  if (!fin(s.time()) || s.time() < 0) return "com_state.time = " + std::to_string(s.time()) + " must be finite and >= 0";
  if (!fin(s.com_position())) return "com_state.com_position is not finite";
  if (!fin(s.com_velocity())) return "com_state.com_velocity is not finite";
  if (!fin(s.com_acceleration())) return "com_state.com_acceleration is not finite";
  if (std::fabs(s.com_position().x()) > 1e3 || std::fabs(s.com_position().y()) > 1e3)
    return "com_state.com_position is out of range (|x|, |y| <= 1000 m)";
  if (std::fabs(s.com_velocity().x()) > 100 || std::fabs(s.com_velocity().y()) > 100)
    return "com_state.com_velocity is out of range (|v| <= 100 m/s)";
  if (std::fabs(s.com_acceleration().x()) > 1e3 || std::fabs(s.com_acceleration().y()) > 1e3)
    return "com_state.com_acceleration is out of range (|a| <= 1000 m/s^2)";
  return "";
}

std::string checkComPlan(const msg::ComPlan& p) {
  if (!fin(p.jerk())) return "com_plan.jerk is not finite";
  if (!fin(p.next_com_position()) || !fin(p.next_com_velocity()) || !fin(p.next_com_acceleration()))
    return "com_plan.next_com state is not finite";
  if (std::fabs(p.jerk().x()) > 1e5 || std::fabs(p.jerk().y()) > 1e5)
    return "com_plan.jerk is out of range (|j| <= 1e5 m/s^3)";
  return "";
}

std::string checkPerturbation(const msg::Perturbation& p) {
  std::ostringstream os;
  if (!fin(p.time())) os << "perturbation.time is not finite";
  else if (p.model() != "impulse" && p.model() != "impactor") os << "perturbation.model = '" << p.model() << "': expected impulse or impactor";
  else if (!fin(p.mass()) || p.mass() < 0 || p.mass() > 500) os << "perturbation.mass = " << p.mass() << " kg out of range [0, 500]";
  else if (!fin(p.impulse()) || p.impulse() < 0 || p.impulse() > 5000) os << "perturbation.impulse = " << p.impulse() << " N s out of range [0, 5000]";
  else if (!fin(p.duration()) || p.duration() < 1e-4 || p.duration() > 1.0) os << "perturbation.duration = " << p.duration() << " s out of range [1e-4, 1]";
  else if (!fin(p.direction())) os << "perturbation.direction is not finite";
  else {
    const double n = std::sqrt(p.direction().x() * p.direction().x() + p.direction().y() * p.direction().y() +
                               p.direction().z() * p.direction().z());
    if (std::fabs(n - 1.0) > 1e-3) os << "perturbation.direction must be a unit vector, its norm is " << n;
  }
  return os.str();
}

std::string checkWalkCommand(const msg::WalkCommand& c) {
  try {
    toWalkParams(c, lipm::WalkParams{}).validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace walk::service
