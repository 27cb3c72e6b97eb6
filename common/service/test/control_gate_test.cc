#include <gtest/gtest.h>

#include <vector>

#include "common/service/control_gate.hpp"

namespace walk::service {
namespace {

// Offers `n` samples numbered from `first`, `dt` apart from `t0`; returns the time after the last.
double offerEvery(ControlGate<int>& g, int first, int n, double t0, double dt) {
  for (int i = 0; i < n; ++i) g.offer(first + i, t0 + i * dt);
  return t0 + n * dt;
}

std::vector<int> releaseAll(ControlGate<int>& g, double now) {
  std::vector<int> out;
  while (auto s = g.release(now)) out.push_back(*s);
  return out;
}

TEST(ControlGate, ASingleSampleIsAppliedOnceItSettled) {
  ControlGate<int> g;  // 10 per 1 s, settle 50 ms
  g.offer(7, 100.0);
  EXPECT_FALSE(g.release(100.049).has_value());
  EXPECT_NEAR(g.untilRelease(100.02), 0.03, 1e-9);
  const auto s = g.release(100.0501);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(*s, 7);
  EXPECT_FALSE(g.holding());
  EXPECT_EQ(g.counts().applied, 1u);
  EXPECT_EQ(g.counts().refused, 0u);
}

TEST(ControlGate, SamplesCloseTogetherBelowTheRateAreAllAppliedInOrder) {
  ControlGate<int> g;
  offerEvery(g, 1, 3, 10.0, 0.01);  // three pushes 10 ms apart
  EXPECT_EQ(releaseAll(g, 10.055), (std::vector<int>{1}));
  EXPECT_EQ(releaseAll(g, 10.2), (std::vector<int>{2, 3}));
  EXPECT_EQ(g.counts().refused, 0u);
  // Ten in one second is the limit, not a flood.
  ControlGate<int> h;
  offerEvery(h, 1, 10, 0.0, 0.09);
  EXPECT_EQ(releaseAll(h, 2.0).size(), 10u);
  EXPECT_EQ(h.counts().floods, 0u);
}

TEST(ControlGate, AFloodAppliesNothingAndIsCounted) {
  ControlGate<int> g;
  // 10 kHz for 0.5 s: the eleventh arrival starts the flood and takes the ten held with it.
  const double end = offerEvery(g, 0, 5000, 0.0, 1e-4);
  EXPECT_TRUE(releaseAll(g, end).empty());
  EXPECT_TRUE(releaseAll(g, end + 0.5).empty());
  const auto c = g.counts();
  EXPECT_EQ(c.arrived, 5000u);
  EXPECT_EQ(c.applied, 0u);
  EXPECT_EQ(c.refused, 5000u);
  EXPECT_EQ(c.floods, 1u);
  // During the flood's tail (one window after its last excess arrival) a sample is refused too;
  // once the window is quiet a sample is applied again.
  g.offer(1, end + 0.2);
  EXPECT_TRUE(releaseAll(g, end + 0.3).empty());
  g.offer(2, end + 1.2);
  EXPECT_EQ(releaseAll(g, end + 1.3), (std::vector<int>{2}));
  EXPECT_EQ(g.counts().refused, 5001u);
}

TEST(ControlGate, AHeldSampleIsRefusedWhenAFloodBeginsBeforeItSettled) {
  ControlGate<int> g;
  g.offer(42, 0.0);
  offerEvery(g, 100, 20, 0.01, 1e-4);  // a burst 10 ms later
  EXPECT_TRUE(releaseAll(g, 0.06).empty());
  EXPECT_EQ(g.counts().applied, 0u);
  EXPECT_EQ(g.counts().refused, 21u);
}

TEST(ControlGate, FloodNewsOnTheFirstRefusalAndEveryThousandth) {
  std::uint64_t reported = 0;
  EXPECT_FALSE(floodNews(0, reported));
  EXPECT_TRUE(floodNews(3, reported));
  EXPECT_FALSE(floodNews(999, reported));
  EXPECT_TRUE(floodNews(1000, reported));
  EXPECT_FALSE(floodNews(1000, reported));
  EXPECT_FALSE(floodNews(1999, reported));
  EXPECT_TRUE(floodNews(2500, reported));
  EXPECT_EQ(floodMessage(12, "walk/command"), "12 walk/command samples refused (a flood: more than 10 within 1.00 s)");
}

}  // namespace
}  // namespace walk::service
