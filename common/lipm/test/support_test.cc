#include <cmath>
#include <gtest/gtest.h>

#include "common/lipm/support.hpp"

namespace walk::lipm {
namespace {

TEST(Support, CanonicalWalkMatchesDesign) {
  const SupportSchedule s = makeWalk(WalkParams{});
  const auto& ph = s.phases();
  // DS, then 6 x (SS, DS) with the last DS to 10 s.
  ASSERT_EQ(ph.size(), 13u);
  EXPECT_EQ(ph[0].stance, Stance::Double);
  EXPECT_DOUBLE_EQ(ph[0].t_end, 2.5);
  int left = 0, right = 0;
  for (int k = 0; k < 6; ++k) {
    const auto& ss = ph[static_cast<std::size_t>(1 + 2 * k)];
    EXPECT_NEAR(ss.t_start, 2.5 + 0.8 * k, 1e-12);
    EXPECT_NEAR(ss.t_end - ss.t_start, 0.7, 1e-12);
    (ss.stance == Stance::Left ? left : right)++;
    EXPECT_NEAR(ss.bounds.y_max - ss.bounds.y_min, 0.14, 1e-12);
    EXPECT_NEAR(ss.bounds.x_max - ss.bounds.x_min, 0.24, 1e-12);
  }
  EXPECT_EQ(ph[1].stance, Stance::Right);
  EXPECT_NEAR(ph[1].bounds.y_min, -0.17, 1e-12);
  EXPECT_NEAR(ph[1].bounds.y_max, -0.03, 1e-12);
  EXPECT_EQ(left, 3);
  EXPECT_EQ(right, 3);
  EXPECT_NEAR(ph[0].bounds.y_min, -0.17, 1e-12);
  EXPECT_NEAR(ph[0].bounds.y_max, 0.17, 1e-12);
  EXPECT_DOUBLE_EQ(ph.back().t_end, 10.0);
  EXPECT_NEAR(ph.back().t_start, 7.2, 1e-12);
  // Final feet side by side at 1.0 m.
  EXPECT_NEAR(ph.back().bounds.x_min, 1.0 - 0.12, 1e-12);
  EXPECT_NEAR(ph.back().bounds.x_max, 1.0 + 0.12, 1e-12);
  ASSERT_EQ(s.footsteps().size(), 6u);
  EXPECT_EQ(s.footsteps()[0].side, Stance::Left);
  EXPECT_NEAR(s.footsteps()[0].x, 0.2, 1e-12);
  EXPECT_NEAR(s.footsteps()[5].x, 1.0, 1e-12);
}

TEST(Support, InsetAndSampleBounds) {
  const SupportSchedule s = makeWalk(WalkParams{});
  const Box b = s.boundsAt(2.6).inset(0.04);
  EXPECT_NEAR(b.y_min, -0.13, 1e-12);
  EXPECT_NEAR(b.y_max, -0.07, 1e-12);
  // At the DS -> SS boundary the sample bounds are the intersection (the single foot).
  const Box sb = s.sampleBounds(2.5);
  EXPECT_NEAR(sb.y_max, -0.03, 1e-12);
  EXPECT_EQ(s.phaseAt(-1.0), 0);
  EXPECT_EQ(s.phaseAt(100.0), static_cast<int>(s.phases().size()) - 1);
}

TEST(Support, InvalidSchedulesAreRejectedWithReason) {
  Box b{-0.1, 0.1, -0.1, 0.1};
  EXPECT_NE(SupportSchedule::check({}).find("empty"), std::string::npos);
  EXPECT_NE(SupportSchedule::check({{0, 1, Stance::Double, b}, {0.5, 2, Stance::Left, b}}).find("out of order"),
            std::string::npos);
  EXPECT_NE(SupportSchedule::check({{0, 1, Stance::Double, Box{0.1, -0.1, 0, 0}}}).find("lower bound above upper"),
            std::string::npos);
  EXPECT_NE(SupportSchedule::check({{1, 0.5, Stance::Double, b}}).find("t_end > t_start"), std::string::npos);
  const std::vector<SupportPhase> bad{SupportPhase{0, 1, Stance::Double, Box{0, std::nan(""), 0, 0}}};
  EXPECT_THROW(SupportSchedule{bad}, std::invalid_argument);
  WalkParams w;
  w.single_support = -1;
  try {
    makeWalk(w);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("single_support"), std::string::npos);
  }
}

}  // namespace
}  // namespace walk::lipm

namespace walk::lipm {
namespace {

// The phases of a list of footsteps (the adaptive scheme's adapted plan) against makeWalk's for
// the canonical walk's own footsteps, then with a step moved and its timing changed.
TEST(Support, ScheduleFromFootstepsReproducesTheWalkAndFollowsAMovedStep) {
  const WalkParams w;
  const SupportSchedule walk = makeWalk(w);
  const SupportSchedule again = scheduleFromFootsteps({0.0, 0.1}, {0.0, -0.1}, walk.footsteps(), w.foot_length,
                                                      w.foot_width, w.end_time);
  ASSERT_EQ(again.phases().size(), walk.phases().size());
  for (std::size_t i = 0; i < walk.phases().size(); ++i) {
    const auto &a = walk.phases()[i], &b = again.phases()[i];
    EXPECT_NEAR(a.t_start, b.t_start, 1e-12) << i;
    EXPECT_NEAR(a.t_end, b.t_end, 1e-12) << i;
    EXPECT_EQ(a.stance, b.stance) << i;
    EXPECT_NEAR(a.bounds.x_min, b.bounds.x_min, 1e-12) << i;
    EXPECT_NEAR(a.bounds.x_max, b.bounds.x_max, 1e-12) << i;
    EXPECT_NEAR(a.bounds.y_min, b.bounds.y_min, 1e-12) << i;
    EXPECT_NEAR(a.bounds.y_max, b.bounds.y_max, 1e-12) << i;
  }
  // The first step (the left foot) lands 5 cm further out and 0.2 s early; the next lift-off
  // follows it.
  std::vector<Footstep> moved = walk.footsteps();
  moved[0].y += 0.05;
  moved[0].touchdown_time -= 0.2;
  moved[1].liftoff_time -= 0.2;
  const SupportSchedule s = scheduleFromFootsteps({0.0, 0.1}, {0.0, -0.1}, moved, w.foot_length, w.foot_width,
                                                  w.end_time);
  const Box& ds = s.boundsAt(moved[0].touchdown_time + 0.05);  // double support on the moved foot
  EXPECT_NEAR(ds.y_max, 0.15 + 0.5 * w.foot_width, 1e-12);
  const Box& ss = s.boundsAt(moved[1].liftoff_time + 0.05);     // single support on it
  EXPECT_NEAR(ss.y_min, 0.15 - 0.5 * w.foot_width, 1e-12);
  EXPECT_NEAR(ss.x_min, moved[0].x - 0.5 * w.foot_length, 1e-12);
  std::vector<Footstep> bad = moved;
  bad[1].liftoff_time = bad[0].liftoff_time;  // before the first step has landed
  EXPECT_THROW(scheduleFromFootsteps({0.0, 0.1}, {0.0, -0.1}, bad, w.foot_length, w.foot_width, w.end_time),
               std::invalid_argument);
}

}  // namespace
}  // namespace walk::lipm
