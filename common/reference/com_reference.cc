#include "common/reference/com_reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace walk::reference {

namespace {

lipm::State axisState(const HorizonSample& h, int a) {
  return lipm::State(h.position(a), h.velocity(a), h.acceleration(a));
}

}  // namespace

const char* to_string(ReferenceMode m) {
  switch (m) {
    case ReferenceMode::kNoPlan: return "no plan";
    case ReferenceMode::kTracking: return "tracking";
    case ReferenceMode::kPlanLate: return "plan late";
    case ReferenceMode::kFallback: return "fallback";
    case ReferenceMode::kResting: return "resting";
  }
  return "?";
}

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::kNone: return "none";
    case Outcome::kStarted: return "started";
    case Outcome::kPlanTaken: return "plan taken";
    case Outcome::kLateEntered: return "late";
    case Outcome::kFallbackEntered: return "fallback entered";
    case Outcome::kFallbackEnded: return "fallback ended";
    case Outcome::kPlanIgnored: return "plan ignored";
  }
  return "?";
}

std::size_t horizonInterval(const std::vector<HorizonSample>& h, double t) {
  std::size_t i = 0;
  while (i + 2 < h.size() && h[i + 1].t <= t + 1e-9) ++i;
  return i;
}

Eigen::Vector2d intervalJerk(const std::vector<HorizonSample>& h, std::size_t i) {
  const double span = h[i + 1].t - h[i].t;
  if (span <= 1e-9) return Eigen::Vector2d::Zero();
  return (h[i + 1].acceleration.head<2>() - h[i].acceleration.head<2>()) / span;
}

Eigen::Vector2d planJerkAt(const ComPlan& p, double t) {
  if (p.horizon.size() < 3) return p.jerk;
  const std::size_t i = horizonInterval(p.horizon, t);
  if (i == 0 || p.horizon[i + 1].t - p.horizon[i].t <= 1e-9) return p.jerk;
  return intervalJerk(p.horizon, i);
}

void horizonStateAt(const std::vector<HorizonSample>& h, double t, lipm::State& x, lipm::State& y) {
  const std::size_t i = horizonInterval(h, t);
  const Eigen::Vector2d j = intervalJerk(h, i);
  const double s = std::min(t, h.back().t) - h[i].t;
  x = lipm::integrate(axisState(h[i], 0), j.x(), s);
  y = lipm::integrate(axisState(h[i], 1), j.y(), s);
}

void ReferenceParams::validate() const {
  if (!(dt > 0.0 && dt <= 1.0)) throw std::invalid_argument("reference.dt must be in (0, 1] s, got " + std::to_string(dt));
  if (!(blend >= 0.0 && blend <= 1.0))
    throw std::invalid_argument("reference.blend must be in [0, 1], got " + std::to_string(blend));
  if (!(velocity_blend >= 0.0 && velocity_blend <= 1.0))
    throw std::invalid_argument("reference.velocity_blend must be in [0, 1], got " + std::to_string(velocity_blend));
  if (velocity_blend_ticks < 1)
    throw std::invalid_argument("reference.velocity_blend_ticks must be >= 1, got " + std::to_string(velocity_blend_ticks));
  if (!(rest_omega > 0.0 && std::isfinite(rest_omega)))
    throw std::invalid_argument("reference.rest_omega must be finite and > 0 rad/s, got " + std::to_string(rest_omega));
  if (!(offset_time > 0.0 && std::isfinite(offset_time)))
    throw std::invalid_argument("reference.offset_time must be finite and > 0 s, got " + std::to_string(offset_time));
}

ComReferenceGenerator::ComReferenceGenerator(const ReferenceParams& params) : params_(params) { params_.validate(); }

Outcome ComReferenceGenerator::update(ReferenceState& s, const Event& e) const {
  using M = ReferenceMode;
  switch (e.kind) {
    case Event::Kind::kTick:
      if (s.mode == M::kNoPlan) return Outcome::kNone;
      // kFallback -> kResting happens inside, on the first tick past the horizon played.
      while (s.tick < e.tick) advanceOneTick(s);
      return Outcome::kNone;
    case Event::Kind::kPlan:
      switch (s.mode) {
        case M::kNoPlan:
          takePlan(s, *e.plan, 1.0);
          s.tick = e.tick;
          s.mode = M::kTracking;
          return Outcome::kStarted;
        case M::kTracking:
        case M::kPlanLate:
          takePlan(s, *e.plan, params_.blend);
          s.tick = e.tick;
          s.mode = M::kTracking;
          return Outcome::kPlanTaken;
        case M::kFallback:
        case M::kResting:
          if (s.steps_cancelled) return Outcome::kPlanIgnored;
          takePlan(s, *e.plan, params_.blend);
          s.tick = e.tick;
          s.mode = M::kTracking;
          return Outcome::kFallbackEnded;
      }
      return Outcome::kNone;
    case Event::Kind::kLate:
      if (s.mode != M::kTracking) return Outcome::kNone;
      s.mode = M::kPlanLate;
      s.late_tick = e.tick;
      ++s.late_plans;
      return Outcome::kLateEntered;
    case Event::Kind::kLost:
      if (s.mode != M::kTracking && s.mode != M::kPlanLate) return Outcome::kNone;
      enterFallback(s, e.support);
      s.mode = M::kFallback;
      return Outcome::kFallbackEntered;
  }
  return Outcome::kNone;
}

