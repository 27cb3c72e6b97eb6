// The adaptive scheme against the physical limit of its class (adaptive footsteps and timing,
// true soles, from its own pre-push capture point): it survives a push a margin below the LP's
// limit and, since no controller can beat the LP, falls a margin above it.
#include <gtest/gtest.h>

#include <cmath>

#include "common/lipm/simulate.hpp"
#include "common/viability/viability.hpp"

namespace walk {
namespace {

TEST(AdaptiveLimit, SurvivesBelowAndFallsAboveThePhysicalLimit) {
  lipm::LipmRunConfig c;
  c.mpc = lipm::MpcParams::defaults(lipm::Scheme::Adaptive);
  c.mpc.predict_horizon = false;
  // The pre-push capture point: the unpushed closed loop up to the push tick.
  c.duration = 2.5;
  const auto pre = lipm::runLipmWalk(c).ticks.back();
  const double omega = std::sqrt(c.mpc.lipm.gravity / c.mpc.lipm.com_height);
  const double xi_y = pre.y(0) + pre.y(1) / omega;
  viability::Problem prob;
  const double v1 = std::sqrt(2.0 * prob.lipm.gravity * 0.5);
  const double limit =
      viability::largestPush(prob, viability::FootstepClass::StepsAndTiming, lipm::Axis::Y, 1, xi_y) / v1;
  ASSERT_GT(limit, 0.1);
  c.duration = 10.0;
  c.push.time = 2.5;
  c.push.setDirection("+y");
  c.push.fraction = 0.75 * limit;
  EXPECT_TRUE(lipm::runLipmWalk(c).summary.survived) << "push " << c.push.fraction << " limit " << limit;
  c.push.fraction = limit + 0.03;
  EXPECT_FALSE(lipm::runLipmWalk(c).summary.survived) << "push " << c.push.fraction << " limit " << limit;
}

}  // namespace
}  // namespace walk
