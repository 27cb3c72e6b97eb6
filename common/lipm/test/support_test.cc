#include <cmath>
#include <gtest/gtest.h>

#include "lipm/support.hpp"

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
