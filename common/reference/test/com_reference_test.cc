// The CoM reference generator without DDS: its motion against closed forms of the cart-table
// model (the cubic of eq. (3) written out here, a critically damped motion's solution), its
// horizon lookup against horizons built from known jerks, and every mode transition.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "common/reference/com_reference.hpp"

namespace walk::reference {
namespace {

constexpr double kDt = 0.001;

// c, c', c'' after `t` seconds of constant jerk j from (c0, v0, a0): eq. (3) in closed form.
struct Cubic {
  double c0, v0, a0, j;
  double c(double t) const { return c0 + v0 * t + a0 * t * t / 2 + j * t * t * t / 6; }
  double v(double t) const { return v0 + a0 * t + j * t * t / 2; }
  double a(double t) const { return a0 + j * t; }
};

HorizonSample sample(double t, const Cubic& x, const Cubic& y, double s, double z = 0.8) {
  HorizonSample h;
  h.t = t;
  h.position = Eigen::Vector3d(x.c(s), y.c(s), z);
  h.velocity = Eigen::Vector3d(x.v(s), y.v(s), 0);
  h.acceleration = Eigen::Vector3d(x.a(s), y.a(s), 0);
  return h;
}

// A plan at `t0` whose horizon is made piecewise of known jerks (x, y) over `spans`, written with
// the closed form from each sample to the next. The plan's own jerk is the first interval's.
ComPlan planFromJerks(double t0, const std::vector<std::array<double, 2>>& jerks, const std::vector<double>& spans,
                      double c0x = 0.01, double c0y = -0.02, double z = 0.8) {
  ComPlan p;
  p.jerk = Eigen::Vector2d(jerks[0][0], jerks[0][1]);
  Cubic x{c0x, 0.3, -0.5, 0}, y{c0y, 0.1, 1.2, 0};
  double t = t0;
  p.horizon.push_back(sample(t, x, y, 0, z));
  for (std::size_t i = 0; i < spans.size(); ++i) {
    x.j = jerks[i][0];
    y.j = jerks[i][1];
    const double s = spans[i];
    t += s;
    p.horizon.push_back(sample(t, x, y, s, z));
    x = Cubic{x.c(s), x.v(s), x.a(s), 0};
    y = Cubic{y.c(s), y.v(s), y.a(s), 0};
  }
  return p;
}

ComReferenceGenerator generator(double blend = 0.0) {
  ReferenceParams p;
  p.dt = kDt;
  p.blend = blend;
  return ComReferenceGenerator(p);
}

TEST(WbcReferenceGenerator, ModeNamesAreDistinct) {
  const ReferenceMode all[] = {ReferenceMode::kNoPlan, ReferenceMode::kTracking, ReferenceMode::kPlanLate,
                               ReferenceMode::kFallback, ReferenceMode::kResting};
  for (const auto a : all)
    for (const auto b : all)
      if (a != b) {
        EXPECT_NE(std::string(to_string(a)), std::string(to_string(b)));
      }
  EXPECT_EQ(std::string(to_string(ReferenceMode::kPlanLate)), "plan late");
}

TEST(WbcReferenceGenerator, RejectsBadParameters) {
  ReferenceParams p;
  p.blend = 1.5;
  EXPECT_THROW(ComReferenceGenerator{p}, std::invalid_argument);
  p = ReferenceParams();
  p.rest_omega = 0.0;
  EXPECT_THROW(ComReferenceGenerator{p}, std::invalid_argument);
  p = ReferenceParams();
  p.dt = -1e-3;
  EXPECT_THROW(ComReferenceGenerator{p}, std::invalid_argument);
  p = ReferenceParams();
  p.velocity_blend = -0.1;
  EXPECT_THROW(ComReferenceGenerator{p}, std::invalid_argument);
  p = ReferenceParams();
  p.velocity_blend_ticks = 0;
  EXPECT_THROW(ComReferenceGenerator{p}, std::invalid_argument);
}

// The first plan starts the reference at its horizon[0]; between plans the reference is the
// cubic of the plan's jerk from there, tick by tick.
TEST(WbcReferenceGenerator, TrackingIntegratesThePlansJerk) {
  const auto g = generator();
  const ComPlan p = planFromJerks(0.1, {{3.0, -7.0}, {3.0, -7.0}}, {0.005, 0.005});
  ReferenceState s;
  EXPECT_EQ(g.update(s, Event::advanceTo(100)), Outcome::kNone);
  EXPECT_EQ(s.mode, ReferenceMode::kNoPlan);
  EXPECT_EQ(g.update(s, Event::planAt(100, p)), Outcome::kStarted);
  EXPECT_EQ(s.mode, ReferenceMode::kTracking);
  EXPECT_DOUBLE_EQ(s.z, 0.8);
  const Cubic x{0.01, 0.3, -0.5, 3.0}, y{-0.02, 0.1, 1.2, -7.0};
  for (int i = 1; i <= 5; ++i) {
    g.update(s, Event::advanceTo(100 + i));
    EXPECT_EQ(s.tick, 100u + i);
    const double t = i * kDt;
    EXPECT_NEAR(s.x(0), x.c(t), 1e-13) << i;
    EXPECT_NEAR(s.x(1), x.v(t), 1e-13) << i;
    EXPECT_NEAR(s.x(2), x.a(t), 1e-13) << i;
    EXPECT_NEAR(s.y(0), y.c(t), 1e-13) << i;
    EXPECT_NEAR(s.y(1), y.v(t), 1e-13) << i;
    EXPECT_NEAR(s.y(2), y.a(t), 1e-13) << i;
  }
}

// On a later plan the reference restarts from r + blend (horizon[0] - r): blend 0 keeps the
// controller's own state, 1 takes the plan's, 0.25 a quarter of the way.
TEST(WbcReferenceGenerator, LaterPlansBlendIntoTheReference) {
  for (const double b : {0.0, 0.25, 1.0}) {
    const auto g = generator(b);
    ReferenceState s;
    g.update(s, Event::planAt(0, planFromJerks(0.0, {{1.0, 2.0}}, {0.005})));
    g.update(s, Event::advanceTo(5));
    const lipm::State before = s.x;
    const ComPlan q = planFromJerks(0.005, {{-4.0, 0.5}}, {0.005}, 0.2, 0.1, 0.75);
    EXPECT_EQ(g.update(s, Event::planAt(5, q)), Outcome::kPlanTaken);
    const lipm::State h0(0.2, 0.3, -0.5);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.x(i), (1 - b) * before(i) + b * h0(i), 1e-15) << b;
    EXPECT_DOUBLE_EQ(s.z, 0.75);
    EXPECT_EQ(s.plan.jerk.x(), -4.0);
  }
}

// velocity_blend adds that fraction of the velocity's difference from horizon[0]'s (after blend),
// in equal parts over velocity_blend_ticks ticks: nothing at the plan, all of it 5 ticks later, the
// acceleration untouched (walk-wbc's adaptive default).
TEST(WbcReferenceGenerator, VelocityBlendAddsTheVelocityOverTheNextTicks) {
  for (const double b : {0.0, 0.25}) {
    ReferenceState s[2];
    lipm::State at_plan[2][2];
    for (int k = 0; k < 2; ++k) {
      ReferenceParams p;
      p.dt = kDt;
      p.blend = b;
      p.velocity_blend = k == 0 ? 0.0 : 0.05;
      const ComReferenceGenerator g(p);
      g.update(s[k], Event::planAt(0, planFromJerks(0.0, {{1.0, 2.0}}, {0.005})));
      g.update(s[k], Event::advanceTo(5));
      const ComPlan q = planFromJerks(0.005, {{-4.0, 0.5}}, {0.005}, 0.2, 0.1, 0.75);
      EXPECT_EQ(g.update(s[k], Event::planAt(5, q)), Outcome::kPlanTaken);
      at_plan[k][0] = s[k].x;
      at_plan[k][1] = s[k].y;
      g.update(s[k], Event::advanceTo(12));
    }
    for (int i = 0; i < 3; ++i) EXPECT_EQ(at_plan[1][0](i), at_plan[0][0](i)) << b;
    const double dvx = 0.05 * (0.3 - at_plan[0][0](1)), dvy = 0.05 * (s[0].plan.horizon[0].velocity.y() - at_plan[0][1](1));
    EXPECT_NEAR(s[1].x(1) - s[0].x(1), dvx, 1e-15) << b;
    EXPECT_NEAR(s[1].y(1) - s[0].y(1), dvy, 1e-15) << b;
    EXPECT_EQ(s[1].x(2), s[0].x(2)) << b;
    // Position: dv/5 per tick as a constant acceleration: dv (7 - 2.5) ms after 5 ticks of 7.
    EXPECT_NEAR(s[1].x(0) - s[0].x(0), dvx * 0.0045, 1e-15) << b;
  }
}

TEST(WbcReferenceGenerator, HorizonLookupFindsTheIntervalAndItsJerk) {
  const std::vector<std::array<double, 2>> jerks = {{3.0, -7.0}, {-2.0, 4.0}, {5.0, 1.5}, {-1.0, -3.0}};
  const ComPlan p = planFromJerks(0.1, jerks, {0.005, 0.010, 0.010, 0.010});
  const std::pair<double, std::size_t> at[] = {{0.0, 0},   {0.1, 0},    {0.1049, 0}, {0.105, 1}, {0.105 - 1e-10, 1},
                                               {0.1149, 1}, {0.115, 2}, {0.131, 3},  {0.2, 3}};
  for (const auto& [t, i] : at) {
    EXPECT_EQ(horizonInterval(p.horizon, t), i) << t;
    const Eigen::Vector2d j = intervalJerk(p.horizon, i);
    EXPECT_NEAR(j.x(), jerks[i][0], 1e-6) << t;
    EXPECT_NEAR(j.y(), jerks[i][1], 1e-6) << t;
  }
  // The plan's own jerk, exactly, over its first interval and before.
  for (const double t : {0.09, 0.1, 0.102, 0.1049}) {
    EXPECT_EQ(planJerkAt(p, t).x(), 3.0) << t;
    EXPECT_EQ(planJerkAt(p, t).y(), -7.0) << t;
  }
  EXPECT_NEAR(planJerkAt(p, 0.12).x(), 5.0, 1e-6);
  // The horizon's state between samples is the cubic of its interval.
  lipm::State x, y;
  horizonStateAt(p.horizon, 0.108, x, y);
  const auto& h1 = p.horizon[1];
  const Cubic cx{h1.position.x(), h1.velocity.x(), h1.acceleration.x(), -2.0};
  EXPECT_NEAR(x(0), cx.c(0.003), 1e-12);
  EXPECT_NEAR(x(1), cx.v(0.003), 1e-10);
  EXPECT_EQ(horizonInterval({}, 1.0), 0u);
}

// A late plan goes on with its horizon's jerks (kPlanLate): played tick by tick from horizon[0]
// the reference passes through every sample of the horizon.
TEST(WbcReferenceGenerator, LatePlanFollowsItsHorizon) {
  const auto g = generator();
  const ComPlan p = planFromJerks(0.1, {{3.0, -7.0}, {-2.0, 4.0}, {5.0, 1.5}, {-1.0, -3.0}}, {0.005, 0.01, 0.01, 0.01});
  ReferenceState s;
  g.update(s, Event::planAt(100, p));
  g.update(s, Event::advanceTo(105));
  EXPECT_EQ(g.update(s, Event::lateAt(105)), Outcome::kLateEntered);
  EXPECT_EQ(s.mode, ReferenceMode::kPlanLate);
  EXPECT_EQ(s.late_tick, 105u);
  EXPECT_EQ(s.late_plans, 1u);
  EXPECT_EQ(g.update(s, Event::lateAt(110)), Outcome::kNone);
  EXPECT_EQ(s.late_plans, 1u);
  for (std::uint64_t k = 106; k <= 135; ++k) {
    g.update(s, Event::advanceTo(k));
    for (const auto& h : p.horizon)
      if (std::fabs(h.t - k * kDt) < 1e-9) {
        EXPECT_NEAR(s.x(0), h.position.x(), 1e-9) << h.t;
        EXPECT_NEAR(s.y(1), h.velocity.y(), 1e-9) << h.t;
        EXPECT_NEAR(s.x(2), h.acceleration.x(), 1e-9) << h.t;
      }
  }
  EXPECT_EQ(g.update(s, Event::planAt(135, planFromJerks(0.135, {{0, 0}}, {0.005}))), Outcome::kPlanTaken);
  EXPECT_EQ(s.mode, ReferenceMode::kTracking);
}

// The fallback: the reference is the last horizon played (plus its offset from it at the
// fallback, decaying critically damped over offset_time), until the lift-off of the first
// cancelled step; then it comes to rest over the goal like c'' = -w^2 (c - g) - 2 w c'.
TEST(WbcReferenceGenerator, FallbackPlaysTheHorizonThenComesToRest) {
  const auto g = generator();
  const std::vector<std::array<double, 2>> jerks = {{3.0, -7.0}, {-2.0, 4.0}, {5.0, 1.5}, {-1.0, -3.0}};
  const ComPlan p = planFromJerks(0.0, jerks, {0.005, 0.1, 0.1, 0.1});
  ReferenceState s;
  g.update(s, Event::planAt(0, p));
  g.update(s, Event::advanceTo(5));
  // An offset of 2 mm and 1 cm/s from the horizon at the fallback.
  s.x(0) += 0.002;
  s.x(1) += 0.01;
  FallbackSupport sup;
  sup.first_cancelled_liftoff = 0.2;
  sup.rest_goal = Eigen::Vector2d(0.3, -0.05);
  sup.cancels_steps = true;
  EXPECT_EQ(g.update(s, Event::lostAt(5, sup)), Outcome::kFallbackEntered);
  EXPECT_EQ(s.mode, ReferenceMode::kFallback);
  EXPECT_EQ(s.fallbacks, 1u);
  EXPECT_DOUBLE_EQ(s.play_end, 0.2);
  EXPECT_EQ(g.update(s, Event::lostAt(5, sup)), Outcome::kNone);
  EXPECT_EQ(s.fallbacks, 1u);
  const double k = 1.0 / 0.3;
  for (std::uint64_t tick = 6; tick <= 200; ++tick) {
    g.update(s, Event::advanceTo(tick));
    ASSERT_EQ(s.mode, ReferenceMode::kFallback) << tick;
    // The horizon at this time, from its samples and jerks (closed form), plus the decayed offset.
    const double t = tick * kDt;
    std::size_t i = 0;
    while (i + 2 < p.horizon.size() && p.horizon[i + 1].t <= t + 1e-12) ++i;
    const auto& h = p.horizon[i];
    const Cubic cx{h.position.x(), h.velocity.x(), h.acceleration.x(), jerks[i][0]};
    const Cubic cy{h.position.y(), h.velocity.y(), h.acceleration.y(), jerks[i][1]};
    const double tau = t - 0.005, d = 0.002, dv = 0.01;
    EXPECT_NEAR(s.x(0), cx.c(t - h.t) + (d + (dv + k * d) * tau) * std::exp(-k * tau), 1e-9) << tick;
    EXPECT_NEAR(s.y(0), cy.c(t - h.t), 1e-9) << tick;
    EXPECT_NEAR(s.y(1), cy.v(t - h.t), 1e-8) << tick;
  }
  g.update(s, Event::advanceTo(201));
  EXPECT_EQ(s.mode, ReferenceMode::kResting);
  // From here: the critically damped motion's solution c = g + (d0 + (v0 + w d0) t) e^(-w t),
  // integrated by semi-implicit Euler at 1 kHz: within 1e-3 of the initial offset.
  const double w = 2.0;
  const double d0 = s.x(0) - 0.3, v0 = s.x(1);
  const std::uint64_t k0 = s.tick;
  for (std::uint64_t tick = k0 + 500; tick <= k0 + 6000; tick += 500) {
    g.update(s, Event::advanceTo(tick));
    const double t = (tick - k0) * kDt;
    const double ref = 0.3 + (d0 + (v0 + w * d0) * t) * std::exp(-w * t);
    EXPECT_NEAR(s.x(0), ref, 1e-3 * (std::fabs(d0) + std::fabs(v0))) << t;
  }
  EXPECT_NEAR(s.x(0), 0.3, 1e-4);
  EXPECT_NEAR(s.y(0), -0.05, 1e-4);
  EXPECT_NEAR(s.x(1), 0.0, 1e-4);
  // Steps were cancelled: a plan back from the MPC is ignored, the robot stays at rest.
  const ComPlan q = planFromJerks(s.tick * kDt, {{1, 1}}, {0.005});
  EXPECT_EQ(g.update(s, Event::planAt(s.tick, q)), Outcome::kPlanIgnored);
  EXPECT_EQ(s.mode, ReferenceMode::kResting);
}

// Without cancelled steps a plan ends the fallback, in either phase; no plan ever in kNoPlan
// cannot fall back, and a late plan outside kTracking changes nothing.
TEST(WbcReferenceGenerator, TransitionsOutsideTheMainPath) {
  const auto g = generator();
  const ComPlan p = planFromJerks(0.0, {{1.0, 0.0}, {0.0, 0.0}}, {0.005, 0.005});
  ReferenceState s;
  EXPECT_EQ(g.update(s, Event::lostAt(0, {})), Outcome::kNone);
  EXPECT_EQ(g.update(s, Event::lateAt(0)), Outcome::kNone);
  EXPECT_EQ(s.mode, ReferenceMode::kNoPlan);
  g.update(s, Event::planAt(0, p));
  g.update(s, Event::advanceTo(5));
  EXPECT_EQ(g.update(s, Event::lostAt(5, {})), Outcome::kFallbackEntered);
  EXPECT_DOUBLE_EQ(s.play_end, 0.01) << "the horizon's end, no step cancelled";
  EXPECT_EQ(g.update(s, Event::lateAt(5)), Outcome::kNone);
  EXPECT_EQ(s.mode, ReferenceMode::kFallback);
  const ComPlan q = planFromJerks(0.005, {{0.0, 2.0}}, {0.005});
  ReferenceState resting = s;  // a copy goes its own way
  g.update(resting, Event::advanceTo(20));
  EXPECT_EQ(resting.mode, ReferenceMode::kResting);
  EXPECT_EQ(s.mode, ReferenceMode::kFallback);
  EXPECT_EQ(s.tick, 5u);
  EXPECT_EQ(g.update(s, Event::planAt(5, q)), Outcome::kFallbackEnded);
  EXPECT_EQ(s.mode, ReferenceMode::kTracking);
  EXPECT_EQ(g.update(resting, Event::planAt(20, q)), Outcome::kFallbackEnded);
  EXPECT_EQ(resting.mode, ReferenceMode::kTracking);
  // A late plan (real time) that comes ends kPlanLate; one lost falls back from there too.
  g.update(s, Event::advanceTo(10));
  EXPECT_EQ(g.update(s, Event::lateAt(10)), Outcome::kLateEntered);
  EXPECT_EQ(g.update(s, Event::lostAt(10, {})), Outcome::kFallbackEntered);
  EXPECT_EQ(s.fallbacks, 2u);
}

}  // namespace
}  // namespace walk::reference
