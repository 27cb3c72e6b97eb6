// The viability limits against independent references: the one-step capture-point bound in
// closed form, brute force over footholds, CoP edges and step durations with the integral done by
// quadrature, the edge sums of the simulation's own support schedule, the extreme motions simulated
// step by step, and the LIPM closed loop (no scheme survives beyond the limit).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "common/lipm/simulate.hpp"
#include "common/viability/viability.hpp"

namespace walk::viability {
namespace {

using lipm::Axis;

constexpr FootstepClass kClasses[] = {FootstepClass::Fixed, FootstepClass::Steps, FootstepClass::StepsAndTiming};

Problem oneStep(double tau) {
  Problem p;
  p.walk.steps = 1;
  p.walk.single_support = tau;
  p.walk.end_time = 10.0;
  return p;
}

// PUSH-RECOVERY.md, "A check in closed form, one step": with the CoP held at the stance sole's
// edge e for tau, xi(t0 + tau) = e + (xi0 - e) e^{omega tau} must lie within the final support's
// edge U, so xi0 <= e + (U - e) e^{-omega tau}.
double oneStepBound(double e, double U, double omega, double tau) { return e + (U - e) * std::exp(-omega * tau); }

TEST(Viability, OneStepMatchesTheClosedForm) {
  for (double inset : {0.0, 0.04}) {
    const double tau = 0.7;
    Problem p = oneStep(tau);
    p.inset = inset;
    const double w = p.omega(), hw = 0.07 - inset, hl = 0.12 - inset;
    const double yR = -0.1;  // stance: the right foot
    // Adaptive footsteps: the left foot lands at most lateral_max to the left, step_forward ahead,
    // step_backward behind; laterally it cannot help toward the stance side (no crossing).
    const Result s = computeLimits(p, FootstepClass::Steps);
    EXPECT_NEAR(s.y.xi.max, oneStepBound(yR + hw, yR + 0.40 + hw, w, tau), 1e-9) << inset;
    EXPECT_NEAR(s.y.xi.min, yR - hw, 1e-9) << inset;
    EXPECT_NEAR(s.x.xi.max, oneStepBound(hl, 0.30 + hl, w, tau), 1e-9) << inset;
    EXPECT_NEAR(s.x.xi.min, oneStepBound(-hl, -0.30 - hl, w, tau), 1e-9) << inset;
    // Fixed footsteps: the left foot lands where the walk puts it, (0, +0.1) (the last step of a
    // walk comes alongside).
    const Result f = computeLimits(p, FootstepClass::Fixed);
    EXPECT_NEAR(f.y.xi.max, oneStepBound(yR + hw, 0.1 + hw, w, tau), 1e-9) << inset;
    EXPECT_NEAR(f.x.xi.max, hl, 1e-9) << inset;
    // Timing too: the earliest touchdown of the grid (0.3 s) is best for both sagittal ends.
    const Result t = computeLimits(p, FootstepClass::StepsAndTiming);
    EXPECT_NEAR(t.y.xi.max, oneStepBound(yR + hw, yR + 0.40 + hw, w, 0.3), 1e-9) << inset;
    EXPECT_NEAR(t.x.xi.min, oneStepBound(-hl, -0.30 - hl, w, 0.3), 1e-9) << inset;
    EXPECT_NEAR(t.y.at_max.single_support[0], 0.3, 1e-12);
    // The largest push, in the closed form's own terms: survivable iff
    // e + (xi0 + dv/omega - e) e^{omega tau} <= U.
    const double xi0 = -0.05;
    const double dv = w * (oneStepBound(yR + hw, yR + 0.40 + hw, w, tau) - xi0);
    EXPECT_NEAR(largestPush(p, FootstepClass::Steps, Axis::Y, 1, xi0), dv, 1e-8) << inset;
  }
}

// The same walk, sampled on 10 and 20 ms slots: the supports are constant per phase, so the slot
// size must not change the limits.
TEST(Viability, SlotSizeDoesNotChangeTheLimits) {
  Problem a, b;
  b.slot = 0.02;
  for (auto c : {FootstepClass::Fixed, FootstepClass::Steps}) {
    const Result ra = computeLimits(a, c), rb = computeLimits(b, c);
    EXPECT_NEAR(ra.y.xi.min, rb.y.xi.min, 1e-10);
    EXPECT_NEAR(ra.y.xi.max, rb.y.xi.max, 1e-10);
    EXPECT_NEAR(ra.x.xi.min, rb.x.xi.min, 1e-10);
    EXPECT_NEAR(ra.x.xi.max, rb.x.xi.max, 1e-10);
  }
}

// Brute force: a two-step walk; every foothold on a grid over its whole kinematic range, the CoP
// on the lower edge, the centre or the upper edge of each phase's support (the box around both
// soles in double support, from the feet's actual order), the step durations on a coarse grid,
// and xi = omega integral e^{-omega (s - t0)} z(s) ds by composite Simpson quadrature.
struct Brute {
  double min = std::numeric_limits<double>::infinity(), max = -std::numeric_limits<double>::infinity();
};

double simpson(const std::function<double(double)>& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
  return s * h / 3.0;
}

Brute bruteForce(const Problem& p, FootstepClass c, Axis axis) {
  const double w = p.omega(), t0 = p.push_time;
  const double half = (axis == Axis::X ? 0.12 : 0.07) - p.inset;
  const auto& L = p.limits;
  // Durations of the two single supports.
  std::vector<double> durations{p.walk.single_support};
  if (c == FootstepClass::StepsAndTiming)
    for (double d = L.single_support_min; d <= L.single_support_max + 1e-9; d += L.single_support_step)
      if (std::fabs(d - p.walk.single_support) > 1e-9) durations.push_back(d);
  // Footholds: right stance at (0, -0.1), left initially at (0, 0.1); step 1 (left), step 2 (right).
  auto range = [&](bool left_foot, double stance) {
    std::vector<double> v;
    if (c == FootstepClass::Fixed) return v;
    double lo, hi;
    if (axis == Axis::Y) {
      lo = left_foot ? stance + L.lateral_min : stance - L.lateral_max;
      hi = left_foot ? stance + L.lateral_max : stance - L.lateral_min;
    } else {
      lo = stance - L.step_backward;
      hi = stance + L.step_forward;
    }
    for (int i = 0; i <= 6; ++i) v.push_back(lo + (hi - lo) * i / 6.0);
    return v;
  };
  const double r0 = axis == Axis::Y ? -0.1 : 0.0;
  const double nominal1 = axis == Axis::Y ? 0.1 : p.walk.step_length, nominal2 = axis == Axis::Y ? -0.1 : p.walk.step_length;
  Brute b;
  for (double d1 : durations)
    for (double d2 : durations) {
      // Phases from t0: SS on the right foot, DS, SS on the left, the final DS (to infinity).
      const double s1 = p.walk.start_time, e1 = s1 + d1, e2 = e1 + p.walk.double_support, e3 = e2 + d2;
      if (e1 < t0) continue;
      const double a[4] = {std::max(s1, t0), e1, e2, e3}, z[4] = {e1, e2, e3, e3 + 20.0};
      // omega integral of e^{-omega (s - t0)} over each phase (the CoP is constant on a phase),
      // Simpson with steps of at most 1 ms; the final support's to 20 s after its start.
      double weight[4];
      for (int i = 0; i < 4; ++i) {
        const int n = 2 * std::max(100, static_cast<int>(std::ceil((z[i] - a[i]) / 0.002)));
        weight[i] = z[i] - a[i] < 1e-12 ? 0.0
                                        : simpson([&](double t) { return w * std::exp(-w * (t - t0)); }, a[i], z[i], n);
      }
      std::vector<double> f1s = range(true, r0);
      if (f1s.empty()) f1s = {nominal1};
      for (double f1 : f1s) {
        std::vector<double> f2s = range(false, f1);
        if (f2s.empty()) f2s = {nominal2};
        for (double f2 : f2s) {
          // The support of each phase along this axis: [lo, hi].
          const double lo[4] = {r0 - half, std::min(r0, f1) - half, f1 - half, std::min(f1, f2) - half};
          const double hi[4] = {r0 + half, std::max(r0, f1) + half, f1 + half, std::max(f1, f2) + half};
          for (int code = 0; code < 81; ++code) {
            double xi = 0;
            int cc = code;
            for (int i = 0; i < 4; ++i) {
              const int pick = cc % 3;
              cc /= 3;
              xi += weight[i] * (pick == 0 ? lo[i] : pick == 1 ? 0.5 * (lo[i] + hi[i]) : hi[i]);
            }
            b.min = std::min(b.min, xi);
            b.max = std::max(b.max, xi);
          }
        }
      }
    }
  return b;
}

TEST(Viability, TwoStepWalkMatchesBruteForce) {
  Problem p;
  p.walk.steps = 2;
  p.walk.end_time = 10.0;
  p.limits.single_support_min = 0.5;
  p.limits.single_support_max = 0.9;
  p.limits.single_support_step = 0.2;
  for (double t0 : {2.5, 2.8})
    for (double inset : {0.0, 0.04})
      for (auto c : kClasses) {
        p.push_time = t0;
        p.inset = inset;
        const Result r = computeLimits(p, c);
        for (Axis a : {Axis::X, Axis::Y}) {
          const Brute b = bruteForce(p, c, a);
          const auto& lim = r.axis(a);
          EXPECT_NEAR(lim.xi.max, b.max, 1e-7) << to_string(c) << " t0 " << t0 << " inset " << inset << " axis "
                                               << (a == Axis::X ? "x" : "y");
          EXPECT_NEAR(lim.xi.min, b.min, 1e-7) << to_string(c) << " t0 " << t0 << " inset " << inset << " axis "
                                               << (a == Axis::X ? "x" : "y");
        }
      }
}

// Fixed footsteps: the two edge sums over the LIPM simulation's own support schedule
// (lipm::makeWalk), phase by phase with the exact weights, the last phase held for good.
TEST(Viability, FixedFootstepsEqualTheEdgeSumsOfTheSchedule) {
  for (double t0 : {0.7, 2.5, 2.85, 3.2, 3.25, 5.0, 7.3})
    for (double inset : {0.0, 0.04}) {
      Problem p;
      p.push_time = t0;
      p.inset = inset;
      const double w = p.omega();
      const auto sched = lipm::makeWalk(p.walk);
      double sum_lo[2] = {0, 0}, sum_hi[2] = {0, 0};
      const auto& ph = sched.phases();
      for (std::size_t i = 0; i < ph.size(); ++i) {
        const bool last = i + 1 == ph.size();
        const double a = std::max(ph[i].t_start, t0), b = last ? a : ph[i].t_end;
        if (!last && b <= a) continue;
        const double weight = last ? std::exp(-w * (a - t0)) : std::exp(-w * (a - t0)) - std::exp(-w * (b - t0));
        const lipm::Box box = ph[i].bounds.inset(inset);
        sum_lo[0] += weight * box.x_min;
        sum_hi[0] += weight * box.x_max;
        sum_lo[1] += weight * box.y_min;
        sum_hi[1] += weight * box.y_max;
      }
      const Result r = computeLimits(p, FootstepClass::Fixed);
      EXPECT_NEAR(r.x.xi.min, sum_lo[0], 1e-10) << t0;
      EXPECT_NEAR(r.x.xi.max, sum_hi[0], 1e-10) << t0;
      EXPECT_NEAR(r.y.xi.min, sum_lo[1], 1e-10) << t0;
      EXPECT_NEAR(r.y.xi.max, sum_hi[1], 1e-10) << t0;
    }
}

TEST(Viability, ClassesAreOrdered) {
  for (double t0 : {2.5, 2.9, 3.25, 4.4})
    for (double inset : {0.0, 0.04}) {
      if (inset > 0 && t0 != 2.5) continue;  // the timing class is the slow one: 900 LPs a call
      Problem p;
      p.push_time = t0;
      p.inset = inset;
      const Result f = computeLimits(p, FootstepClass::Fixed), s = computeLimits(p, FootstepClass::Steps),
                   t = computeLimits(p, FootstepClass::StepsAndTiming);
      for (Axis a : {Axis::X, Axis::Y}) {
        EXPECT_LE(s.axis(a).xi.min, f.axis(a).xi.min + 1e-12) << t0;
        EXPECT_GE(s.axis(a).xi.max, f.axis(a).xi.max - 1e-12) << t0;
        EXPECT_LE(t.axis(a).xi.min, s.axis(a).xi.min + 1e-12) << t0;
        EXPECT_GE(t.axis(a).xi.max, s.axis(a).xi.max - 1e-12) << t0;
      }
      // Adapting the footsteps widens the interval along both axes at a push in single support.
      if (t0 == 2.5 || t0 == 2.9) {
        EXPECT_GT(s.x.xi.width(), f.x.xi.width() + 1e-3) << t0;
        EXPECT_GT(s.y.xi.width(), f.y.xi.width() + 1e-3) << t0;
        EXPECT_GT(t.y.xi.width(), s.y.xi.width() + 1e-3) << t0;
      }
    }
}

// The extreme motions the LPs return, checked as motions: footholds within the kinematic limits,
// the CoP inside the support of each slot (the box around both soles in double support), and the
// capture point simulated slot by slot, xi' = omega (xi - z), from xi_min / xi_max arriving at
// the final CoP (bounded forever after) instead of running away.
TEST(Viability, ExtremeMotionsAreAdmissibleAndStayBounded) {
  Problem p;
  for (auto c : kClasses) {
    const Result r = computeLimits(p, c);
    for (Axis a : {Axis::X, Axis::Y})
      for (const Motion* m : {&r.axis(a).at_min, &r.axis(a).at_max}) {
        const Timeline tl = Timeline::make(p.walk, m->single_support, p.limits.double_support);
        const auto& F = m->footholds;
        ASSERT_EQ(F.size(), tl.feet.size());
        for (std::size_t n = 2; n < F.size(); ++n) {
          if (a == Axis::Y) {
            const double sep = tl.feet[n].side == lipm::Stance::Left ? F[n] - F[n - 1] : F[n - 1] - F[n];
            EXPECT_GE(sep, p.limits.lateral_min - 1e-9);
            EXPECT_LE(sep, p.limits.lateral_max + 1e-9);
          } else {
            EXPECT_GE(F[n] - F[n - 1], -p.limits.step_backward - 1e-9);
            EXPECT_LE(F[n] - F[n - 1], p.limits.step_forward + 1e-9);
          }
        }
        const double half = a == Axis::X ? 0.12 : 0.07;
        auto inside = [&](double t, double z) {
          for (const auto& ph : tl.phases)
            if (t >= ph.t_start && t < ph.t_end) {
              const double f1 = F[static_cast<std::size_t>(ph.stance >= 0 ? ph.stance : ph.older)];
              const double f2 = F[static_cast<std::size_t>(ph.stance >= 0 ? ph.stance : ph.newer)];
              return z >= std::min(f1, f2) - half - 1e-9 && z <= std::max(f1, f2) + half + 1e-9;
            }
          return false;
        };
        double xi = m->xi;
        for (std::size_t k = 0; k < m->z.size(); ++k) {
          const double tm = 0.5 * (m->slot_start[k] + m->slot_end[k]);
          EXPECT_TRUE(inside(tm, m->z[k])) << to_string(c) << " slot at " << tm << " z " << m->z[k];
          xi = m->z[k] + (xi - m->z[k]) * std::exp(p.omega() * (m->slot_end[k] - m->slot_start[k]));
        }
        EXPECT_TRUE(inside(m->t_final + 1.0, m->z_final));
        // Rounding in xi(t0) grows by e^{omega (t_final - t0)} (about 1e7 here).
        EXPECT_NEAR(xi, m->z_final, 1e-5) << to_string(c) << " axis " << (a == Axis::X ? "x" : "y");
      }
  }
}

// The pre-push capture point of each scheme on the canonical walk (walk-lipm's own closed loop),
// and a few others.
std::vector<std::pair<double, double>> prePushStates(double t0) {
  std::vector<std::pair<double, double>> xs;
  const double w = Problem{}.omega();
  for (auto s : {lipm::Scheme::Tracking, lipm::Scheme::Preview, lipm::Scheme::Qp}) {
    lipm::LipmRunConfig c;
    c.mpc = lipm::MpcParams::defaults(s);
    c.mpc.predict_horizon = false;
    c.duration = t0;
    const auto r = lipm::runLipmWalk(c);
    const auto& last = r.ticks.back();
    xs.push_back({last.x(0) + last.x(1) / w, last.y(0) + last.y(1) / w});
  }
  xs.push_back({0.0, -0.1});
  xs.push_back({0.05, -0.03});
  return xs;
}

TEST(Viability, OppositePushesSumToTheSameForEveryPrePushState) {
  Problem p;
  const double w = p.omega();
  for (auto c : {FootstepClass::Fixed, FootstepClass::Steps}) {
    const Result r = computeLimits(p, c);
    for (Axis a : {Axis::X, Axis::Y}) {
      std::vector<double> sums;
      for (const auto& [xx, xy] : prePushStates(p.push_time)) {
        const double xi = a == Axis::X ? xx : xy;
        const double plus = largestPush(p, c, a, 1, xi), minus = largestPush(p, c, a, -1, xi);
        EXPECT_NEAR(plus, w * (r.axis(a).xi.max - xi), 1e-8);
        sums.push_back(plus + minus);
      }
      for (double s : sums) EXPECT_NEAR(s, sums.front(), 1e-8);
      EXPECT_NEAR(sums.front(), w * r.axis(a).xi.width(), 1e-8);
    }
  }
}

TEST(Viability, LimitsTheWalkBreaksAreErrorsNamingTheKey) {
  auto errorOf = [](const std::function<void(Problem&)>& edit) {
    Problem p;
    edit(p);
    try {
      computeLimits(p, FootstepClass::Steps);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(errorOf([](Problem& p) { p.limits.lateral_min = 0.5; }).find("limits.lateral_min = 0.5"), std::string::npos);
  EXPECT_NE(errorOf([](Problem& p) { p.limits.lateral_max = 0.15; }).find("limits.lateral_max = 0.15"), std::string::npos);
  EXPECT_NE(errorOf([](Problem& p) { p.limits.lateral_min = -0.1; }).find("limits.lateral_min"), std::string::npos);
  EXPECT_NE(errorOf([](Problem& p) { p.limits.step_forward = 0.1; }).find("limits.step_forward = 0.1"), std::string::npos);
  EXPECT_NE(errorOf([](Problem& p) { p.limits.single_support_max = 0.5; }).find("limits.single_support_max"),
            std::string::npos);
  EXPECT_NE(errorOf([](Problem& p) { p.limits.single_support_min = 0.8; }).find("limits.single_support_min"),
            std::string::npos);
  EXPECT_NE(errorOf([](Problem& p) { p.limits.double_support = 0.2; }).find("limits.double_support"), std::string::npos);
  EXPECT_NE(errorOf([](Problem& p) { p.limits.single_support_step = 0.0; }).find("limits.single_support_step"),
            std::string::npos);
  EXPECT_NE(errorOf([](Problem& p) { p.inset = 0.07; }).find("inset"), std::string::npos);
  EXPECT_NE(errorOf([](Problem& p) { p.slot = 0.5; }).find("slot"), std::string::npos);
  EXPECT_EQ(errorOf([](Problem&) {}), "");
}

// Physics: no controller beats the LP. The schemes plan with fixed footsteps, so a push just above
// the fixed-footstep limit from their own pre-push state must make every one of them fall, and
// their largest survivable pushes (bisection, as walk-lipm --push-sweep) must be within the limit.
TEST(Viability, NoSchemeSurvivesBeyondTheFixedFootstepLimit) {
  Problem p;
  const Result r = computeLimits(p, FootstepClass::Fixed);
  const double w = p.omega(), v1 = std::sqrt(2.0 * p.lipm.gravity * 0.5);
  for (auto s : {lipm::Scheme::Preview, lipm::Scheme::Qp}) {
    lipm::LipmRunConfig c;
    c.mpc = lipm::MpcParams::defaults(s);
    c.mpc.predict_horizon = false;
    lipm::LipmRunConfig pre = c;
    pre.duration = p.push_time;
    const auto pre_run = lipm::runLipmWalk(pre);
    const auto& last = pre_run.ticks.back();
    for (Axis a : {Axis::Y, Axis::X})
      for (int dir : {1, -1}) {
        const double xi = a == Axis::X ? last.x(0) + last.x(1) / w : last.y(0) + last.y(1) / w;
        const auto& iv = r.axis(a).xi;
        const double f_lim = (dir > 0 ? w * (iv.max - xi) : w * (xi - iv.min)) / v1;
        c.push.axis = a;
        c.push.direction = dir;
        c.push.time = p.push_time;
        c.push.fraction = f_lim + 0.003;
        const std::string what = std::string(lipm::to_string(s)) + " " + c.push.directionName();
        EXPECT_FALSE(lipm::runLipmWalk(c).summary.survived) << what << " at " << 100 * c.push.fraction << "%";
        if (a == Axis::Y) {
          const double f = lipm::largestSurvivablePush(c, dir, 0.5, 0.005);
          EXPECT_LE(f, f_lim) << what;
        }
      }
  }
}

}  // namespace
}  // namespace walk::viability
