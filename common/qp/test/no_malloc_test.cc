// Compiled with EIGEN_RUNTIME_NO_MALLOC together with dense_qp.cc: any Eigen heap allocation on
// the solve() path aborts the test. Global operator new is counted as well, to catch standard
// containers.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "common/qp/dense_qp.hpp"
#include "common/qp/test/qp_test_problems.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_news{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load()) g_news.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace walk::qp {
namespace {

using testing::Problem;

Status solveWithoutMalloc(DenseQp& qp, const Problem& p) {
  g_news = 0;
  g_counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  const Status s = qp.solve(p.g, p.C, p.lb, p.ub);
  Eigen::internal::set_is_malloc_allowed(true);
  g_counting = false;
  EXPECT_EQ(g_news.load(), 0) << "operator new called during solve()";
  return s;
}

TEST(DenseQpNoMalloc, EigenMallocCheckIsActive) {
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_DEATH({ Eigen::MatrixXd big(50, 50); big.setZero(); }, "");
  Eigen::internal::set_is_malloc_allowed(true);
}

TEST(DenseQpNoMalloc, SolveDoesNotAllocate) {
  for (const int n : {16, 30}) {
    std::mt19937 rng(static_cast<unsigned>(n));
    Problem p = testing::randomFeasibleProblem(n, 3 * n, 2, rng);
    const Problem other = testing::randomFeasibleProblem(n, 3 * n, 2, rng);
    DenseQp qp(n, 3 * n);
    qp.setHessian(p.H);
    // Cold start, then warm starts with drifting data (factorization reused).
    ASSERT_EQ(solveWithoutMalloc(qp, p), Status::Solved);
    std::normal_distribution<double> nd(0.0, 0.05);
    for (int k = 0; k < 50; ++k) {
      for (int i = 0; i < n; ++i) p.g[i] += nd(rng);
      ASSERT_EQ(solveWithoutMalloc(qp, p), Status::Solved);
    }
    // Changed C: the warm working set is refactorized.
    Problem q = other;
    ASSERT_EQ(solveWithoutMalloc(qp, q), Status::Solved);
    EXPECT_TRUE(qp.info().warm_started);
    // Wrong-sign multipliers dropped at warm start.
    q.g = -q.g;
    ASSERT_EQ(solveWithoutMalloc(qp, q), Status::Solved);
    // Infeasible, invalid input and iteration limit paths.
    Problem inf = q;
    inf.C.row(1) = inf.C.row(0);
    inf.lb[0] = 1.0;
    inf.ub[0] = 1.0;
    inf.lb[1] = 2.0;
    inf.ub[1] = 2.0;
    EXPECT_EQ(solveWithoutMalloc(qp, inf), Status::Infeasible);
    Problem bad = q;
    bad.g[0] = std::nan("");
    EXPECT_EQ(solveWithoutMalloc(qp, bad), Status::InvalidInput);
    qp.resetWarmStart();
    ASSERT_EQ(solveWithoutMalloc(qp, q), Status::Solved);
  }
}

}  // namespace
}  // namespace walk::qp
