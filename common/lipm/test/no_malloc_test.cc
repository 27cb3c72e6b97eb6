// No allocation in the control loop: the MPC step (qp, preview and adaptive) and the QP solve under Eigen's
// runtime malloc guard. This translation unit and the library sources compiled into this test
// define EIGEN_RUNTIME_NO_MALLOC, so every Eigen allocation on these paths is checked.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "compile with EIGEN_RUNTIME_NO_MALLOC"
#endif
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <map>

#include "common/lipm/mpc.hpp"

namespace walk::lipm {
namespace {

// Runs 1200 MPC steps under the malloc guard with a push of 0.5 m/s at tick 500; returns how
// many steps ended with each status.
std::map<MpcStatus, int> runNoMalloc(Scheme s) {
  Mpc mpc(MpcParams::defaults(s));
  mpc.setSchedule(makeWalk(WalkParams{}));
  State x = State::Zero(), y = State::Zero();
  MpcResult out;
  std::map<MpcStatus, int> count;
  double relaxed_by = 0;
  for (std::int64_t k = 0; k < 1200; ++k) {
    if (k == 500) y(1) += 0.5;
    Eigen::internal::set_is_malloc_allowed(false);
    const MpcStatus st = mpc.step(k, x, y, out);
    Eigen::internal::set_is_malloc_allowed(true);
    ++count[st];
    if (st == MpcStatus::Relaxed) relaxed_by = std::max(relaxed_by, out.relaxed_by);
    x = integrate(x, out.jerk_x, 0.005);
    y = integrate(y, out.jerk_y, 0.005);
  }
  if (count.count(MpcStatus::Relaxed)) {
    EXPECT_GT(relaxed_by, 0.0) << "relaxed without widening the bounds";
  }
  return count;
}

TEST(NoMalloc, QpStep) {
  // The push (0.5 m/s moves the capture point by 14 cm, more than the 6 cm between the inset
  // limits) makes the QP infeasible: the relaxation path (bounds widened, solved again) must
  // have run under the guard, and the steps before the push solve plainly.
  const auto count = runNoMalloc(Scheme::Qp);
  EXPECT_GE(count.count(MpcStatus::Ok) ? count.at(MpcStatus::Ok) : 0, 500);
  EXPECT_GT(count.count(MpcStatus::Relaxed) ? count.at(MpcStatus::Relaxed) : 0, 0) << "the relaxation path never ran";
  EXPECT_EQ(count.count(MpcStatus::InvalidInput) + count.count(MpcStatus::NoSchedule), 0u);
}
TEST(NoMalloc, PreviewStep) {
  // Preview has no constraints: every step is Ok.
  const auto count = runNoMalloc(Scheme::Preview);
  ASSERT_EQ(count.size(), 1u);
  EXPECT_EQ(count.begin()->first, MpcStatus::Ok);
  EXPECT_EQ(count.begin()->second, 1200);
}
TEST(NoMalloc, AdaptiveStep) {
  // Footsteps and timing as decisions: every step of the same pushed walk runs under the guard.
  const auto count = runNoMalloc(Scheme::Adaptive);
  EXPECT_EQ(count.count(MpcStatus::InvalidInput) + count.count(MpcStatus::NoSchedule), 0u);
}
TEST(NoMalloc, GuardIsActive) {
  // The guard must really fire, or the tests above prove nothing.
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_DEATH({ Eigen::VectorXd v(100); v.setZero(); }, "");
  Eigen::internal::set_is_malloc_allowed(true);
}

}  // namespace
}  // namespace walk::lipm
