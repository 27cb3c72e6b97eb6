// The adaptive scheme on the LIPM: footholds within the kinematic limits, the CoP inside the
// adapted support at every 1 ms plant tick, and the walk ending where the fixed plan ends.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/lipm/simulate.hpp"

namespace walk::lipm {
namespace {

LipmRunConfig adaptiveRun(double fraction, const char* dir) {
  LipmRunConfig c;
  c.mpc = MpcParams::defaults(Scheme::Adaptive);
  c.mpc.predict_horizon = false;
  c.push.fraction = fraction;
  c.push.time = 2.5;
  c.push.setDirection(dir);
  return c;
}

// The CoP of the cart-table model between two ticks, from the state and the constant jerk in
// closed form: c(s) = c + v s + a s^2/2 + j s^3/6, a(s) = a + j s, z = c - (h/g) a (eq. (1)).
double copAfter(const State& s, double jerk, double tau, double h_over_g) {
  const double c = s(0) + s(1) * tau + 0.5 * s(2) * tau * tau + jerk * tau * tau * tau / 6.0;
  return c - h_over_g * (s(2) + jerk * tau);
}

// Every pair of feet on the ground (after each touchdown) inside the kinematic limits.
void expectFeetWithinLimits(const RunResult& r, const KinematicLimits& k) {
  int touchdowns = 0;
  for (std::size_t i = 1; i < r.ticks.size(); ++i) {
    const auto& a = r.ticks[i - 1];
    const auto& b = r.ticks[i];
    if (a.left_x == b.left_x && a.left_y == b.left_y && a.right_x == b.right_x && a.right_y == b.right_y) continue;
    ++touchdowns;
    const double sep = b.left_y - b.right_y;
    EXPECT_GE(sep, k.lateral_min - 1e-6) << "t = " << b.t;
    EXPECT_LE(sep, k.lateral_max + 1e-6) << "t = " << b.t;
    // The foot that moved, against the foot it was placed from.
    const bool left_moved = a.left_x != b.left_x || a.left_y != b.left_y;
    const double dx = left_moved ? b.left_x - b.right_x : b.right_x - b.left_x;
    EXPECT_LE(dx, k.step_forward + 1e-6) << "t = " << b.t;
    EXPECT_GE(dx, -k.step_backward - 1e-6) << "t = " << b.t;
  }
  EXPECT_EQ(touchdowns, WalkParams{}.steps);
}

TEST(Adaptive, SurvivesAStrongSidePushWithFeetWithinLimits) {
  // 15% of the mass toward the swing foot's side at lift-off: the fixed-footstep limit from this
  // state is about 8% (PUSH-RECOVERY.md's LP), so only moving the feet and the timing saves it.
  const auto cfg = adaptiveRun(0.15, "+y");
  const auto r = runLipmWalk(cfg);
  EXPECT_TRUE(r.summary.survived) << r.summary.toJson();
  expectFeetWithinLimits(r, cfg.mpc.limits);
  // The adapted timing moved away from the walk's 0.7 s somewhere.
  bool moved = false;
  for (const auto& t : r.ticks)
    if (std::isfinite(t.ss_current) && std::fabs(t.ss_current - 0.7) > 1e-9) moved = true;
  EXPECT_TRUE(moved);
}

TEST(Adaptive, CopInsideTheAdaptedSupportAtEveryPlantTick) {
  for (const char* dir : {"+y", "-y", "+x", "-x"}) {
    const auto cfg = adaptiveRun(0.06, dir);
    const auto r = runLipmWalk(cfg);
    ASSERT_TRUE(r.summary.survived) << dir << ' ' << r.summary.toJson();
    const double hg = cfg.mpc.lipm.hOverG();
    double worst = 1e9;
    for (std::size_t i = 0; i + 1 < r.ticks.size(); ++i) {
      const auto& k = r.ticks[i];
      // The support at tick i holds on (t_i, t_i+1); at t_i+1 the next record checks it.
      for (int m = 0; m <= 4; ++m) {
        const double tau = 0.001 * m;
        const double zx = copAfter(k.x, k.jerk_x, tau, hg), zy = copAfter(k.y, k.jerk_y, tau, hg);
        const Box& b = k.bounds_true;
        worst = std::min({worst, zx - b.x_min, b.x_max - zx, zy - b.y_min, b.y_max - zy});
      }
    }
    EXPECT_GE(worst, -1e-9) << dir;
  }
}

TEST(Adaptive, WalkEndsWhereTheFixedPlanEnds) {
  // The fixed plan's final double support, centred between the feet where the walk ends.
  const Box end = makeWalk(WalkParams{}).phases().back().bounds;
  const auto ra = runLipmWalk(adaptiveRun(0.0, "+y"));
  ASSERT_TRUE(ra.summary.survived) << ra.summary.toJson();
  const auto& a = ra.ticks.back();
  EXPECT_NEAR(a.x(0), 0.5 * (end.x_min + end.x_max), 0.03);
  EXPECT_NEAR(a.y(0), 0.5 * (end.y_min + end.y_max), 0.03);
  // The final feet where makeWalk puts them: 5 steps of 0.2 m then alongside, 0.2 m apart.
  const WalkParams w;
  EXPECT_NEAR(a.left_x, (w.steps - 1) * w.step_length, 0.02);
  EXPECT_NEAR(a.right_x, (w.steps - 1) * w.step_length, 0.02);
  EXPECT_NEAR(a.left_y, 0.5 * w.step_width, 0.02);
  EXPECT_NEAR(a.right_y, -0.5 * w.step_width, 0.02);
}

TEST(Adaptive, ASensedTouchdownEndsTheSingleSupportThen) {
  // The first single support is 2.5-3.2 s. Both feet sensed down in its first half (a lift-off's
  // last load) change nothing; at 3.1 s, 100 ms early, they end it: the foot lands at its chosen
  // foothold then, and the double support lasts 100 ms longer: the next lift-off stays at 3.3 s.
  MpcParams p = MpcParams::defaults(Scheme::Adaptive);
  p.predict_horizon = false;
  Mpc mpc(p);
  mpc.setSchedule(makeWalk(WalkParams{}));
  State x = State::Zero(), y = State::Zero();
  MpcResult r;
  std::vector<Footstep> steps;
  const auto dt = p.control_period;
  for (std::int64_t k = 0; static_cast<double>(k) * dt < 3.3; ++k) {
    const double t = static_cast<double>(k) * dt;
    mpc.senseContact(t < 2.8 || (t > 3.1 - 1e-9 && t < 3.15));
    ASSERT_NE(mpc.step(k, x, y, r), MpcStatus::Failed) << t;
    x = r.next_x;
    y = r.next_y;
    const AdaptivePlan& plan = mpc.adaptive()->plan();
    if (t < 3.1 - 1e-9) {
      EXPECT_EQ(plan.current_step, 0) << t;
      EXPECT_EQ(mpc.adaptive()->earlyTouchdowns(), 0) << t;
    }
    if (std::fabs(t - 3.1) < 1e-9) {
      EXPECT_EQ(plan.current_step, 1);
      mpc.adaptive()->adaptedFootsteps(steps);
      ASSERT_EQ(steps.size(), 6u);
      EXPECT_NEAR(steps[0].liftoff_time, 2.5, 1e-9);
      EXPECT_NEAR(steps[0].touchdown_time, 3.1, 1e-9);
      EXPECT_NEAR(steps[1].liftoff_time, 3.3, 1e-9);
      EXPECT_NEAR(plan.liftoff, 3.3, 1e-9);
    }
  }
  EXPECT_EQ(mpc.adaptive()->earlyTouchdowns(), 1);
  // Without senseContact the same walk lands at 3.2 s (the planned time, unpushed).
  Mpc plain(p);
  plain.setSchedule(makeWalk(WalkParams{}));
  x = y = State::Zero();
  for (std::int64_t k = 0; static_cast<double>(k) * dt < 3.3; ++k) {
    plain.step(k, x, y, r);
    x = r.next_x;
    y = r.next_y;
  }
  plain.adaptive()->adaptedFootsteps(steps);
  EXPECT_NEAR(steps[0].touchdown_time, 3.2, 1e-9);
  EXPECT_EQ(plain.adaptive()->earlyTouchdowns(), 0);
}

TEST(Adaptive, SchemeNameParses) {
  EXPECT_EQ(parseScheme("adaptive"), Scheme::Adaptive);
  EXPECT_STREQ(to_string(Scheme::Adaptive), "adaptive");
}

}  // namespace
}  // namespace walk::lipm
