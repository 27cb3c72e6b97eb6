#include "common/qp/dense_qp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/qp/test/qp_test_problems.hpp"

namespace walk::qp {
namespace {

using testing::kInf;
using testing::Problem;

// KKT conditions of the QP checked from the problem data alone, with the sign convention of
// DenseQp::lambda().
void expectKkt(const Problem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
               double tol) {
  const Eigen::VectorXd cx = p.C * x;
  const Eigen::VectorXd stat = p.H * x + p.g + p.C.transpose() * lambda;
  EXPECT_LE(stat.lpNorm<Eigen::Infinity>(), tol) << "stationarity";
  for (int i = 0; i < p.C.rows(); ++i) {
    EXPECT_GE(cx[i], p.lb[i] - tol) << "row " << i << " below lb";
    EXPECT_LE(cx[i], p.ub[i] + tol) << "row " << i << " above ub";
    const bool eq = p.lb[i] == p.ub[i];
    if (!eq) {
      if (lambda[i] > tol) {
        EXPECT_NEAR(cx[i], p.ub[i], tol) << "row " << i << ": lambda > 0 needs the upper bound";
      }
      if (lambda[i] < -tol) {
        EXPECT_NEAR(cx[i], p.lb[i], tol) << "row " << i << ": lambda < 0 needs the lower bound";
      }
    }
    // Complementarity: lambda_i times the distance to the bound its sign refers to.
    const double bound = lambda[i] >= 0.0 ? p.ub[i] : p.lb[i];
    if (lambda[i] != 0.0) {
      ASSERT_TRUE(std::isfinite(bound)) << "row " << i << " multiplier on an infinite bound";
      EXPECT_LE(std::abs(lambda[i] * (cx[i] - bound)), tol) << "row " << i << " complementarity";
    }
  }
}

// Independent reference for small problems: enumerate every assignment of rows to
// {inactive, lower, upper} (equality rows always active), solve the equality-constrained KKT
// system with FullPivLU and keep the best point that is primal and dual feasible.
struct BruteForceResult {
  bool found = false;
  Eigen::VectorXd x;
  double objective = kInf;
};

BruteForceResult bruteForce(const Problem& p) {
  const int n = static_cast<int>(p.H.rows());
  const int m = static_cast<int>(p.C.rows());
  const double tol = 1e-9;
  BruteForceResult best;
  int combos = 1;
  for (int i = 0; i < m; ++i) combos *= 3;
  for (int code = 0; code < combos; ++code) {
    std::vector<int> side(static_cast<std::size_t>(m));
    int c = code;
    bool skip = false;
    for (int i = 0; i < m; ++i) {
      side[static_cast<std::size_t>(i)] = c % 3;  // 0 inactive, 1 lower, 2 upper
      c /= 3;
      const int s = side[static_cast<std::size_t>(i)];
      const bool eq = p.lb[i] == p.ub[i];
      if (eq && s != 1) skip = true;  // an equality is always active, once
      if (s == 1 && !std::isfinite(p.lb[i])) skip = true;
      if (s == 2 && !std::isfinite(p.ub[i])) skip = true;
    }
    if (skip) continue;
    std::vector<int> act;
    for (int i = 0; i < m; ++i)
      if (side[static_cast<std::size_t>(i)] != 0) act.push_back(i);
    const int q = static_cast<int>(act.size());
    if (q > n) continue;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + q, n + q);
    Eigen::VectorXd rhs(n + q);
    K.topLeftCorner(n, n) = p.H;
    rhs.head(n) = -p.g;
    for (int k = 0; k < q; ++k) {
      const int i = act[static_cast<std::size_t>(k)];
      K.block(n + k, 0, 1, n) = p.C.row(i);
      K.block(0, n + k, n, 1) = p.C.row(i).transpose();
      rhs[n + k] = side[static_cast<std::size_t>(i)] == 1 ? p.lb[i] : p.ub[i];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (lu.rank() < n + q) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    const Eigen::VectorXd cx = p.C * x;
    bool ok = true;
    for (int i = 0; i < m && ok; ++i) ok = cx[i] >= p.lb[i] - tol && cx[i] <= p.ub[i] + tol;
    for (int k = 0; k < q && ok; ++k) {
      const int i = act[static_cast<std::size_t>(k)];
      if (p.lb[i] == p.ub[i]) continue;
      const double l = sol[n + k];
      ok = side[static_cast<std::size_t>(i)] == 1 ? l <= tol : l >= -tol;
    }
    if (!ok) continue;
    const double f = testing::objective(p, x);
    if (f < best.objective) {
      best.found = true;
      best.objective = f;
      best.x = x;
    }
  }
  return best;
}

DenseQp makeSolver(const Problem& p, Settings s = {}) {
  DenseQp qp(static_cast<int>(p.H.rows()), static_cast<int>(p.C.rows()), s);
  qp.setHessian(p.H);
  return qp;
}

TEST(DenseQp, OneDimensionalBoundsGiveClosedFormAndSignConvention) {
  // minimize 1/2 x^2 - 2 x  s.t.  x <= 1: x = 1, H x + g + lambda = 0 gives lambda = +1.
  Problem p;
  p.H = Eigen::MatrixXd::Identity(1, 1);
  p.g = Eigen::VectorXd::Constant(1, -2.0);
  p.C = Eigen::MatrixXd::Ones(1, 1);
  p.lb = Eigen::VectorXd::Constant(1, -kInf);
  p.ub = Eigen::VectorXd::Constant(1, 1.0);
  DenseQp qp = makeSolver(p);
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  EXPECT_NEAR(qp.x()[0], 1.0, 1e-14);
  EXPECT_NEAR(qp.lambda()[0], 1.0, 1e-14);
  ASSERT_EQ(qp.activeSetSize(), 1);
  EXPECT_EQ(qp.activeConstraint(0).row, 0);
  EXPECT_EQ(qp.activeConstraint(0).bound, Bound::Upper);

  // minimize 1/2 x^2 + 2 x  s.t.  x >= -1: x = -1, lambda = -1.
  p.g[0] = 2.0;
  p.lb[0] = -1.0;
  p.ub[0] = kInf;
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  EXPECT_NEAR(qp.x()[0], -1.0, 1e-14);
  EXPECT_NEAR(qp.lambda()[0], -1.0, 1e-14);
  EXPECT_EQ(qp.activeConstraint(0).bound, Bound::Lower);

  // Inactive bounds: unconstrained minimum x = -2, lambda = 0.
  p.lb[0] = -5.0;
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  EXPECT_NEAR(qp.x()[0], -2.0, 1e-14);
  EXPECT_EQ(qp.lambda()[0], 0.0);
  EXPECT_EQ(qp.activeSetSize(), 0);
}

TEST(DenseQp, UnconstrainedMatchesLinearSolve) {
  std::mt19937 rng(7);
  Problem p = testing::randomFeasibleProblem(16, 32, 0, rng);
  p.lb.setConstant(-kInf);
  p.ub.setConstant(kInf);
  DenseQp qp = makeSolver(p);
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  const Eigen::VectorXd ref = p.H.ldlt().solve(-p.g);
  EXPECT_LE((qp.x() - ref).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_EQ(qp.info().iterations, 0);
  // No constraint rows at all.
  DenseQp none(16, 0);
  none.setHessian(p.H);
  const Eigen::MatrixXd C0(0, 16);
  const Eigen::VectorXd b0(0);
  ASSERT_EQ(none.solve(p.g, C0, b0, b0), Status::Solved);
  EXPECT_LE((none.x() - ref).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_EQ(none.lambda().size(), 0);
}

class RandomKkt : public ::testing::TestWithParam<int> {};

TEST_P(RandomKkt, SatisfiesKktConditions) {
  const int n = GetParam();
  int total_active = 0;
  int total_eq = 0;
  for (int seed = 0; seed < 40; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(1000 * n + seed));
    const int m = (seed % 3 + 1) * n;  // n, 2n, 3n
    const int n_eq = seed % 4 == 0 ? 0 : std::min(n / 3 + 1, seed % 5);
    const Problem p = testing::randomFeasibleProblem(n, m, n_eq, rng);
    DenseQp qp = makeSolver(p);
    ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved) << "seed " << seed;
    SCOPED_TRACE("n " + std::to_string(n) + " m " + std::to_string(m) + " seed " +
                 std::to_string(seed));
    expectKkt(p, qp.x(), qp.lambda(), 1e-9);
    const Info& info = qp.info();
    EXPECT_LE(info.primal_residual, 1e-9);
    EXPECT_LE(info.dual_residual, 1e-9);
    EXPECT_LE(info.complementarity, 1e-9);
    EXPECT_EQ(info.active_constraints, qp.activeSetSize());
    EXPECT_FALSE(info.warm_started);
    total_active += qp.activeSetSize();
    total_eq += n_eq;
  }
  // The generator must actually produce constrained problems, not just equalities.
  EXPECT_GT(total_active, total_eq + 40);
}

INSTANTIATE_TEST_SUITE_P(Sizes, RandomKkt, ::testing::Values(5, 16, 30));

TEST(DenseQp, MatchesBruteForceActiveSetEnumeration) {
  int feasible = 0;
  int infeasible = 0;
  for (int seed = 0; seed < 300; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    const int n = 2 + seed % 3;      // 2..4
    const int m = 3 + seed % 4;      // 3..6
    Problem p;
    if (seed % 3 == 0) {
      // Arbitrary bounds: feasible or not.
      p = testing::randomFeasibleProblem(n, m, 0, rng);
      std::uniform_real_distribution<double> u(-2.0, 2.0);
      std::uniform_real_distribution<double> w(0.0, 0.5);
      for (int i = 0; i < m; ++i) {
        p.lb[i] = u(rng);
        p.ub[i] = p.lb[i] + w(rng);
      }
    } else {
      p = testing::randomFeasibleProblem(n, m, seed % 5 == 0 ? 1 : 0, rng);
    }
    const BruteForceResult ref = bruteForce(p);
    DenseQp qp = makeSolver(p);
    const Status st = qp.solve(p.g, p.C, p.lb, p.ub);
    SCOPED_TRACE("seed " + std::to_string(seed));
    if (ref.found) {
      ++feasible;
      ASSERT_EQ(st, Status::Solved);
      EXPECT_LE((qp.x() - ref.x).lpNorm<Eigen::Infinity>(), 1e-8);
      EXPECT_NEAR(testing::objective(p, qp.x()), ref.objective, 1e-9);
    } else {
      ++infeasible;
      EXPECT_EQ(st, Status::Infeasible);
    }
  }
  EXPECT_GT(feasible, 150);
  EXPECT_GT(infeasible, 10);
}

// Slowly varying sequence as in the MPC: g drifts, and the bounds follow a drifting point x_f
// inside the feasible set, so that every problem of the sequence stays feasible.
void perturb(Problem& p, std::mt19937& rng, double scale) {
  std::normal_distribution<double> nd(0.0, scale);
  for (int i = 0; i < p.g.size(); ++i) p.g[i] += nd(rng);
  Eigen::VectorXd dx(p.g.size());
  for (int i = 0; i < dx.size(); ++i) dx[i] = 0.2 * nd(rng);
  const Eigen::VectorXd shift = p.C * dx;
  for (int i = 0; i < p.lb.size(); ++i) {
    if (std::isfinite(p.lb[i])) p.lb[i] += shift[i];
    if (std::isfinite(p.ub[i])) p.ub[i] += shift[i];
  }
}

TEST(DenseQp, WarmStartMatchesColdStartWithFewerIterations) {
  for (const int n : {5, 16, 30}) {
    std::mt19937 rng(static_cast<unsigned>(77 + n));
    Problem p = testing::randomFeasibleProblem(n, 3 * n, n / 5, rng);
    Settings cold_settings;
    cold_settings.warm_start = false;
    DenseQp warm = makeSolver(p);
    DenseQp cold = makeSolver(p, cold_settings);
    long warm_iter = 0;
    long cold_iter = 0;
    int warm_started = 0;
    const int steps = 200;
    for (int k = 0; k < steps; ++k) {
      perturb(p, rng, 0.02);
      ASSERT_EQ(warm.solve(p.g, p.C, p.lb, p.ub), Status::Solved) << "n " << n << " k " << k;
      ASSERT_EQ(cold.solve(p.g, p.C, p.lb, p.ub), Status::Solved) << "n " << n << " k " << k;
      EXPECT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9) << "n " << n << " k " << k;
      EXPECT_LE((warm.lambda() - cold.lambda()).lpNorm<Eigen::Infinity>(), 1e-8);
      EXPECT_FALSE(cold.info().warm_started);
      warm_started += warm.info().warm_started ? 1 : 0;
      warm_iter += warm.info().iterations;
      cold_iter += cold.info().iterations;
    }
    EXPECT_GE(warm_started, steps - 1);
    EXPECT_LT(warm_iter, cold_iter) << "n " << n;
    EXPECT_LT(static_cast<double>(warm_iter) / steps, 2.5) << "n " << n;
    // The same problem again: the warm working set is optimal, nothing changes.
    ASSERT_EQ(warm.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
    EXPECT_EQ(warm.info().iterations, 0);
  }
}

TEST(DenseQp, WarmStartSurvivesChangedConstraintMatrixAndBounds) {
  const int n = 16;
  const int m = 48;
  std::mt19937 rng(5);
  Problem p = testing::randomFeasibleProblem(n, m, 2, rng);
  // A small set of constraint matrices, all feasible for the same bound pattern.
  std::vector<Problem> set;
  for (int k = 0; k < 3; ++k) set.push_back(testing::randomFeasibleProblem(n, m, 2, rng));
  Settings cold_settings;
  cold_settings.warm_start = false;
  DenseQp warm = makeSolver(p);
  DenseQp cold = makeSolver(p, cold_settings);
  for (int k = 0; k < 60; ++k) {
    Problem q = set[static_cast<std::size_t>(k % 3)];
    q.H = p.H;
    if (k % 7 == 3) {
      // Bounds that were active may disappear.
      for (int i = 2; i < m; i += 3) q.lb[i] = -kInf;
    }
    ASSERT_EQ(warm.solve(q.g, q.C, q.lb, q.ub), Status::Solved) << k;
    ASSERT_EQ(cold.solve(q.g, q.C, q.lb, q.ub), Status::Solved) << k;
    EXPECT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9) << k;
    expectKkt(q, warm.x(), warm.lambda(), 1e-9);
  }
}

TEST(DenseQp, ResetWarmStartForgetsWorkingSet) {
  std::mt19937 rng(9);
  const Problem p = testing::randomFeasibleProblem(16, 48, 0, rng);
  DenseQp qp = makeSolver(p);
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  const int cold_iterations = qp.info().iterations;
  ASSERT_GT(qp.activeSetSize(), 0);
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  EXPECT_TRUE(qp.info().warm_started);
  qp.resetWarmStart();
  EXPECT_EQ(qp.activeSetSize(), 0);
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  EXPECT_FALSE(qp.info().warm_started);
  EXPECT_EQ(qp.info().iterations, cold_iterations);
}

TEST(DenseQp, WarmStartDropsWrongSignMultipliers) {
  // x in R^2, minimize 1/2|x|^2 + g'x with x_i <= 0.5. First g pushes both bounds active, then
  // g is flipped: the warm working set has wrong-sign multipliers and must be dropped.
  Problem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.C = Eigen::MatrixXd::Identity(2, 2);
  p.lb = Eigen::VectorXd::Constant(2, -kInf);
  p.ub = Eigen::VectorXd::Constant(2, 0.5);
  p.g = Eigen::VectorXd::Constant(2, -3.0);
  DenseQp qp = makeSolver(p);
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  EXPECT_EQ(qp.activeSetSize(), 2);
  p.g.setConstant(3.0);
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  EXPECT_TRUE(qp.info().warm_started);
  EXPECT_EQ(qp.activeSetSize(), 0);
  EXPECT_LE((qp.x() + p.g).norm(), 1e-14);
  EXPECT_EQ(qp.info().iterations, 2);
}

TEST(DenseQp, DetectsInfeasibleProblems) {
  // Contradictory bounds through two parallel rows: x0 + x1 >= 1 and x0 + x1 <= 0.
  Problem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::VectorXd::Zero(2);
  p.C.resize(2, 2);
  p.C << 1, 1, 1, 1;
  p.lb.resize(2);
  p.ub.resize(2);
  p.lb << 1, -kInf;
  p.ub << kInf, 0;
  DenseQp qp = makeSolver(p);
  EXPECT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Infeasible);
  EXPECT_GT(qp.info().primal_residual, 0.1);

