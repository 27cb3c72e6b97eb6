#include <gtest/gtest.h>

#include "common/lipm/support.hpp"
#include "services/footstep_planner/planner.hpp"

namespace walk::planner {
namespace {

// Two walks back to back, as a session of legs leaves them: the first from 0 s, the second from
// 9 s where the first left the feet.
lipm::SupportSchedule twoLegs() {
  lipm::WalkParams w;  // 6 steps from 2.5 s, end 10 s
  msg::WalkCommand c;
  c.id(2);
  c.start(true);
  c.steps(6);
  c.step_length(0.2);
  c.step_width(0.2);
  c.single_support(0.7);
  c.double_support(0.1);
  c.start_time(12.0);
  c.end_time(20.0);
  c.first_side(0);
  const auto first = lipm::makeWalk(w);
  return planFor(c, w, &first, 9.0);
}

TEST(PlannerTrim, DropsWhatEndedBeforeTheCutAndKeepsEachFootsLastLanding) {
  const auto s = twoLegs();
  const double cut = 11.0;  // standing between the legs
  const auto t = trimPast(s, cut);
  ASSERT_LT(t.phases().size(), s.phases().size());
  EXPECT_LE(t.phases().front().t_start, cut);
  EXPECT_GT(t.phases().front().t_end, cut);
  EXPECT_EQ(lipm::SupportSchedule::check(t.phases()), "");
  // The same bounds from the cut on, sampled every 10 ms to the end.
  for (double time = cut; time < s.endTime() + 1.0; time += 0.01) {
    const auto& a = s.boundsAt(time);
    const auto& b = t.boundsAt(time);
    ASSERT_EQ(a.x_min, b.x_min) << time;
    ASSERT_EQ(a.x_max, b.x_max) << time;
    ASSERT_EQ(a.y_min, b.y_min) << time;
    ASSERT_EQ(a.y_max, b.y_max) << time;
  }
  // Footsteps: every one landing after the cut, and the last landing of each foot before it (the
  // first leg's last two steps), nothing else.
  std::size_t after = 0;
  for (const auto& f : s.footsteps()) after += f.touchdown_time > cut ? 1 : 0;
  ASSERT_EQ(t.footsteps().size(), after + 2);
  const auto& left_foot = t.footsteps()[0];
  const auto& right_foot = t.footsteps()[1];
  EXPECT_NE(left_foot.side, right_foot.side);
  for (const auto* f : {&left_foot, &right_foot}) {
    EXPECT_LE(f->touchdown_time, cut);
    for (const auto& g : s.footsteps())
      if (g.side == f->side && g.touchdown_time <= cut) EXPECT_LE(g.touchdown_time, f->touchdown_time);
  }
}

TEST(PlannerTrim, ACutBeforeEverythingChangesNothing) {
  const auto s = twoLegs();
  const auto t = trimPast(s, -1.0);
  EXPECT_EQ(t.phases().size(), s.phases().size());
  EXPECT_EQ(t.footsteps().size(), s.footsteps().size());
  // A cut after the end keeps the last phase.
  EXPECT_EQ(trimPast(s, 1e6).phases().size(), 1u);
}

}  // namespace
}  // namespace walk::planner
