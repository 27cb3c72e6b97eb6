// Claims of the README checked against references built outside the code under test, from the
// recursion (3)-(4) simulated step by step (recursion_reference.hpp):
//   - Section III's stability boundary, by the decay of the simulated closed loop;
//   - every QP of a qp walk is (15) as the README states it (cost sum T_i j_i^2, the CoP inside
//     the inset bounds at the grid samples, the midpoints and every control and plant tick of the
//     first interval), checked by its KKT conditions on rows built here;
//   - the fixed grid against a moving one, both run in closed loop;
//   - an infeasible QP widens its bounds by the least step, the 4 cm inset first.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/lipm/mpc.hpp"
#include "common/lipm/preview.hpp"
#include "common/lipm/simulate.hpp"
#include "common/qp/dense_qp.hpp"
#include "common/lipm/test/recursion_reference.hpp"

namespace walk::lipm {
namespace {


// Growth per step of the closed loop x+ = A x + B j, j = -kx . x, simulated with the raw
// recursion: the average log growth of the renormalized state (power iteration), which tends to
// the spectral radius of (14).
double simulatedGrowthPerStep(const Eigen::RowVector3d& kx, double T) {
  double x = 0.05, v = 0.1, a = 0.0, log_growth = 0;
  const int K = 6000, K0 = 2000;
  for (int k = 0; k < K; ++k) {
    reference::advance(x, v, a, -(kx(0) * x + kx(1) * v + kx(2) * a), T);
    const double n = std::sqrt(x * x + v * v + a * a);
    if (k >= K0) log_growth += std::log(n);
    x /= n;
    v /= n;
    a /= n;
  }
  return std::exp(log_growth / (K - K0));
}

TEST(Preview, StabilityBoundaryOfSectionIIIForEveryNOfTheSweep) {
  // README (walk-lipm --stability-sweep): R/Q = 1e-6, control period T = NT / N; every horizon up
  // to NT = 1.3 s is unstable for every N, from 1.5 s on stable. Both the code's eigenvalues of
  // (14) and an independent closed loop (gains from the least squares of (10) on rows of the
  // recursion, simulated with the raw formulas) must say so.
  const LipmParams lp;
  for (double H : {0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.3, 1.5, 2.0, 3.0}) {
    for (int N : {10, 15, 20, 30, 50, 100, 300}) {
      const double T = H / N;
      const double code = closedLoopEigenvalueMagnitudes(PreviewGains(lp, PreviewParams{T, N, 1e-6}), T)[0];
      const Eigen::RowVector3d kx = reference::PreviewLeastSquares(lp, T, N, 1e-6).stateGain();
      const double sim = simulatedGrowthPerStep(kx, T);
      EXPECT_NEAR(sim, code, 2e-3 * code) << "NT = " << H << " N = " << N;
      if (H <= 1.3) {
        EXPECT_GT(code, 1.0) << "NT = " << H << " N = " << N;
        EXPECT_GT(sim, 1.0) << "NT = " << H << " N = " << N;
      } else {
        EXPECT_LT(code, 1.0) << "NT = " << H << " N = " << N;
        EXPECT_LT(sim, 1.0) << "NT = " << H << " N = " << N;
      }
    }
  }
}

// (15) at one tick as the README states it, built here: variables j_0..j_{N-1} on the grid fixed
// in absolute time (first interval T0 = T - (t mod T)), cost sum d_i j_i^2, the CoP inside the
// inset bounds at the N grid samples, at every later control tick and every plant tick of the
// first control period, and at the midpoint of every later interval.
struct Qp15 {
  std::vector<double> d;
  Eigen::MatrixXd Px, Pu;
  Eigen::VectorXd lo, hi;
};

Qp15 buildQp15(const MpcParams& mp, const SupportSchedule& sched, std::int64_t tick, Axis axis) {
  const int M = static_cast<int>(std::lround(mp.T / mp.control_period));
  const int p = static_cast<int>(tick % M);
  const double t = static_cast<double>(tick) * mp.control_period, T0 = (M - p) * mp.control_period;
  Qp15 q;
  q.d.assign(static_cast<std::size_t>(mp.N), mp.T);
  q.d[0] = T0;
  std::vector<double> taus;
  for (int i = 0; i < mp.N; ++i) taus.push_back(T0 + i * mp.T);
  for (int c = p + 1; c < M; ++c) taus.push_back((c - p) * mp.control_period);
  for (int i = 1; i < mp.N; ++i) taus.push_back(T0 + (i - 0.5) * mp.T);
  const int sub = static_cast<int>(std::lround(mp.control_period / mp.plant_period));
  for (int m = 1; m < sub; ++m) taus.push_back(m * mp.plant_period);
  reference::copRows(mp.lipm, q.d, taus, q.Px, q.Pu);
  q.lo.resize(static_cast<Eigen::Index>(taus.size()));
  q.hi.resize(q.lo.size());
  for (std::size_t r = 0; r < taus.size(); ++r) {
    // At a support change the sample belongs to both phases: the intersection of their boxes.
    const Box b = sched.sampleBounds(t + taus[r], 1e-7).inset(mp.inset);
    q.lo(static_cast<Eigen::Index>(r)) = axis == Axis::X ? b.x_min : b.y_min;
    q.hi(static_cast<Eigen::Index>(r)) = axis == Axis::X ? b.x_max : b.y_max;
  }
  return q;
}

// Whether the jerks J from the state s0 are the optimum of q by its KKT conditions: feasible, and
// d_i j_i + the sum of the active rows' multipliers times their gradients = 0 with multipliers of
// the right sign (found by least squares on the active rows). Empty if they hold, else why not;
// `active` counts the active rows.
std::string kktViolation(const Qp15& q, const State& s0, const Eigen::VectorXd& J, int& active) {
  const auto n = static_cast<Eigen::Index>(q.d.size());
  const Eigen::VectorXd z = q.Px * s0 + q.Pu * J;
  std::vector<Eigen::Index> act;
  std::vector<double> sign;
  active = 0;
  for (Eigen::Index r = 0; r < z.size(); ++r) {
    if (z(r) < q.lo(r) - 1e-9 || z(r) > q.hi(r) + 1e-9) return "row " + std::to_string(r) + " violated";
    if (q.hi(r) - z(r) < 1e-9) {
      act.push_back(r);
      sign.push_back(1.0);
    } else if (z(r) - q.lo(r) < 1e-9) {
      act.push_back(r);
      sign.push_back(-1.0);
    }
  }
  active = static_cast<int>(act.size());
  Eigen::VectorXd grad(n);
  for (Eigen::Index i = 0; i < n; ++i) grad(i) = q.d[static_cast<std::size_t>(i)] * J(i);
  Eigen::VectorXd resid = grad;
  if (!act.empty()) {
    Eigen::MatrixXd G(n, static_cast<Eigen::Index>(act.size()));
    for (std::size_t c = 0; c < act.size(); ++c)
      G.col(static_cast<Eigen::Index>(c)) = sign[c] * q.Pu.row(act[c]).transpose();
    const Eigen::VectorXd mu = G.completeOrthogonalDecomposition().solve(-grad);
    resid += G * mu;
    if (mu.minCoeff() < -1e-9 * (1 + mu.cwiseAbs().maxCoeff())) return "a multiplier of the wrong sign";
  }
  if (resid.cwiseAbs().maxCoeff() >= 1e-8 * (1 + grad.cwiseAbs().maxCoeff())) return "not stationary";
  return "";
}

TEST(Mpc, EveryQpOfTheWalkIsProblem15ByItsKktConditions) {
  // The qp closed loop with a 1% push; at every tick the MPC's jerk sequence (from its predicted
  // horizon: j_i = (a_{i+1} - a_i) / d_i) must be the optimum of (15) built above. The check can
  // fail: the same jerks against (15) with the inset 1 mm larger or smaller must fail it at
  // every tick where a bound is active.
  auto mp = MpcParams::defaults(Scheme::Qp);
  const SupportSchedule sched = makeWalk(WalkParams{});
  Mpc mpc(mp);
  mpc.setSchedule(sched);
  MpcParams tighter = mp, looser = mp;
  tighter.inset += 0.001;
  looser.inset -= 0.001;
  State x = State::Zero(), y = State::Zero();
  MpcResult out;
  Push push;
  push.fraction = 0.01;
  push.direction = -1;
  int checked = 0, active_rows = 0, with_active = 0, mutants_passed = 0;
  for (std::int64_t k = 0; k < 2000; ++k) {
    if (k == 500) y(1) += push.deltaV(9.81);
    ASSERT_EQ(mpc.step(k, x, y, out), MpcStatus::Ok) << "tick " << k;
    const auto& h = mpc.horizon();
    ASSERT_EQ(h.size, mp.N + 1);
    for (Axis axis : {Axis::X, Axis::Y}) {
      const Qp15 q = buildQp15(mp, sched, k, axis);
      const State& s0 = axis == Axis::X ? x : y;
      Eigen::VectorXd J(mp.N);
      for (int i = 0; i < mp.N; ++i) {
        const auto& a = axis == Axis::X ? h.x : h.y;
        J(i) = (a[static_cast<std::size_t>(i + 1)](2) - a[static_cast<std::size_t>(i)](2)) / q.d[static_cast<std::size_t>(i)];
      }
      int active = 0;
      ASSERT_EQ(kktViolation(q, s0, J, active), "") << "tick " << k << (axis == Axis::X ? " x" : " y");
      active_rows += active;
      ++checked;
      if (active == 0) continue;
      ++with_active;
      for (const MpcParams* m : {&tighter, &looser}) {
        int unused = 0;
        if (kktViolation(buildQp15(*m, sched, k, axis), s0, J, unused).empty()) {
          ++mutants_passed;
          ADD_FAILURE() << "tick " << k << ": the jerks are also optimal with the inset " << 1e3 * m->inset << " mm";
        }
      }
    }
    x = integrate(x, out.jerk_x, mp.control_period);
    y = integrate(y, out.jerk_y, mp.control_period);
  }
  std::printf("%d QPs checked, %d with active bounds (%d active rows); the inset changed by 1 mm: %d of %d still "
              "optimal\n", checked, with_active, active_rows, mutants_passed, 2 * with_active);
  EXPECT_EQ(checked, 4000);
  // The constraints bind (pure jerk minimization rides the limits), or the test proves little.
  EXPECT_GT(active_rows, 1000);
  EXPECT_GT(with_active, 1000);
  EXPECT_EQ(mutants_passed, 0);
}

// The smallest margin of the CoP inside the inset bounds at every 1 ms of a closed loop whose
// jerk per 5 ms tick comes from `jerkAt` (tick, y state) on the y axis, the x axis from the MPC.
template <class JerkY>
double closedLoopMarginAt1ms(const SupportSchedule& sched, double inset, JerkY jerkAt) {
  const LipmParams lp;
  State y = State::Zero();
  double worst = 1e9;
  for (std::int64_t k = 0; k < 2000; ++k) {
    const double j = jerkAt(k, y);
    for (int s = 1; s <= 5; ++s) {
      const State ys = integrate(y, j, 0.001 * s);
      const Box b = sched.boundsAt(0.005 * static_cast<double>(k) + 0.001 * s).inset(inset);
      worst = std::min({worst, cop(lp, ys) - b.y_min, b.y_max - cop(lp, ys)});
    }
    y = integrate(y, j, 0.005);
  }
  return worst;
}

TEST(Mpc, MovingGridLeaksBetweenItsSamplesFixedGridDoesNot) {
  // The design choice of the README: a grid fixed in absolute time, with the CoP constrained at
  // every plant tick of the first interval. A moving grid (samples at t + T, ..., t + NT, re-laid
  // every tick, constrained only there: the textbook (15)) never constrains the CoP of the time
  // it executes. Both run here in closed loop on the lateral axis of the canonical walk, and the
  // CoP is checked against the inset bounds at every 1 ms.
  const SupportSchedule sched = makeWalk(WalkParams{});
  const auto mp = MpcParams::defaults(Scheme::Qp);
  Mpc mpc(mp);
  mpc.setSchedule(sched);
  MpcResult out;
  State x = State::Zero();
  const double fixed = closedLoopMarginAt1ms(sched, mp.inset, [&](std::int64_t k, const State& y) {
    EXPECT_EQ(mpc.step(k, x, y, out), MpcStatus::Ok) << "tick " << k;
    x = integrate(x, out.jerk_x, mp.control_period);
    return out.jerk_y;
  });
  // The moving grid: min sum T j_i^2 (H = T I), rows from the recursion.
  const std::vector<double> d(static_cast<std::size_t>(mp.N), mp.T);
  std::vector<double> taus;
  for (int i = 1; i <= mp.N; ++i) taus.push_back(i * mp.T);
  Eigen::MatrixXd Px, Pu;
  reference::copRows(mp.lipm, d, taus, Px, Pu);
  qp::DenseQp solver(mp.N, mp.N);
  solver.setHessian(mp.T * Eigen::MatrixXd::Identity(mp.N, mp.N));
  Eigen::VectorXd lb(mp.N), ub(mp.N);
  const Eigen::VectorXd g = Eigen::VectorXd::Zero(mp.N);
  const double moving = closedLoopMarginAt1ms(sched, mp.inset, [&](std::int64_t k, const State& y) {
    const Eigen::VectorXd offset = Px * y;
    for (int i = 0; i < mp.N; ++i) {
      const Box b = sched.sampleBounds(0.005 * static_cast<double>(k) + taus[static_cast<std::size_t>(i)], 1e-7)
                        .inset(mp.inset);
      lb(i) = b.y_min - offset(i);
      ub(i) = b.y_max - offset(i);
    }
    EXPECT_EQ(solver.solve(g, Pu, lb, ub), qp::Status::Solved) << "tick " << k;
    return solver.x()(0);
  });
  std::printf("smallest CoP margin inside the inset bounds at 1 ms: fixed grid %.3g m, moving grid %.3g m\n", fixed,
              moving);
  EXPECT_GE(fixed, -1e-9);
  EXPECT_LT(moving, -1e-3) << "the moving grid was expected to leave the inset bounds by more than 1 mm";
}

// Whether (15) built above, with every bound widened by `widen` [m], has a solution.
bool feasible(const Qp15& q, const State& s0, double widen) {
  const auto n = static_cast<int>(q.d.size());
  qp::DenseQp solver(n, static_cast<int>(q.lo.size()));
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) H(i, i) = q.d[static_cast<std::size_t>(i)];
  solver.setHessian(H);
  const Eigen::VectorXd off = q.Px * s0;
  const Eigen::VectorXd lb = (q.lo - off).array() - widen, ub = (q.hi - off).array() + widen;
  const qp::Status st = solver.solve(Eigen::VectorXd::Zero(n), q.Pu, lb, ub);
  EXPECT_TRUE(st == qp::Status::Solved || st == qp::Status::Infeasible) << qp::to_string(st);
  return st == qp::Status::Solved;
}

TEST(Mpc, InfeasibleQpSpendsTheInsetBeforeTheFeet) {
  // A push beyond what the qp walk survives (4.5%, toward +y at the start of the first single
  // support) makes (15) infeasible. README: the bounds are widened step by step, spending the
  // 4 cm inset first: the widenings tried are 1, 2, 4 cm (within the inset), then 8 and 16 cm
  // (into and past the feet), and the first that solves is used. Checked at every tick against
  // (15) built here: the widening the MPC reports is the smallest of that sequence under which
  // this formulation is feasible (on the worse axis); none feasible means Failed.
  const auto mp = MpcParams::defaults(Scheme::Qp);
  const SupportSchedule sched = makeWalk(WalkParams{});
  Mpc mpc(mp);
  mpc.setSchedule(sched);
  State x = State::Zero(), y = State::Zero();
  MpcResult out;
  Push push;
  push.fraction = 0.045;
  const std::vector<double> widenings = {0.0, 0.01, 0.02, 0.04, 0.08, 0.16};
  int relaxed = 0, within_inset = 0, failed = 0;
  for (std::int64_t k = 0; k < 2000; ++k) {
    if (k == 500) y(1) += push.deltaV(9.81);
    const MpcStatus st = mpc.step(k, x, y, out);
    ASSERT_NE(st, MpcStatus::InvalidInput);
    std::size_t need = 0;
    bool none = false;
    for (Axis axis : {Axis::X, Axis::Y}) {
      const Qp15 q = buildQp15(mp, sched, k, axis);
      std::size_t w = 0;
      while (w < widenings.size() && !feasible(q, axis == Axis::X ? x : y, widenings[w])) ++w;
      if (w == widenings.size()) none = true;
      else need = std::max(need, w);
    }
    if (none) {
      EXPECT_EQ(st, MpcStatus::Failed) << "tick " << k;
      ++failed;
    } else if (need == 0) {
      EXPECT_EQ(st, MpcStatus::Ok) << "tick " << k;
    } else {
      ASSERT_EQ(st, MpcStatus::Relaxed) << "tick " << k;
      EXPECT_NEAR(out.relaxed_by, widenings[need], 1e-12) << "tick " << k;
      ++relaxed;
      within_inset += widenings[need] <= mp.inset + 1e-12 ? 1 : 0;
    }
    x = integrate(x, out.jerk_x, mp.control_period);
    y = integrate(y, out.jerk_y, mp.control_period);
  }
  std::printf("push 4.5%%: %d relaxed ticks (%d within the inset), %d failed\n", relaxed, within_inset, failed);
  EXPECT_GT(within_inset, 0) << "the inset was never spent on its own";
  EXPECT_GT(relaxed, within_inset) << "the relaxation never went past the inset";
}

}  // namespace
}  // namespace walk::lipm