  // Inconsistent equalities.
  p.lb << 1, 2;
  p.ub << 1, 2;
  EXPECT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Infeasible);

  // Empty triangle: x0 >= 1, x1 >= 1, x0 + x1 <= 1.
  Problem t;
  t.H = Eigen::MatrixXd::Identity(2, 2);
  t.g = Eigen::VectorXd::Zero(2);
  t.C.resize(3, 2);
  t.C << 1, 0, 0, 1, 1, 1;
  t.lb.resize(3);
  t.ub.resize(3);
  t.lb << 1, 1, -kInf;
  t.ub << kInf, kInf, 1;
  DenseQp tri = makeSolver(t);
  EXPECT_EQ(tri.solve(t.g, t.C, t.lb, t.ub), Status::Infeasible);
  // A zero row whose bounds exclude 0.
  t.C.row(2).setZero();
  t.lb << -kInf, -kInf, 0.5;
  t.ub << kInf, kInf, kInf;
  EXPECT_EQ(tri.solve(t.g, t.C, t.lb, t.ub), Status::Infeasible);
  // After an infeasible problem a feasible one solves (cold) again.
  t.lb << 1, 1, -kInf;
  t.ub << kInf, kInf, 3;
  t.C.row(2) << 1, 1;
  ASSERT_EQ(tri.solve(t.g, t.C, t.lb, t.ub), Status::Solved);
  EXPECT_FALSE(tri.info().warm_started);
  EXPECT_NEAR(tri.x()[0], 1.0, 1e-12);
  EXPECT_NEAR(tri.x()[1], 1.0, 1e-12);
}

