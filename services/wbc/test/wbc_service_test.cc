// walk-wbc's conversions: plan validation, the plan for the reference generator, footstep plan
// conversion and the fallback's cut of it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/service/convert.hpp"
#include "services/wbc/wbc_service.hpp"

namespace walk::wbc {
namespace {

using service::vec3;

msg::HorizonSample sample(double t, const msg::Vec3& c, const msg::Vec3& v, const msg::Vec3& a) {
  msg::HorizonSample h;
  h.t(t);
  h.com_position(c);
  h.com_velocity(v);
  h.com_acceleration(a);
  return h;
}

msg::ComPlan makePlan() {
  msg::ComPlan p;
  p.tick(100);
  p.time(0.1);
  p.jerk(vec3(3.0, -7.0, 0.0));
  p.control_period(0.005);
  p.horizon().push_back(sample(0.1, vec3(0.01, -0.02, 0.8), vec3(0.3, 0.1, 0.0), vec3(-0.5, 1.2, 0.0)));
  return p;
}

// The message's plan as the generator's: every field in place; a shorter horizon after a longer
// one leaves no stale samples.
TEST(WbcReference, ConvertsPlansForTheGenerator) {
  msg::ComPlan p = makePlan();
  p.horizon().push_back(sample(0.105, vec3(0.02, -0.01, 0.79), vec3(0.31, 0.09, 0.0), vec3(-0.4, 1.1, 0.0)));
  reference::ComPlan r;
  toReferencePlan(p, r);
  EXPECT_EQ(r.jerk, Eigen::Vector2d(3.0, -7.0));
  ASSERT_EQ(r.horizon.size(), 2u);
  EXPECT_EQ(r.horizon[1].t, 0.105);
  EXPECT_EQ(r.horizon[1].position, Eigen::Vector3d(0.02, -0.01, 0.79));
  EXPECT_EQ(r.horizon[1].velocity, Eigen::Vector3d(0.31, 0.09, 0.0));
  EXPECT_EQ(r.horizon[0].acceleration, Eigen::Vector3d(-0.5, 1.2, 0.0));
  toReferencePlan(makePlan(), r);
  EXPECT_EQ(r.horizon.size(), 1u);
}

// The fallback's cut of the footstep plan: the steps lifted by t stay (the one in the air lands
// where it was to land), the later ones go; the CoM rests over the middle of the final feet.
TEST(WbcReference, FallbackKeepsTheStepInTheAir) {
  robot::FootstepPlan plan;
  const auto step = [&](robot::Side side, double x, double y, double lift, double land) {
    robot::Footstep f;
    f.side = side;
    f.position = Eigen::Vector3d(x, y, 0);
    f.liftoff_time = lift;
    f.touchdown_time = land;
    plan.steps.push_back(f);
  };
  step(robot::Side::Right, 0.2, -0.1, 1.0, 1.7);
  step(robot::Side::Left, 0.4, 0.1, 1.8, 2.5);
  step(robot::Side::Right, 0.6, -0.1, 2.6, 3.3);
  const Eigen::Vector2d feet[2] = {Eigen::Vector2d(0.0, 0.1), Eigen::Vector2d(0.2, -0.1)};  // left on the ground
  robot::FootstepPlan kept;
  // At 2.0 s the left foot is in the air (its step is kept), the right one's next step is cancelled.
  auto s = cutFootstepPlan(plan, 2.0, feet, kept);
  ASSERT_EQ(kept.steps.size(), 2u);
  EXPECT_TRUE(s.cancels_steps);
  EXPECT_DOUBLE_EQ(s.first_cancelled_liftoff, 2.6);
  EXPECT_NEAR(s.rest_goal.x(), (0.4 + 0.2) / 2, 1e-15);
  EXPECT_NEAR(s.rest_goal.y(), 0.0, 1e-15);
  // In double support before the first step: everything is cancelled, the feet stay.
  s = cutFootstepPlan(plan, 0.5, feet, kept);
  EXPECT_TRUE(kept.steps.empty());
  EXPECT_DOUBLE_EQ(s.first_cancelled_liftoff, 1.0);
  EXPECT_NEAR(s.rest_goal.x(), 0.1, 1e-15);
  // After the last lift-off nothing is cancelled.
  s = cutFootstepPlan(plan, 3.0, feet, kept);
  EXPECT_FALSE(s.cancels_steps);
  EXPECT_EQ(s.first_cancelled_liftoff, std::numeric_limits<double>::infinity());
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
