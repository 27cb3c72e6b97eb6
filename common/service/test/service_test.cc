#include <gtest/gtest.h>

#include <cmath>

#include "common/service/process.hpp"
#include "common/service/convert.hpp"
#include "common/service/validate.hpp"

namespace walk::service {
namespace {

TEST(Service, PlanRoundTripKeepsEveryPhaseAndStep) {
  const lipm::WalkParams w;
  const auto s = lipm::makeWalk(w);
  const auto m = toPlanMsg(s, w, 7, 42);
  EXPECT_EQ(m.plan_id(), 7u);
  const auto back = toSchedule(m);
  ASSERT_EQ(back.phases().size(), s.phases().size());
  for (std::size_t i = 0; i < s.phases().size(); ++i) {
    EXPECT_EQ(back.phases()[i].stance, s.phases()[i].stance);
    EXPECT_DOUBLE_EQ(back.phases()[i].bounds.y_min, s.phases()[i].bounds.y_min);
    EXPECT_DOUBLE_EQ(back.phases()[i].t_end, s.phases()[i].t_end);
  }
  ASSERT_EQ(back.footsteps().size(), 6u);
  EXPECT_DOUBLE_EQ(back.footsteps()[2].x, s.footsteps()[2].x);
}

TEST(Service, InvalidPlansAndSamplesAreRejectedWithReason) {
  const lipm::WalkParams w;
  auto m = toPlanMsg(lipm::makeWalk(w), w, 1, 0);
  m.phases()[3].t_start(m.phases()[3].t_start() - 0.3);
  try {
    toSchedule(m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("phase 3"), std::string::npos);
  }
  msg::ComState cs;
  EXPECT_EQ(checkComState(cs), "");
  cs.com_velocity().y(std::nan(""));
  EXPECT_NE(checkComState(cs).find("com_velocity"), std::string::npos);
  msg::Perturbation p;
  p.model("impulse");
  p.duration(0.01);
  p.direction(vec3(0, 1, 0));
  EXPECT_EQ(checkPerturbation(p), "");
  p.mass(-3);
  EXPECT_NE(checkPerturbation(p).find("perturbation.mass"), std::string::npos);
  msg::WalkCommand c = toWalkCommand(w, 1);
  EXPECT_EQ(checkWalkCommand(c), "");
  c.single_support(-1);
  EXPECT_NE(checkWalkCommand(c).find("single_support"), std::string::npos);
  EXPECT_THROW(ticksPerControl(0.0055), std::invalid_argument);
  EXPECT_EQ(ticksPerControl(0.005), 5);
}

}  // namespace
}  // namespace walk::service
