// The whole-body controller's dynamics filter on the robot model (no plant, no DDS): the error
// its lookahead evaluates `preview` ahead is the one a controller without the filter computes
// when it gets there along the same motion (a brute-force recomputation), and with the filter the
// whole model's CoP of the motion followed meets the cart-table CoP of the plan.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/plant/plant.hpp"
#include "common/robot/wbc.hpp"

namespace walk::sim {
namespace {

using robot::Footstep;
using robot::FootstepPlan;
using robot::Side;

// Six 0.7 s single supports from 2.5 s with 0.1 s double supports, 0.2 m steps, the left foot
// first (the canonical walk of DESIGN.md).
FootstepPlan sixSteps(const Eigen::Vector3d& left, const Eigen::Vector3d& right) {
  FootstepPlan p;
  Eigen::Vector3d feet[2] = {left, right};
  for (int k = 0; k < 6; ++k) {
    const int swing = k % 2;
    Footstep s;
    s.side = swing == 0 ? Side::Left : Side::Right;
    s.position = Eigen::Vector3d(feet[1 - swing].x() + (k < 5 ? 0.2 : 0.0), feet[swing].y(), 0.0);
    s.liftoff_time = 2.5 + 0.8 * k;
    s.touchdown_time = s.liftoff_time + 0.7;
    p.steps.push_back(s);
    feet[swing] = s.position;
  }
  return p;
}

struct FilterRun {
  double max_err[2] = {0, 0};       // |model CoP - CoP (1)| per axis, filter off
  double max_on[2] = {0, 0};        // the same with the filter on (against the plan's (1))
  double max_lookahead_diff = 0;    // |lookahead's error for t - the filter-off controller's at t|
  double max_correction = 0;
  double max_uncorrected_diff = 0;  // |published uncorrected CoP - the filter-off controller's whole CoP|
};

FilterRun runBoth() {
  PlantConfig pc;
  Plant plant(pc);
  plant.resetToStart();
  const robot::RobotConfig cfg = robot::loadRobotConfig(plant.config().robot_config);
  robot::WbcSettings off, on;
  on.dynamics_filter.enabled = true;
  on.dynamics_filter.com_height = plant.groundTruth().com_position.z();
  robot::WholeBodyController a(cfg, off), b(cfg, on);
  const Eigen::VectorXd q0 = plant.groundTruth().q;
  a.reset(q0);
  b.reset(q0);
  const Eigen::Vector3d l = a.target(Side::Left, 0.0).position, r = a.target(Side::Right, 0.0).position;
  const FootstepPlan plan = sixSteps(l, r);
  a.setPlan(plan);
  b.setPlan(plan);
  // Both follow the filter's nominal CoM of the footstep plan: the motion the lookahead evaluates.
  const robot::NominalCom& nominal = b.nominalCom();
  const double z = plant.groundTruth().com_position.z();
  FilterRun res;
  for (int k = 0; k < 9000; ++k) {
    const double t = k * 1e-3;
    lipm::State x, y;
    nominal.at(t, x, y);
    robot::WbcInput in;
    in.time = t;
    in.com.position = Eigen::Vector3d(x(0), y(0), z);
    in.com.velocity = Eigen::Vector3d(x(1), y(1), 0);
    in.com.acceleration = Eigen::Vector3d(x(2), y(2), 0);
    in.lookahead_valid = true;
    const robot::WbcOutput& oa = a.step(in);
    const robot::WbcOutput& ob = b.step(in);
    if (t < 1.5) continue;  // the lookahead's start and the IKs' first transients
    const Eigen::Vector2d ea = (oa.model_cop - oa.model_lipm_cop).head<2>();
    const Eigen::Vector2d eb = (ob.model_cop - ob.model_lipm_cop).head<2>();
    const Eigen::Vector2d told = b.dynamicsFilter()->errorNow();
    for (int i = 0; i < 2; ++i) {
      res.max_err[i] = std::max(res.max_err[i], std::abs(ea(i)));
      res.max_on[i] = std::max(res.max_on[i], std::abs(eb(i)));
    }
    res.max_lookahead_diff = std::max(res.max_lookahead_diff, (told - ea).norm());
    res.max_correction = std::max(res.max_correction, ob.com_correction.position.norm());
    // The published uncorrected CoP is (1) of the plan plus what the lookahead told.
    EXPECT_NEAR((ob.model_cop_uncorrected - ob.model_lipm_cop).head<2>().norm(), told.norm(), 1e-12);
    // The residual feedback's estimate of the uncorrected motion's CoP (the corrected motion's
    // less the correction's cart-table CoP, first order in d) against that motion's own, the
    // controller without the filter.
    const Eigen::Vector2d first_order = ob.model_cop.head<2>() - ob.com_correction.cop;
    res.max_uncorrected_diff = std::max(res.max_uncorrected_diff, (first_order - oa.model_cop.head<2>()).norm());
  }
  return res;
}

TEST(DynamicsFilterOnTheRobot, LookaheadsErrorIsTheOneTheMotionHasWhenItComesAndTheFilterCancelsIt) {
  const FilterRun r = runBoth();
  std::printf("whole model vs (1), filter off: max %.2f / %.2f cm (x / y); on: %.2f / %.2f cm; lookahead vs "
              "recomputed: max %.3f mm; largest correction %.1f mm; first-order uncorrected CoP vs the uncorrected "
              "motion's: max %.3f mm\n",
              100 * r.max_err[0], 100 * r.max_err[1], 100 * r.max_on[0], 100 * r.max_on[1],
              1e3 * r.max_lookahead_diff, 1e3 * r.max_correction, 1e3 * r.max_uncorrected_diff);
  // The swing leg's error is there without the filter (sagittally above 2 cm)...
  EXPECT_GT(r.max_err[0], 0.02);
  // ...the lookahead saw it coming, to a millimetre...
  EXPECT_LT(r.max_lookahead_diff, 0.001);
  // ...and with the filter the whole model's CoP stays within 1 cm of the plan's (1) on both axes.
  EXPECT_LT(r.max_on[0], 0.01);
  EXPECT_LT(r.max_on[1], 0.01);
  EXPECT_LT(r.max_correction, 0.03);
  // Measured 5.5 mm (the limbs' share of d's effect, which the cart-table model leaves out): the
  // residual feedback's loop gain is off by that much, a fraction of the errors it answers.
  EXPECT_LT(r.max_uncorrected_diff, 0.008);
}

}  // namespace
}  // namespace walk::sim
