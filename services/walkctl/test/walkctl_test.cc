#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "services/walkctl/walkctl.hpp"

namespace walk::walkctl {
namespace {

std::string errorOf(const WalkArgs& a) {
  try {
    makeWalkCommand(a, 1);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Walkctl, CanonicalWalkDefaults) {
  const auto c = makeWalkCommand(WalkArgs{}, 7);
  EXPECT_EQ(c.id(), 7u);
  EXPECT_TRUE(c.start());
  EXPECT_EQ(c.steps(), 6);
  EXPECT_DOUBLE_EQ(c.step_length(), 0.2);
  EXPECT_DOUBLE_EQ(c.step_width(), 0.2);
  EXPECT_DOUBLE_EQ(c.single_support(), 0.7);
  EXPECT_DOUBLE_EQ(c.double_support(), 0.1);
  EXPECT_DOUBLE_EQ(c.start_time(), 2.5);
  EXPECT_DOUBLE_EQ(c.end_time(), 10.0);
  EXPECT_EQ(c.first_side(), walk::msg::SIDE_RIGHT);
  EXPECT_FALSE(makeStopCommand(8).start());
}

TEST(Walkctl, BadWalkInputsNameFieldValueAndRange) {
  WalkArgs a;
  a.steps = -1;
  EXPECT_NE(errorOf(a).find("--steps"), std::string::npos);
  EXPECT_NE(errorOf(a).find("-1"), std::string::npos);
  a = WalkArgs{};
  a.step_length = std::numeric_limits<double>::quiet_NaN();
  const auto e = errorOf(a);
  EXPECT_NE(e.find("--step-length"), std::string::npos) << e;
  EXPECT_NE(e.find("nan"), std::string::npos) << e;
  EXPECT_NE(e.find("[-1, 1]"), std::string::npos) << e;
  a = WalkArgs{};
  a.end_time = 5.0;  // before the last touch-down at 2.5 + 6*0.7 + 5*0.1 = 7.2 s
  EXPECT_NE(errorOf(a).find("--end-time"), std::string::npos);
  a = WalkArgs{};
  a.first_stance = "middle";
  EXPECT_NE(errorOf(a).find("--first-stance"), std::string::npos);
}

TEST(Walkctl, PushMassAndImpulse) {
  PushArgs a;
  a.fraction = 0.15;
  a.dir = -1;
  const auto p = makePerturbation(a, 3);
  EXPECT_DOUBLE_EQ(p.mass(), 0.15 * 58.0);
  // v = sqrt(2 g h) = 3.132 m/s for h = 0.5 m
  EXPECT_NEAR(p.impulse(), 0.15 * 58.0 * 3.1321, 1e-3);
  EXPECT_DOUBLE_EQ(p.direction().y(), -1.0);
  EXPECT_EQ(p.body(), "trunk");
  EXPECT_EQ(p.model(), "impulse");
  a.fraction = std::nan("");
  EXPECT_THROW(makePerturbation(a, 3), std::invalid_argument);
  a.fraction = 0.1;
  a.dir = 0;
  EXPECT_THROW(makePerturbation(a, 3), std::invalid_argument);
  a.dir = 1;
  a.model = "hammer";
  EXPECT_THROW(makePerturbation(a, 3), std::invalid_argument);
}

}  // namespace
}  // namespace walk::walkctl
