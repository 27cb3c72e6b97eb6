// No allocation in the control loop: the MPC step (qp, preview and adaptive) and the QP solve under Eigen's
// runtime malloc guard. This translation unit and the library sources compiled into this test
// define EIGEN_RUNTIME_NO_MALLOC, so every Eigen allocation on these paths is checked.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "compile with EIGEN_RUNTIME_NO_MALLOC"
#endif
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "lipm/mpc.hpp"

namespace walk::lipm {
namespace {

void runNoMalloc(Scheme s) {
  Mpc mpc(MpcParams::defaults(s));
  mpc.setSchedule(makeWalk(WalkParams{}));
  State x = State::Zero(), y = State::Zero();
  MpcResult out;
  for (std::int64_t k = 0; k < 1200; ++k) {
    if (k == 500) y(1) += 0.5;
    Eigen::internal::set_is_malloc_allowed(false);
    const MpcStatus st = mpc.step(k, x, y, out);
    Eigen::internal::set_is_malloc_allowed(true);
    // The push makes the qp infeasible for a while: the relaxation path is covered too.
    ASSERT_TRUE(st == MpcStatus::Ok || st == MpcStatus::Relaxed || st == MpcStatus::Failed) << to_string(st);
    x = integrate(x, out.jerk_x, 0.005);
    y = integrate(y, out.jerk_y, 0.005);
  }
}

TEST(NoMalloc, QpStep) { runNoMalloc(Scheme::Qp); }
TEST(NoMalloc, PreviewStep) { runNoMalloc(Scheme::Preview); }
TEST(NoMalloc, AdaptiveStep) { runNoMalloc(Scheme::Adaptive); }
TEST(NoMalloc, GuardIsActive) {
  // The guard must really fire, or the tests above prove nothing.
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_DEATH({ Eigen::VectorXd v(100); v.setZero(); }, "");
  Eigen::internal::set_is_malloc_allowed(true);
}

}  // namespace
}  // namespace walk::lipm