TEST(DenseQp, InvalidInputIsAStatus) {
  std::mt19937 rng(3);
  const Problem p = testing::randomFeasibleProblem(5, 10, 1, rng);
  DenseQp qp(5, 10);
  EXPECT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::NotSetUp);
  qp.setHessian(p.H);
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  const Eigen::VectorXd x_ok = qp.x();

  Problem bad = p;
  bad.g[2] = std::nan("");
  EXPECT_EQ(qp.solve(bad.g, bad.C, bad.lb, bad.ub), Status::InvalidInput);
  EXPECT_EQ(qp.info().status, Status::InvalidInput);
  EXPECT_EQ(qp.x(), x_ok);
  bad = p;
  bad.C(3, 1) = kInf;
  EXPECT_EQ(qp.solve(bad.g, bad.C, bad.lb, bad.ub), Status::InvalidInput);
  bad = p;
  bad.lb[4] = std::nan("");
  EXPECT_EQ(qp.solve(bad.g, bad.C, bad.lb, bad.ub), Status::InvalidInput);
  bad = p;
  bad.lb[4] = 1.0;
  bad.ub[4] = 0.0;
  EXPECT_EQ(qp.solve(bad.g, bad.C, bad.lb, bad.ub), Status::InvalidInput);
  bad = p;
  bad.lb[4] = kInf;
  bad.ub[4] = kInf;
  EXPECT_EQ(qp.solve(bad.g, bad.C, bad.lb, bad.ub), Status::InvalidInput);
  const Eigen::VectorXd g6 = Eigen::VectorXd::Zero(6);
  EXPECT_EQ(qp.solve(g6, p.C, p.lb, p.ub), Status::InvalidInput);
  const Eigen::MatrixXd C9 = p.C.topRows(9);
  EXPECT_EQ(qp.solve(p.g, C9, p.lb, p.ub), Status::InvalidInput);
  EXPECT_EQ(qp.solve(p.g, p.C, p.lb.head(9), p.ub), Status::InvalidInput);
  // The working set survives bad input.
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  EXPECT_TRUE(qp.info().warm_started);
  EXPECT_EQ(qp.info().iterations, 0);
}