void ComReferenceGenerator::takePlan(ReferenceState& s, const ComPlan& p, double blend) const {
  const HorizonSample& h = p.horizon[0];
  s.x += blend * (axisState(h, 0) - s.x);
  s.y += blend * (axisState(h, 1) - s.y);
  s.velocity_ticks = 0;
  if (blend < 1.0 && params_.velocity_blend > 0.0) {
    const double n = params_.velocity_blend_ticks;
    s.velocity_step = params_.velocity_blend / n *
                      Eigen::Vector2d(axisState(h, 0)(1) - s.x(1), axisState(h, 1)(1) - s.y(1));
    s.velocity_ticks = params_.velocity_blend_ticks;
  }
  s.z = h.position.z();
  s.plan = p;
}

void ComReferenceGenerator::enterFallback(ReferenceState& s, const FallbackSupport& support) const {
  ++s.fallbacks;
  s.steps_cancelled = s.steps_cancelled || support.cancels_steps;
  s.rest_goal = support.rest_goal;
  s.fallback_t0 = static_cast<double>(s.tick) * params_.dt;
  const auto& h = s.plan.horizon;
  s.play_end = std::min(h.back().t, support.first_cancelled_liftoff);
  // The reference's offset from the horizon now, which the played horizon carries and lets decay.
  s.offset.setZero();
  if (h.size() >= 2) {
    lipm::State hx, hy;
    horizonStateAt(h, s.fallback_t0, hx, hy);
    s.offset << s.x(0) - hx(0), s.x(1) - hx(1), s.y(0) - hy(0), s.y(1) - hy(1);
  }
}

void ComReferenceGenerator::advanceOneTick(ReferenceState& s) const {
  const double dt = params_.dt;
  const double t = static_cast<double>(s.tick) * dt;
  ++s.tick;
  if (s.mode == ReferenceMode::kTracking || s.mode == ReferenceMode::kPlanLate) {
    const Eigen::Vector2d j = planJerkAt(s.plan, t);
    s.x = lipm::integrate(s.x, j.x(), dt);
    s.y = lipm::integrate(s.y, j.y(), dt);
    if (s.velocity_ticks > 0) {
      // velocity_blend's part of this tick, as a constant acceleration over it.
      s.x(0) += 0.5 * dt * s.velocity_step.x();
      s.y(0) += 0.5 * dt * s.velocity_step.y();
      s.x(1) += s.velocity_step.x();
      s.y(1) += s.velocity_step.y();
      --s.velocity_ticks;
    }
    return;
  }
  const auto& h = s.plan.horizon;
  if (s.mode == ReferenceMode::kFallback && (t >= s.play_end || h.size() < 2)) s.mode = ReferenceMode::kResting;
  if (s.mode == ReferenceMode::kFallback) {
    // The horizon's own state at t + dt plus the offset at the fallback, decaying critically
    // damped (d + (d' + k d) tau) e^(-k tau), k = 1 / offset_time: played open loop, an offset in
    // velocity or acceleration would otherwise grow for the rest of the horizon.
    lipm::State hx, hy;
    horizonStateAt(h, t + dt, hx, hy);
    const double k = 1.0 / params_.offset_time, tau = t + dt - s.fallback_t0, e = std::exp(-k * tau);
    for (int a = 0; a < 2; ++a) {
      const double d = s.offset(a, 0), dv = s.offset(a, 1);
      const lipm::State off((d + (dv + k * d) * tau) * e, (dv - k * (dv + k * d) * tau) * e,
                            (-2.0 * k * dv - k * k * d + k * k * (dv + k * d) * tau) * e);
      (a == 0 ? s.x : s.y) = (a == 0 ? hx : hy) + off;
    }
    return;
  }
  // kResting: c'' = -w^2 (c - goal) - 2 w c', semi-implicit Euler.
  const double w = params_.rest_omega;
  for (int a = 0; a < 2; ++a) {
    lipm::State& r = a == 0 ? s.x : s.y;
    const double acc = -w * w * (r(0) - s.rest_goal(a)) - 2.0 * w * r(1);
    r(1) += acc * dt;
    r(0) += r(1) * dt;
    r(2) = acc;
  }
}

}  // namespace walk::reference
