// No allocation in walk-wbc's per-tick conversions around the controller (whose tick
// robot_no_alloc_test checks): a plan message checked (checkPlanForRobot) and converted for the
// reference generator (toReferencePlan), its adapted footsteps converted (toRobotSteps), and the
// joint command and diagnostics messages filled from the controller's output as computeCommand
// does, on 2000 plans whose values change every tick. Every heap allocation of this thread is
// counted (tests/support/alloc_counter.hpp). The DDS take and write are not part of it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/service/convert.hpp"
#include "services/wbc/wbc_service.hpp"
#include "tests/support/alloc_counter.hpp"

namespace walk::wbc {
namespace {

using service::vec3;
using testing::AllocationCount;
using testing::CountAllocations;

// Plan k of a walk: a 17-sample horizon and 6 footsteps, every value moving with k.
void fillPlan(int k, msg::ComPlan& p) {
  const double t = 0.005 * k;
  p.tick(static_cast<std::uint64_t>(5 * k));
  p.time(t);
  p.scheme("adaptive");
  p.status(k % 7 == 0 ? "relaxed" : "ok");
  p.jerk(vec3(std::sin(t), std::cos(t), 0.0));
  p.next_com_position(vec3(0.1 * t, 0.02 * std::sin(t), 0.8));
  p.next_com_velocity(vec3(0.1, 0.02 * std::cos(t), 0.0));
  p.next_com_acceleration(vec3(0.0, -0.02 * std::sin(t), 0.0));
  p.horizon().resize(17);
  for (std::size_t i = 0; i < p.horizon().size(); ++i) {
    auto& h = p.horizon()[i];
    const double ti = t + 0.1 * static_cast<double>(i);
    h.t(ti);
    h.com_position(vec3(0.1 * ti, 0.02 * std::sin(ti), 0.8));
    h.com_velocity(vec3(0.1, 0.02 * std::cos(ti), 0.0));
    h.com_acceleration(vec3(0.0, -0.02 * std::sin(ti), 0.0));
    h.cop_x(0.1 * ti);
    h.cop_y(0.0);
  }
  p.footsteps().resize(6);
  for (std::size_t i = 0; i < p.footsteps().size(); ++i) {
    auto& f = p.footsteps()[i];
    f.side(i % 2 == 0 ? msg::SIDE_LEFT : msg::SIDE_RIGHT);
    f.position(vec3(0.2 * static_cast<double>(i) + 1e-3 * std::sin(t), i % 2 == 0 ? 0.1 : -0.1, 0.0));
    f.yaw(0.0);
    f.liftoff_time(2.5 + 0.8 * static_cast<double>(i) + 1e-3 * std::cos(t));
    f.touchdown_time(3.2 + 0.8 * static_cast<double>(i));
  }
}

TEST(WbcServiceNoAlloc, PlanConversionsAndCommandMessages) {
  constexpr int kWarmup = 10, kCounted = 2000;
  const int nj = 30;
  msg::ComPlan p;
  reference::ComPlan plan;
  robot::FootstepPlan steps;
  robot::WbcOutput out;
  out.q_ref.assign(nj, 0.0);
  out.qd_ref.assign(nj, 0.0);
  out.tau_ff.assign(nj, 0.0);
  msg::JointCommand cmd;
  cmd.joint_names(std::vector<std::string>(nj, "a_joint_name_longer_than_sso"));
  msg::WbcDiagnostics diag;
  AllocationCount check, convert, footsteps, command;
  for (int k = 0; k < kWarmup + kCounted; ++k) {
    fillPlan(k, p);
    for (int j = 0; j < nj; ++j) {
      out.q_ref[static_cast<std::size_t>(j)] = std::sin(0.01 * k + j);
      out.qd_ref[static_cast<std::size_t>(j)] = std::cos(0.01 * k + j);
      out.tau_ff[static_cast<std::size_t>(j)] = 0.1 * j;
    }
    AllocationCount scratch;
    const bool counting = k >= kWarmup;
    std::string err, bad;
    {
      CountAllocations c(counting ? check : scratch);
      err = checkPlanForRobot(p);
    }
    ASSERT_EQ(err, "") << "plan " << k;
    {
      CountAllocations c(counting ? convert : scratch);
      toReferencePlan(p, plan);
    }
    {
      CountAllocations c(counting ? footsteps : scratch);
      bad = toRobotSteps(p.footsteps(), "com_plan adapted footsteps", steps);
    }
    ASSERT_EQ(bad, "") << "plan " << k;
    {
      // computeCommand's copy of the output into the messages.
      CountAllocations c(counting ? command : scratch);
      cmd.tick(p.tick());
      cmd.time(p.time());
      cmd.hold(false);
      cmd.q_ref(out.q_ref);
      cmd.qd_ref(out.qd_ref);
      cmd.tau_ff(out.tau_ff);
      diag.tick(p.tick());
      diag.time(p.time());
      diag.model_cop().x(out.model_cop.x());
      diag.com_correction().x(out.com_correction.position.x());
    }
  }
  EXPECT_EQ(plan.horizon.size(), 17u);
  EXPECT_EQ(steps.steps.size(), 6u);
  EXPECT_EQ(check.total(), 0u) << "checkPlanForRobot";
  EXPECT_EQ(convert.total(), 0u) << "toReferencePlan";
  EXPECT_EQ(footsteps.total(), 0u) << "toRobotSteps";
  EXPECT_EQ(command.total(), 0u) << "the joint command and diagnostics messages";
}

}  // namespace
}  // namespace walk::wbc