TEST(DenseQp, MaxIterationsIsAStatus) {
  std::mt19937 rng(11);
  const Problem p = testing::randomFeasibleProblem(16, 48, 0, rng);
  DenseQp full = makeSolver(p);
  ASSERT_EQ(full.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  ASSERT_GT(full.info().iterations, 2);
  Settings s;
  s.max_iterations = 2;
  DenseQp qp = makeSolver(p, s);
  EXPECT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::MaxIterations);
  EXPECT_EQ(qp.info().iterations, 2);
}

std::string thrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(DenseQp, BadSetupThrowsNamingExpectedAndGot) {
  EXPECT_NE(thrownMessage([] { DenseQp(0, 3); }).find("expected n >= 1 variables, got n = 0"),
            std::string::npos);
  EXPECT_NE(thrownMessage([] { DenseQp(3, -1); }).find("got m = -1"), std::string::npos);
  Settings s;
  s.max_iterations = 0;
  EXPECT_NE(thrownMessage([&] { DenseQp(3, 3, s); }).find("max_iterations >= 1, got 0"),
            std::string::npos);

  DenseQp qp(3, 3);
  const std::string size_msg =
      thrownMessage([&] { qp.setHessian(Eigen::MatrixXd::Identity(2, 2)); });
  EXPECT_NE(size_msg.find("expected H of size 3 x 3, got 2 x 2"), std::string::npos) << size_msg;
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(3, 3);
  H(2, 2) = -1.0;
  EXPECT_NE(thrownMessage([&] { qp.setHessian(H); }).find("positive definite"),
            std::string::npos);
  H = Eigen::MatrixXd::Identity(3, 3);
  H(0, 1) = 0.5;
  EXPECT_NE(thrownMessage([&] { qp.setHessian(H); }).find("symmetric"), std::string::npos);
  H(0, 1) = std::nan("");
  EXPECT_NE(thrownMessage([&] { qp.setHessian(H); }).find("finite"), std::string::npos);
}

