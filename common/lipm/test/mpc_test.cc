// The three schemes on the canonical walk, checked against independent references: KKT conditions
// of every QP solved, cold-start solves, the feet, and the inset bounds at every control tick.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "common/lipm/mpc.hpp"
#include "common/lipm/simulate.hpp"

namespace walk::lipm {
namespace {

LipmRunConfig config(Scheme s, double push = 0.0, int dir = 1) {
  LipmRunConfig c;
  c.mpc = MpcParams::defaults(s);
  c.push.fraction = push;
  c.push.direction = dir;
  return c;
}

// A push changes the CoM velocity along its own axis by dv = f sqrt(2 g 0.5) (DESIGN.md) and
// leaves the other axis alone: tracking plays its trajectory open loop, so the difference from
// the unpushed run right after the push is the push itself.
TEST(Mpc, PushActsAlongItsAxisOnly) {
  const auto base = runLipmWalk(config(Scheme::Tracking));
  const double dv = 0.02 * std::sqrt(2.0 * 9.81 * 0.5);
  for (const char* d : {"+y", "-y", "+x", "-x"}) {
    auto c = config(Scheme::Tracking, 0.02);
    c.push.setDirection(d);
    const auto r = runLipmWalk(c);
    const std::size_t k = static_cast<std::size_t>(std::llround(c.push.time / c.mpc.control_period));
    const double sign = d[0] == '+' ? 1.0 : -1.0;
    const bool sagittal = d[1] == 'x';
    EXPECT_NEAR(r.ticks[k].x(1) - base.ticks[k].x(1), sagittal ? sign * dv : 0.0, 1e-12) << d;
    EXPECT_NEAR(r.ticks[k].y(1) - base.ticks[k].y(1), sagittal ? 0.0 : sign * dv, 1e-12) << d;
    EXPECT_DOUBLE_EQ(r.ticks[k - 1].x(1), base.ticks[k - 1].x(1)) << d;
    EXPECT_EQ(c.push.directionName(), d);
  }
  Push p;
  EXPECT_THROW(p.setDirection("z"), std::invalid_argument);
}

TEST(Mpc, Fig1PreviewKeepsCopInsideTheFeet) {
  auto c = config(Scheme::Preview);
  c.mpc.inset = 0.0;
  const auto r = runLipmWalk(c);
  EXPECT_TRUE(r.summary.survived);
  EXPECT_GT(r.summary.min_margin_true, 0.0);
  // The walk happens: the CoM swings toward each stance foot, and ends over the final support.
  EXPECT_GT(r.summary.max_com_abs_y, 0.03);
  EXPECT_NEAR(r.ticks.back().x(0), 1.0, 0.02);
}

TEST(Mpc, QpWalkKeepsCopInsideInsetBoundsAtEveryTick) {
  for (int N : {16, 30}) {
    auto c = config(Scheme::Qp);
    c.mpc.N = N;
    c.mpc.T = N == 16 ? 0.1 : 0.05;
    const auto r = runLipmWalk(c);
    EXPECT_TRUE(r.summary.survived) << "N=" << N;
    EXPECT_GE(r.summary.min_margin_inset, -1e-9) << "N=" << N;
    EXPECT_EQ(r.summary.relaxed_ticks, 0);
    EXPECT_EQ(r.summary.failed_ticks, 0);
    // The constraints are really active (otherwise the test would prove nothing): the CoP touches
    // the inset bounds somewhere.
    EXPECT_LT(r.summary.min_margin_inset, 1e-6) << "N=" << N;
  }
}

TEST(Mpc, QpWithSmallPushStaysInsideInsetBounds) {
  for (int dir : {1, -1}) {
    const auto r = runLipmWalk(config(Scheme::Qp, 0.01, dir));
    EXPECT_TRUE(r.summary.survived) << dir;
    EXPECT_GE(r.summary.min_margin_inset, -1e-9) << dir;
    EXPECT_EQ(r.summary.relaxed_ticks, 0) << dir;
  }
}

TEST(Mpc, QpWithPaperPushIsInfeasibleOnTheLipmAndHandled) {
  // 33% gives dv = 1.03 m/s: the capture point jumps by dv/omega = 0.29 m, twice the foot width;
  // with fixed footsteps no CoP inside the feet can stop it. The QP must say so (relaxed / failed),
  // keep producing finite jerks and never crash.
  const auto r = runLipmWalk(config(Scheme::Qp, 0.33, 1));
  EXPECT_FALSE(r.summary.survived);
  EXPECT_GT(r.summary.relaxed_ticks + r.summary.failed_ticks, 0);
  for (const auto& t : r.ticks) ASSERT_TRUE(std::isfinite(t.jerk_y));
}

TEST(Mpc, FixedGridKeepsTheCopInsideBetweenControlTicks) {
  // Between two 5 ms ticks the jerk is constant and the CoP z(t) = x - h/g xdd is cubic: checked at
  // every 1 ms of the closed loop. (A moving grid, run against it: independent_test.cc.)
  auto c = config(Scheme::Qp, 0.01);
  const auto coarse = runLipmWalk(c);
  ASSERT_GE(coarse.summary.min_margin_inset, -1e-9);
  const LipmParams lp;
  double worst = 1e9;
  for (std::size_t k = 0; k + 1 < coarse.ticks.size(); ++k) {
    const auto& r = coarse.ticks[k];
    const auto& nxt = coarse.ticks[k + 1];
    for (int s = 1; s < 5; ++s) {
      const State y = integrate(r.y, r.jerk_y, 0.001 * s);
      const double z = cop(lp, y);
      const double lo = std::min(r.bounds.y_min, nxt.bounds.y_min), hi = std::max(r.bounds.y_max, nxt.bounds.y_max);
      worst = std::min(worst, std::min(z - lo, hi - z));
    }
  }
  // The plant ticks of the first interval are constrained: inside to rounding.
  EXPECT_GT(worst, -1e-9);
}

TEST(Mpc, EveryQpOfTheWalkSatisfiesKkt) {
  // Replays the closed loop and checks each solved QP against its KKT conditions, independently of
  // the solver's own residuals: feasibility, stationarity (x + C' lambda = 0 since H = I, g = 0),
  // dual signs and complementarity, to 1e-9.
  auto c = config(Scheme::Qp, 0.01, -1);
  Mpc mpc(c.mpc);
  const SupportSchedule sched = makeWalk(c.walk);
  mpc.setSchedule(sched);
  State x = State::Zero(), y = State::Zero();
  MpcResult out;
  const double dt = c.mpc.control_period;
  int checked = 0, active_total = 0;
  for (std::int64_t k = 0; k < 2000; ++k) {
    if (k == 500) y(1) += c.push.deltaV(9.81);
    ASSERT_EQ(mpc.step(k, x, y, out), MpcStatus::Ok) << "tick " << k;
    for (Axis a : {Axis::X, Axis::Y}) {
      const auto* s = mpc.solver(a);
      const auto& C = mpc.lastC(a);
      const auto& lb = mpc.lastLb(a);
      const auto& ub = mpc.lastUb(a);
      const Eigen::VectorXd& xs = s->x();
      const Eigen::VectorXd& lam = s->lambda();
      const Eigen::VectorXd Cx = C * xs;
      for (int i = 0; i < C.rows(); ++i) {
        ASSERT_GE(Cx(i), lb(i) - 1e-9) << "tick " << k << " row " << i;
        ASSERT_LE(Cx(i), ub(i) + 1e-9) << "tick " << k << " row " << i;
        if (lam(i) > 1e-12) {
          ASSERT_NEAR(Cx(i), ub(i), 1e-9);
          ++active_total;
        }
        if (lam(i) < -1e-12) {
          ASSERT_NEAR(Cx(i), lb(i), 1e-9);
          ++active_total;
        }
      }
      const Eigen::VectorXd stat = xs + C.transpose() * lam;
      ASSERT_LT(stat.cwiseAbs().maxCoeff(), 1e-9) << "tick " << k;
      ++checked;
    }
    x = integrate(x, out.jerk_x, dt);
    y = integrate(y, out.jerk_y, dt);
  }
  EXPECT_EQ(checked, 4000);
  EXPECT_GT(active_total, 100);
}

TEST(Mpc, WarmStartEqualsColdStart) {
  auto warm = config(Scheme::Qp, 0.01);
  auto cold = warm;
  cold.mpc.qp.warm_start = false;
  const auto rw = runLipmWalk(warm);
  const auto rc = runLipmWalk(cold);
  ASSERT_EQ(rw.ticks.size(), rc.ticks.size());
  double diff = 0;
  long it_w = 0, it_c = 0;
  for (std::size_t k = 0; k < rw.ticks.size(); ++k) {
    diff = std::max({diff, std::abs(rw.ticks[k].jerk_y - rc.ticks[k].jerk_y) / (1 + std::abs(rc.ticks[k].jerk_y)),
                     std::abs(rw.ticks[k].jerk_x - rc.ticks[k].jerk_x) / (1 + std::abs(rc.ticks[k].jerk_x))});
    it_w += rw.ticks[k].iterations;
    it_c += rc.ticks[k].iterations;
  }
  EXPECT_LT(diff, 1e-9);
  EXPECT_LT(it_w, it_c);
}

TEST(Mpc, TrackingIgnoresMeasuredState) {
  auto c = config(Scheme::Tracking);
  Mpc mpc(c.mpc);
  mpc.setSchedule(makeWalk(c.walk));
  MpcResult a, b;
  mpc.step(700, State(0, 0, 0), State(0, 0, 0), a);
  mpc.step(700, State(0.3, 1, 0), State(-0.2, 0.5, 1), b);
  EXPECT_EQ(a.jerk_y, b.jerk_y);
  // Open loop on the LIPM: no push survives, a push makes the CoP leave the feet.
  EXPECT_TRUE(runLipmWalk(c).summary.survived);
  EXPECT_FALSE(runLipmWalk(config(Scheme::Tracking, 0.04)).summary.survived);
}

TEST(Mpc, PreviewSurvivesSmallPushAndFallsAtPaperPushOnLipm) {
  EXPECT_TRUE(runLipmWalk(config(Scheme::Preview, 0.03, 1)).summary.survived);
  EXPECT_TRUE(runLipmWalk(config(Scheme::Preview, 0.03, -1)).summary.survived);
  EXPECT_FALSE(runLipmWalk(config(Scheme::Preview, 0.20, 1)).summary.survived);
}

TEST(Mpc, BadInputGetsStatus) {
  Mpc mpc(MpcParams::defaults(Scheme::Qp));
  MpcResult out;
  EXPECT_EQ(mpc.step(0, State::Zero(), State::Zero(), out), MpcStatus::NoSchedule);
  mpc.setSchedule(makeWalk(WalkParams{}));
  EXPECT_EQ(mpc.step(0, State(std::nan(""), 0, 0), State::Zero(), out), MpcStatus::InvalidInput);
  EXPECT_EQ(out.jerk_x, 0.0);
  EXPECT_EQ(mpc.step(0, State::Zero(), State(0, INFINITY, 0), out), MpcStatus::InvalidInput);
  EXPECT_EQ(mpc.step(-5, State::Zero(), State::Zero(), out), MpcStatus::InvalidInput);
  EXPECT_EQ(mpc.step(1, State::Zero(), State::Zero(), out), MpcStatus::Ok);
  // An infeasible situation (CoM far outside the feet, moving away) gets a defined answer.
  const auto st = mpc.step(2, State::Zero(), State(0.5, 2.0, 0), out);
  EXPECT_TRUE(st == MpcStatus::Relaxed || st == MpcStatus::Failed);
  EXPECT_TRUE(std::isfinite(out.jerk_y));
  // Configuration errors throw at setup, naming the field.
  auto p = MpcParams::defaults(Scheme::Qp);
  p.T = 0.0123;
  EXPECT_THROW(Mpc{p}, std::invalid_argument);
  p = MpcParams::defaults(Scheme::Qp);
  p.N = 0;
  try {
    Mpc m{p};
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mpc.N"), std::string::npos);
  }
  EXPECT_THROW(mpc.setSchedule(SupportSchedule{}), std::invalid_argument);
}

}  // namespace
}  // namespace walk::lipm
