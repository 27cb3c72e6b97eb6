// walk-wbc's conversions: the CoM reference between MPC ticks against the cart-table model's own
// integrator, plan validation, footstep plan conversion.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lipm/lipm_model.hpp"
#include "service/service.hpp"
#include "services/wbc/wbc_service.hpp"

namespace walk::wbc {
namespace {

using service::vec3;

msg::ComPlan makePlan() {
  msg::ComPlan p;
  p.tick(100);
  p.time(0.1);
  p.jerk(vec3(3.0, -7.0, 0.0));
  p.control_period(0.005);
  msg::HorizonSample h;
  h.t(0.1);
  h.com_position(vec3(0.01, -0.02, 0.8));
  h.com_velocity(vec3(0.3, 0.1, 0.0));
  h.com_acceleration(vec3(-0.5, 1.2, 0.0));
  p.horizon().push_back(h);
  return p;
}

TEST(WbcReference, MatchesCartTableIntegration) {
  const msg::ComPlan p = makePlan();
  lipm::State x(0.01, 0.3, -0.5), y(-0.02, 0.1, 1.2);
  for (int i = 0; i <= 4; ++i) {
    const robot::ComReference r = referenceFromPlan(p, i * 1e-3);
    EXPECT_NEAR(r.position.x(), x(0), 1e-12) << i;
    EXPECT_NEAR(r.velocity.x(), x(1), 1e-12) << i;
    EXPECT_NEAR(r.acceleration.x(), x(2), 1e-12) << i;
    EXPECT_NEAR(r.position.y(), y(0), 1e-12) << i;
    EXPECT_NEAR(r.velocity.y(), y(1), 1e-12) << i;
    EXPECT_NEAR(r.acceleration.y(), y(2), 1e-12) << i;
    EXPECT_DOUBLE_EQ(r.position.z(), 0.8);
    x = lipm::integrate(x, 3.0, 1e-3);
    y = lipm::integrate(y, -7.0, 1e-3);
  }
}

// A late plan is played with its horizon's jerks: a horizon made by integrating known jerks over
// its intervals (the MPC's first interval is its 5 ms control period, the rest 10 ms here) gives
// back those jerks, and integrating tick by tick with them from horizon[0] lands on every sample.
TEST(WbcReference, LatePlanFollowsItsHorizon) {
  const double jerks[][2] = {{3.0, -7.0}, {-2.0, 4.0}, {5.0, 1.5}, {-1.0, -3.0}};
  const double spans[] = {0.005, 0.010, 0.010, 0.010};
  msg::ComPlan p = makePlan();  // jerk (3, -7) at t = 0.1
  lipm::State x(0.01, 0.3, -0.5), y(-0.02, 0.1, 1.2);
  double t = 0.1;
  for (int i = 0; i < 4; ++i) {
    x = lipm::integrate(x, jerks[i][0], spans[i]);
    y = lipm::integrate(y, jerks[i][1], spans[i]);
    t += spans[i];
    msg::HorizonSample h;
    h.t(t);
    h.com_position(vec3(x(0), y(0), 0.8));
    h.com_velocity(vec3(x(1), y(1), 0.0));
    h.com_acceleration(vec3(x(2), y(2), 0.0));
    p.horizon().push_back(h);
  }
  double jx = 0, jy = 0;
  // Inside the first interval (and before it): the plan's own jerk, exactly.
  for (double s : {0.09, 0.1, 0.102, 0.1049}) {
    planJerkAt(p, s, jx, jy);
    EXPECT_EQ(jx, 3.0) << s;
    EXPECT_EQ(jy, -7.0) << s;
  }
  // Later intervals, and past the end the last one's.
  const std::pair<double, int> at[] = {{0.105, 1}, {0.110, 1}, {0.1149, 1}, {0.115, 2}, {0.131, 3}, {0.2, 3}};
  for (const auto& [s, k] : at) {
    planJerkAt(p, s, jx, jy);
    EXPECT_NEAR(jx, jerks[k][0], 1e-6) << s;
    EXPECT_NEAR(jy, jerks[k][1], 1e-6) << s;
  }
  // Played open loop at 1 kHz from horizon[0], the reference passes through every sample.
  lipm::State rx(0.01, 0.3, -0.5), ry(-0.02, 0.1, 1.2);
  for (int k = 0; k < 35; ++k) {
    planJerkAt(p, 0.1 + k * 1e-3, jx, jy);
    rx = lipm::integrate(rx, jx, 1e-3);
    ry = lipm::integrate(ry, jy, 1e-3);
    for (const auto& h : p.horizon())
      if (std::fabs(h.t() - (0.1 + (k + 1) * 1e-3)) < 1e-9) {
        EXPECT_NEAR(rx(0), h.com_position().x(), 1e-9) << h.t();
        EXPECT_NEAR(ry(1), h.com_velocity().y(), 1e-9) << h.t();
        EXPECT_NEAR(rx(2), h.com_acceleration().x(), 1e-9) << h.t();
      }
  }
}

TEST(WbcReference, RejectsBadPlans) {
  EXPECT_EQ(checkPlanForRobot(makePlan()), "");
  msg::ComPlan p = makePlan();
  p.horizon().clear();
  EXPECT_NE(checkPlanForRobot(p).find("horizon is empty"), std::string::npos);
  p = makePlan();
  p.horizon()[0].com_position(vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0.8));
  EXPECT_NE(checkPlanForRobot(p).find("not finite"), std::string::npos);
  p = makePlan();
  p.horizon()[0].com_velocity(vec3(50, 0, 0));
  EXPECT_NE(checkPlanForRobot(p).find("com_velocity out of range"), std::string::npos);
  p = makePlan();
  p.jerk(vec3(std::numeric_limits<double>::infinity(), 0, 0));
  EXPECT_NE(checkPlanForRobot(p).find("jerk"), std::string::npos);
  p = makePlan();
  p.horizon()[0].com_position(vec3(0, 0, 0));
  EXPECT_NE(checkPlanForRobot(p).find("z must be"), std::string::npos);
}

TEST(WbcFootsteps, ConvertsAndValidates) {
  msg::FootstepPlan p;
  p.plan_id(3);
  msg::Footstep f;
  f.side(msg::SIDE_LEFT);
  f.position(vec3(0.2, 0.1, 0));
  f.yaw(0.1);
  f.liftoff_time(2.5);
  f.touchdown_time(3.2);
  p.footsteps().push_back(f);
  f.side(msg::SIDE_RIGHT);
  f.position(vec3(0.4, -0.1, 0));
  f.liftoff_time(3.3);
  f.touchdown_time(4.0);
  p.footsteps().push_back(f);
  const robot::FootstepPlan r = toRobotPlan(p);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_EQ(r.steps[0].side, robot::Side::Left);
  EXPECT_EQ(r.steps[1].side, robot::Side::Right);
  EXPECT_DOUBLE_EQ(r.steps[1].position.x(), 0.4);
  EXPECT_DOUBLE_EQ(r.steps[0].yaw, 0.1);
  EXPECT_DOUBLE_EQ(r.steps[1].touchdown_time, 4.0);

  msg::FootstepPlan bad = p;
  bad.footsteps()[1].side(5);
  EXPECT_THROW(toRobotPlan(bad), std::invalid_argument);
  bad = p;
  bad.footsteps()[0].touchdown_time(2.0);
  EXPECT_THROW(toRobotPlan(bad), std::invalid_argument);
  bad = p;
  bad.footsteps()[1].side(msg::SIDE_LEFT);
  bad.footsteps()[1].liftoff_time(3.0);  // before the left foot's previous touchdown
  EXPECT_THROW(toRobotPlan(bad), std::invalid_argument);
}

}  // namespace
}  // namespace walk::wbc