TEST(DenseQp, ToStringNamesEveryStatus) {
  EXPECT_STREQ(to_string(Status::Solved), "Solved");
  EXPECT_STREQ(to_string(Status::Infeasible), "Infeasible");
  EXPECT_STREQ(to_string(Status::MaxIterations), "MaxIterations");
  EXPECT_STREQ(to_string(Status::InvalidInput), "InvalidInput");
  EXPECT_STREQ(to_string(Status::NotSetUp), "NotSetUp");
}

TEST(DenseQp, RedundantConstraintsAreHandled) {
  // Duplicate rows and a row that is a combination of others, all active at the optimum.
  std::mt19937 rng(21);
  Problem p = testing::randomFeasibleProblem(6, 6, 0, rng);
  p.C.row(1) = p.C.row(0);
  p.lb[1] = p.lb[0];
  p.ub[1] = p.ub[0];
  p.C.row(2) = 2.0 * p.C.row(0);
  p.lb[2] = 2.0 * p.lb[0];
  p.ub[2] = 2.0 * p.ub[0];
  p.g = -50.0 * p.C.row(0).transpose();  // pushes row 0 to its upper bound
  DenseQp qp = makeSolver(p);
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  expectKkt(p, qp.x(), qp.lambda(), 1e-9);
  ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved);
  EXPECT_EQ(qp.info().iterations, 0);
}

}  // namespace
}  // namespace walk::qp

