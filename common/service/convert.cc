#include "common/service/convert.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace walk::service {

namespace {
bool fin(double v) { return std::isfinite(v); }
bool fin(const msg::Vec3& v) { return fin(v.x()) && fin(v.y()) && fin(v.z()); }
}  // namespace

msg::Vec3 vec3(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

msg::FootstepPlan toPlanMsg(const lipm::SupportSchedule& s, const lipm::WalkParams& w, std::uint32_t plan_id,
                            std::uint64_t tick) {
  msg::FootstepPlan p;
  p.tick(tick);
  p.plan_id(plan_id);
  p.foot_length(w.foot_length);
  p.foot_width(w.foot_width);
  // A plan built by makeWalk starts with the feet side by side at x = 0.
  p.initial_left(vec3(0.0, 0.5 * w.step_width, 0));
  p.initial_right(vec3(0.0, -0.5 * w.step_width, 0));
  for (const auto& f : s.footsteps()) p.footsteps().push_back(toFootstepMsg(f));
  for (const auto& ph : s.phases()) {
    msg::SupportPhase m;
    m.t_start(ph.t_start);
    m.t_end(ph.t_end);
    m.stance(static_cast<int32_t>(ph.stance));
    m.x_min(ph.bounds.x_min);
    m.x_max(ph.bounds.x_max);
    m.y_min(ph.bounds.y_min);
    m.y_max(ph.bounds.y_max);
    p.phases().push_back(m);
  }
  return p;
}

msg::Footstep toFootstepMsg(const lipm::Footstep& f) {
  msg::Footstep m;
  m.side(f.side == lipm::Stance::Left ? msg::SIDE_LEFT : msg::SIDE_RIGHT);
  m.position(vec3(f.x, f.y, 0));
  m.yaw(f.yaw);
  m.liftoff_time(f.liftoff_time);
  m.touchdown_time(f.touchdown_time);
  return m;
}

lipm::Footstep toLipmFootstep(const msg::Footstep& f) {
  return lipm::Footstep{f.side() == msg::SIDE_LEFT ? lipm::Stance::Left : lipm::Stance::Right,
                        f.position().x(), f.position().y(), f.yaw(), f.liftoff_time(), f.touchdown_time()};
}

lipm::SupportSchedule toSchedule(const msg::FootstepPlan& p) {
  std::vector<lipm::SupportPhase> phases;
  for (const auto& m : p.phases()) {
    if (m.stance() < 0 || m.stance() > 2)
      throw std::invalid_argument("footstep plan " + std::to_string(p.plan_id()) + ": stance " +
                                  std::to_string(m.stance()) + " must be 0 (left), 1 (right) or 2 (double)");
    phases.push_back(lipm::SupportPhase{m.t_start(), m.t_end(), static_cast<lipm::Stance>(m.stance()),
                                        lipm::Box{m.x_min(), m.x_max(), m.y_min(), m.y_max()}});
  }
  std::vector<lipm::Footstep> steps;
  for (const auto& f : p.footsteps()) {
    if (!fin(f.position()) || !fin(f.liftoff_time()) || !fin(f.touchdown_time()) ||
        f.touchdown_time() <= f.liftoff_time())
      throw std::invalid_argument("footstep plan " + std::to_string(p.plan_id()) +
                                  ": a footstep has non-finite values or touches down before lifting off");
    steps.push_back(toLipmFootstep(f));
  }
  const std::string err = lipm::SupportSchedule::check(phases);
  if (!err.empty()) throw std::invalid_argument("footstep plan " + std::to_string(p.plan_id()) + ": " + err);
  return lipm::SupportSchedule(std::move(phases), std::move(steps));
}

lipm::WalkParams toWalkParams(const msg::WalkCommand& c, const lipm::WalkParams& base) {
  lipm::WalkParams w = base;
  w.steps = c.steps();
  w.step_length = c.step_length();
  w.step_width = c.step_width();
  w.single_support = c.single_support();
  w.double_support = c.double_support();
  w.start_time = c.start_time();
  w.end_time = c.end_time();
  w.first_stance = c.first_side() == msg::SIDE_LEFT ? lipm::Stance::Left : lipm::Stance::Right;
  return w;
}

msg::WalkCommand toWalkCommand(const lipm::WalkParams& w, std::uint32_t id) {
  msg::WalkCommand c;
  c.id(id);
  c.start(true);
  c.steps(w.steps);
  c.step_length(w.step_length);
  c.step_width(w.step_width);
  c.single_support(w.single_support);
  c.double_support(w.double_support);
  c.start_time(w.start_time);
  c.end_time(w.end_time);
  c.first_side(w.first_stance == lipm::Stance::Left ? msg::SIDE_LEFT : msg::SIDE_RIGHT);
  return c;
}

Eigen::Vector3d toEigen(const msg::Vec3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

AxisStates toLipmStates(const msg::ComState& s) {
  return AxisStates{lipm::State(s.com_position().x(), s.com_velocity().x(), s.com_acceleration().x()),
                    lipm::State(s.com_position().y(), s.com_velocity().y(), s.com_acceleration().y())};
}

AxisStates toLipmStates(const msg::HorizonSample& h) {
  return AxisStates{lipm::State(h.com_position().x(), h.com_velocity().x(), h.com_acceleration().x()),
                    lipm::State(h.com_position().y(), h.com_velocity().y(), h.com_acceleration().y())};
}

AxisStates toLipmStates(const msg::GroundTruth& g) {
  return AxisStates{lipm::State(g.com_position().x(), g.com_velocity().x(), 0.0),
                    lipm::State(g.com_position().y(), g.com_velocity().y(), 0.0)};
}

}  // namespace walk::service
