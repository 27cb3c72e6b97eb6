// Re-targeting a swing foot in flight (WholeBodyController::replan, the adaptive scheme): the
// quintic's boundary conditions, and the foot target's continuity at the re-plan checked by
// finite differences of the target itself (position and velocity), its landing at rest on the new
// foothold at the new touchdown, the cut-off before touchdown and an unchanged plan.

#include <cmath>

#include <gtest/gtest.h>

#include "common/robot/wbc.hpp"

namespace walk::robot {
namespace {

TEST(Quintic, MeetsItsBoundaryConditions) {
  const Quintic q = Quintic::between(1.0, 1.4, 0.3, -0.5, 2.0, 0.7, 0.1, -1.0);
  double p, v, a;
  q.at(1.0, p, v, a);
  EXPECT_NEAR(p, 0.3, 1e-12);
  EXPECT_NEAR(v, -0.5, 1e-12);
  EXPECT_NEAR(a, 2.0, 1e-9);
  q.at(1.4 - 1e-12, p, v, a);
  EXPECT_NEAR(p, 0.7, 1e-9);
  EXPECT_NEAR(v, 0.1, 1e-8);
  EXPECT_NEAR(a, -1.0, 1e-6);
  // Its velocity and acceleration are the derivatives of its position (central differences).
  const double h = 1e-5;
  for (double t = 1.05; t < 1.4; t += 0.05) {
    double pm, vm, am, pp, vp, ap;
    q.at(t - h, pm, vm, am);
    q.at(t + h, pp, vp, ap);
    q.at(t, p, v, a);
    EXPECT_NEAR((pp - pm) / (2 * h), v, 1e-6) << t;
    EXPECT_NEAR((vp - vm) / (2 * h), a, 1e-4) << t;
  }
}

class SwingReplan : public ::testing::Test {
 protected:
  SwingReplan() : wbc(loadRobotConfig(defaultRobotConfigPath()), settings()) {
    // The right foot steps first (0.7 s single support), then the left one.
    Footstep r;
    r.side = Side::Right;
    r.position = Eigen::Vector3d(0.2, -0.1, 0.0);
    r.liftoff_time = 2.5;
    r.touchdown_time = 3.2;
    Footstep l;
    l.side = Side::Left;
    l.position = Eigen::Vector3d(0.4, 0.1, 0.0);
    l.liftoff_time = 3.3;
    l.touchdown_time = 4.0;
    plan.steps = {r, l};
    wbc.setPlan(plan);
  }
  static WbcSettings settings() {
    WbcSettings s;
    s.dynamics_filter.enabled = false;
    return s;
  }
  WholeBodyController wbc;
  FootstepPlan plan;
};

TEST_F(SwingReplan, ContinuousAtTheReplanAndLandsAtRestOnTheNewFoothold) {
  const double t_replan = 2.85;  // mid-swing of the right foot
  const FootTarget before = wbc.target(Side::Right, t_replan);
  ASSERT_FALSE(before.in_contact);
  FootstepPlan moved = plan;
  moved.steps[0].position = Eigen::Vector3d(0.26, -0.17, 0.0);  // 6 cm forward, 7 cm out
  moved.steps[0].yaw = 0.1;
  moved.steps[0].touchdown_time = 3.05;                          // 150 ms early
  moved.steps[1].liftoff_time = 3.15;
  moved.steps[1].touchdown_time = 3.85;
  ASSERT_TRUE(wbc.replan(moved, t_replan));
  ASSERT_TRUE(wbc.swingReplan(Side::Right).active);
  const FootTarget after = wbc.target(Side::Right, t_replan);
  EXPECT_LT((after.position - before.position).norm(), 1e-12);
  EXPECT_LT((after.velocity - before.velocity).norm(), 1e-9);
  EXPECT_NEAR(after.yaw, before.yaw, 1e-12);
  EXPECT_NEAR(after.yaw_rate, before.yaw_rate, 1e-9);
  // Along the new swing, the target's velocity is the derivative of its position, and the foot
  // stays above the ground: one tick's step in position never exceeds what its velocity allows.
  const double h = 1e-6;
  for (double t = t_replan + 0.005; t < 3.05 - 0.002; t += 0.005) {
    const FootTarget m = wbc.target(Side::Right, t - h), p = wbc.target(Side::Right, t + h), c = wbc.target(Side::Right, t);
    EXPECT_LT(((p.position - m.position) / (2 * h) - c.velocity).norm(), 1e-4) << t;
    EXPECT_GE(c.position.z(), -1e-9) << t;
    EXPECT_FALSE(c.in_contact) << t;
  }
  // Lands at the new touchdown, on the new foothold, at rest.
  const FootTarget land = wbc.target(Side::Right, 3.05 - 1e-9);
  EXPECT_LT((land.position - moved.steps[0].position).norm(), 1e-6);
  EXPECT_LT(land.velocity.norm(), 1e-5);
  EXPECT_NEAR(land.yaw, 0.1, 1e-6);
  const FootTarget down = wbc.target(Side::Right, 3.06);
  EXPECT_TRUE(down.in_contact);
  EXPECT_LT((down.position - moved.steps[0].position).norm(), 1e-12);
  EXPECT_EQ(down.velocity.norm(), 0.0);
  // The next step follows the moved times: the left foot lifts at 3.15 s, not 3.3 s.
  EXPECT_FALSE(wbc.target(Side::Left, 3.2).in_contact);
  EXPECT_DOUBLE_EQ(wbc.plan().steps[1].liftoff_time, 3.15);
}

TEST_F(SwingReplan, ASecondReplanIsContinuousToo) {
  FootstepPlan moved = plan;
  moved.steps[0].position.y() = -0.15;
  ASSERT_TRUE(wbc.replan(moved, 2.7));
  const FootTarget before = wbc.target(Side::Right, 2.9);
  moved.steps[0].position.y() = -0.2;
  moved.steps[0].touchdown_time = 3.3;  // late
  moved.steps[1].liftoff_time = 3.4;
  moved.steps[1].touchdown_time = 4.1;
  ASSERT_TRUE(wbc.replan(moved, 2.9));
  const FootTarget after = wbc.target(Side::Right, 2.9);
  EXPECT_LT((after.position - before.position).norm(), 1e-12);
  EXPECT_LT((after.velocity - before.velocity).norm(), 1e-9);
  EXPECT_FALSE(wbc.target(Side::Right, 3.25).in_contact);  // still in the air: it lands late
  EXPECT_LT((wbc.target(Side::Right, 3.3 - 1e-9).position - moved.steps[0].position).norm(), 1e-6);
}

TEST_F(SwingReplan, KeepsTheStepWithinTheCutoffOfTouchdownAndIgnoresAnUnchangedPlan) {
  const FootTarget nominal = wbc.target(Side::Right, 3.0);
  ASSERT_TRUE(wbc.replan(plan, 2.8));  // the same plan: nothing re-targeted
  EXPECT_FALSE(wbc.swingReplan(Side::Right).active);
  EXPECT_LT((wbc.target(Side::Right, 3.0).position - nominal.position).norm(), 1e-15);

  FootstepPlan moved = plan;
  moved.steps[0].position.y() = -0.2;
  ASSERT_TRUE(wbc.replan(moved, 3.18, 0.03));  // 20 ms before touchdown: too late to move
  EXPECT_FALSE(wbc.swingReplan(Side::Right).active);
  EXPECT_DOUBLE_EQ(wbc.plan().steps[0].position.y(), -0.1);
  EXPECT_LT((wbc.target(Side::Right, 3.3).position - plan.steps[0].position).norm(), 1e-12);

  FootstepPlan other = plan;
  other.steps.pop_back();
  EXPECT_FALSE(wbc.replan(other, 2.8));  // not the plan in force
}

// A sensed touchdown (landOnContact): a loaded swing foot past half its swing lands where it is
// and comes to rest, continuous in position and velocity; a load in the first half of the swing
// (a lift-off's), a light load or a foot on the ground change nothing; a re-plan afterwards does
// not undo the landing; the later footholds take the ground's height, and the next swing from it
// is continuous when re-planned.
TEST_F(SwingReplan, ALoadedSwingFootLandsWhereItIsAndComesToRest) {
  const double loaded[2] = {-100.0, 50.0}, light[2] = {-100.0, -5.0};
  EXPECT_FALSE(wbc.landOnContact(loaded, 2.8, 10.0)) << "first half of the 2.5-3.2 s swing";
  EXPECT_FALSE(wbc.landOnContact(light, 3.0, 10.0)) << "5 N less the foot's weight";
  const double t = 3.05;
  const FootTarget before = wbc.target(Side::Right, t);
  ASSERT_FALSE(before.in_contact);
  ASSERT_GT(before.velocity.norm(), 0.05);
  ASSERT_TRUE(wbc.landOnContact(loaded, t, 10.0, 0.04, 0.01));
  const FootTarget at = wbc.target(Side::Right, t);
  EXPECT_TRUE(at.in_contact);
  EXPECT_LT((at.position - before.position).norm(), 1e-12);
  EXPECT_LT((at.velocity - before.velocity).norm(), 1e-9);
  const Footstep& landed = wbc.plan().steps[0];
  EXPECT_NEAR(landed.touchdown_time, t, 1e-12);
  // Velocity continuous (finite differences over the settle), at rest on the landed foothold after.
  const double h = 1e-6;
  for (double s = t + 0.002; s < t + 0.04; s += 0.005) {
    const FootTarget a = wbc.target(Side::Right, s - h), b = wbc.target(Side::Right, s + h), c = wbc.target(Side::Right, s);
    EXPECT_TRUE(c.in_contact) << s;
    EXPECT_LT(((b.position - a.position) / (2 * h) - c.velocity).norm(), 1e-5) << s;
  }
  const FootTarget rest = wbc.target(Side::Right, t + 0.05);
  EXPECT_LT(rest.velocity.norm(), 1e-12);
  EXPECT_LT((rest.position - landed.position).norm(), 1e-12);
  // Where it stops: near where it was (a few mm further along), not at the planned foothold.
  EXPECT_LT((landed.position - before.position).norm(), 0.01);
  EXPECT_GT((landed.position.head<2>() - plan.steps[0].position.head<2>()).norm(), 1e-4);
  // The left foot's foothold (not lifted yet) is on that ground.
  EXPECT_NEAR(wbc.plan().steps[1].position.z(), landed.position.z(), 1e-12);
  EXPECT_FALSE(wbc.landOnContact(loaded, 3.1, 10.0)) << "the foot is down";
  // The MPC's next plan still has the planned touchdown: the landing stays.
  FootstepPlan later = plan;
  later.steps[1].position.x() = 0.42;
  ASSERT_TRUE(wbc.replan(later, 3.1));
  EXPECT_NEAR(wbc.plan().steps[0].touchdown_time, t, 1e-12);
  EXPECT_LT((wbc.plan().steps[0].position - landed.position).norm(), 1e-12);
  EXPECT_TRUE(wbc.target(Side::Right, 3.15).in_contact);
  // The left swing (3.3-4.0 s, from the ground it started on to the landed ground's height),
  // re-planned in flight: continuous.
  const double tr = 3.6;
  const FootTarget lb = wbc.target(Side::Left, tr);
  FootstepPlan again = later;
  again.steps[1].position.y() = 0.14;
  ASSERT_TRUE(wbc.replan(again, tr));
  const FootTarget la = wbc.target(Side::Left, tr);
  EXPECT_LT((la.position - lb.position).norm(), 1e-12);
  EXPECT_LT((la.velocity - lb.velocity).norm(), 1e-9);
  EXPECT_NEAR(wbc.target(Side::Left, 4.05).position.z(), landed.position.z(), 1e-12);
}

TEST_F(SwingReplan, WithoutASettleTheLandedFootStopsWhereItIs) {
  const double loaded[2] = {-100.0, 50.0};
  const double t = 3.05;
  const FootTarget before = wbc.target(Side::Right, t);
  ASSERT_TRUE(wbc.landOnContact(loaded, t, 10.0));
  const FootTarget at = wbc.target(Side::Right, t);
  EXPECT_TRUE(at.in_contact);
  EXPECT_LT((at.position - before.position).norm(), 1e-12);
  EXPECT_LT(at.velocity.norm(), 1e-12);
  EXPECT_LT((wbc.target(Side::Right, t + 0.1).position - before.position).norm(), 1e-12);
  EXPECT_FALSE(wbc.swingReplan(Side::Right).active);
}

}  // namespace
}  // namespace walk::robot