namespace walk::qp {
namespace {

// Closed loop of a LIPM MPC (the use case): every tick the QP of the measured state is solved,
// the first jerk applied; a lateral push at t = 1 s makes the CoP constraints bind. Warm and
// cold solves agree and satisfy the KKT conditions; warm solves need few iterations.
TEST(DenseQp, LipmMpcClosedLoopWarmEqualsCold) {
  for (const auto& [N, T] : {std::pair<int, double>{16, 0.1}, std::pair<int, double>{30, 0.05}}) {
    const testing::LipmQp mpc(N, T);
    Settings cold_settings;
    cold_settings.warm_start = false;
    DenseQp warm(N, N);
    DenseQp cold(N, N, cold_settings);
    warm.setHessian(mpc.H);
    cold.setHessian(mpc.H);
    Eigen::Vector3d x(0.0, 0.0, 0.0);
    Problem p;
    p.H = mpc.H;
    p.C = mpc.Pzu;
    long warm_iter = 0, cold_iter = 0, active = 0;
    int max_warm_iter = 0;
    const double dt = 0.005;
    const int ticks = 700;
    for (int k = 0; k < ticks; ++k) {
      const double t = k * dt;
      if (k == 200) x[1] += 0.2;  // pushes, m/s
      if (k == 400) x[1] -= 0.25;
      p.g = mpc.gradient(x);
      mpc.bounds(x, t, 0.03, 0.2, 1.4, p.lb, p.ub);
      ASSERT_EQ(warm.solve(p.g, p.C, p.lb, p.ub), Status::Solved) << "N " << N << " tick " << k;
      ASSERT_EQ(cold.solve(p.g, p.C, p.lb, p.ub), Status::Solved) << "N " << N << " tick " << k;
      const double scale = std::max(1.0, cold.x().lpNorm<Eigen::Infinity>());
      ASSERT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9 * scale)
          << "N " << N << " tick " << k;
      // Stationarity scaled by the size of the terms it balances.
      const double lscale = std::max(1.0, cold.lambda().lpNorm<Eigen::Infinity>());
      SCOPED_TRACE("N " + std::to_string(N) + " tick " + std::to_string(k));
      expectKkt(p, warm.x(), warm.lambda(), 1e-9 * lscale);
      warm_iter += warm.info().iterations;
      cold_iter += cold.info().iterations;
      max_warm_iter = std::max(max_warm_iter, warm.info().iterations);
      active += warm.activeSetSize();
      // Apply the first jerk for one control period of dt (the plant runs faster than T).
      const double u = warm.x()[0];
      x = Eigen::Vector3d(x[0] + dt * x[1] + dt * dt / 2 * x[2] + dt * dt * dt / 6 * u,
                          x[1] + dt * x[2] + dt * dt / 2 * u, x[2] + dt * u);
    }
    EXPECT_GT(active, 100);  // constraints do bind
    EXPECT_LT(warm_iter, cold_iter / 3) << "N " << N;
    EXPECT_LT(static_cast<double>(warm_iter) / ticks, 1.0) << "N " << N;
    std::printf("N %d: mean warm iterations %.3f (max %d), cold %.3f, mean active %.2f\n", N,
                static_cast<double>(warm_iter) / ticks, max_warm_iter,
                static_cast<double>(cold_iter) / ticks, static_cast<double>(active) / ticks);
  }
}

}  // namespace
}  // namespace walk::qp

namespace walk::qp {
namespace {

// Highly degenerate problems: small integer data, duplicated rows, zero-width bounds, rows
// active with zero multipliers. x = 0 is feasible by construction, so Infeasible is wrong.
TEST(DenseQp, DegenerateIntegerProblemsSatisfyKkt) {
  for (int seed = 0; seed < 3000; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_int_distribution<int> d3(-1, 1), d5(-2, 2), nn(2, 12);
    const int n = nn(rng);
    const int m = 3 * n;
    Problem p;
    p.H = seed % 2 ? testing::randomSpd(n, rng) : Eigen::MatrixXd::Identity(n, n);
    p.g.resize(n);
    for (int i = 0; i < n; ++i) p.g[i] = 2.0 * d5(rng);
    p.C.resize(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) p.C(i, j) = d3(rng);
    p.lb.resize(m);
    p.ub.resize(m);
    for (int i = 0; i < m; ++i) {
      const int a = d5(rng);
      p.lb[i] = a == 2 ? -kInf : -std::abs(a);
      p.ub[i] = std::abs(d5(rng));
      if (seed % 3 == 0 && i % 5 == 0) p.lb[i] = p.ub[i] = 0.0;
    }
    if (seed % 4 == 0) {
      for (int i = 1; i < m; i += 3) {
        p.C.row(i) = p.C.row(i - 1);
        p.lb[i] = p.lb[i - 1];
        p.ub[i] = p.ub[i - 1];
      }
    }
    DenseQp qp = makeSolver(p);
    ASSERT_EQ(qp.solve(p.g, p.C, p.lb, p.ub), Status::Solved) << "seed " << seed;
    SCOPED_TRACE("seed " + std::to_string(seed));
    expectKkt(p, qp.x(), qp.lambda(), 1e-9);
    // Warm start on a changed gradient agrees with a cold solve.
    Problem q = p;
    q.g[0] += 1.0;
    DenseQp cold = makeSolver(q);
    ASSERT_EQ(qp.solve(q.g, q.C, q.lb, q.ub), Status::Solved);
    ASSERT_EQ(cold.solve(q.g, q.C, q.lb, q.ub), Status::Solved);
    EXPECT_LE((qp.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9);
    if (HasFailure()) break;
  }
}

// The factorization kept across warm starts gives the same answers as one rebuilt every solve.
TEST(DenseQp, ReusedFactorizationMatchesRebuiltOne) {
  std::mt19937 rng(31);
  Problem p = testing::randomFeasibleProblem(30, 90, 3, rng);
  Settings rebuild;
  rebuild.refactorization_period = 0;
  DenseQp reuse = makeSolver(p);
  DenseQp fresh = makeSolver(p, rebuild);
  for (int k = 0; k < 2000; ++k) {
    perturb(p, rng, 0.01);
    ASSERT_EQ(reuse.solve(p.g, p.C, p.lb, p.ub), Status::Solved) << k;
    ASSERT_EQ(fresh.solve(p.g, p.C, p.lb, p.ub), Status::Solved) << k;
    ASSERT_LE((reuse.x() - fresh.x()).lpNorm<Eigen::Infinity>(), 1e-9) << k;
    ASSERT_EQ(reuse.info().iterations, fresh.info().iterations) << k;
  }
  expectKkt(p, reuse.x(), reuse.lambda(), 1e-9);
}

}  // namespace
}  // namespace walk::qp
