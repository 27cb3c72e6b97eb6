// walk-sweep's decision logic (services/tools/sweep/search.hpp) against hand-made plants: a threshold
// (monotone), a threshold with an island of survival above it, all fall, all survive.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "services/tools/sweep/search.hpp"

using walk::sweep::analyse;
using walk::sweep::bisectionMidpoint;
using walk::sweep::Mode;
using walk::sweep::Search;
using walk::sweep::SearchSettings;

namespace {

// Runs the search to the end against `survives`; returns it with every fraction it ran.
Search drive(const SearchSettings& s, const std::function<bool(double)>& survives, std::vector<double>* order = nullptr) {
  Search search(s);
  for (int guard = 0; guard < 1000; ++guard) {
    const auto f = search.next();
    if (!f) return search;
    if (order) order->push_back(*f);
    search.record(*f, survives(*f));
  }
  ADD_FAILURE() << "the search did not end in 1000 runs";
  return search;
}

SearchSettings settings(Mode m) {
  SearchSettings s;
  s.mode = m;
  s.max = 0.3;
  s.tolerance = 0.01;
  s.step = 0.01;
  s.beyond = 2;
  return s;
}

}  // namespace

TEST(SweepSearch, AnalyseMonotone) {
  const auto o = analyse({{0.01, true}, {0.02, true}, {0.03, true}, {0.04, false}, {0.05, false}});
  EXPECT_DOUBLE_EQ(o.limit, 0.03);
  EXPECT_DOUBLE_EQ(o.first_fall, 0.04);
  EXPECT_TRUE(o.monotonic());
  EXPECT_EQ(o.runs, 5);
}

TEST(SweepSearch, AnalyseContradiction) {
  const auto o = analyse({{0.01, true}, {0.02, true}, {0.03, false}, {0.04, true}, {0.05, false}, {0.06, true}});
  EXPECT_DOUBLE_EQ(o.limit, 0.02);
  EXPECT_DOUBLE_EQ(o.first_fall, 0.03);
  ASSERT_EQ(o.contradictions.size(), 2u);
  EXPECT_DOUBLE_EQ(o.contradictions[0], 0.04);
  EXPECT_DOUBLE_EQ(o.contradictions[1], 0.06);
  EXPECT_FALSE(o.monotonic());
}

TEST(SweepSearch, AnalyseEmptyAndAllFall) {
  const auto none = analyse({});
  EXPECT_EQ(none.limit, 0);
  EXPECT_LT(none.first_fall, 0);
  EXPECT_EQ(none.runs, 0);
  const auto all = analyse({{0.01, false}, {0.02, false}});
  EXPECT_EQ(all.limit, 0);
  EXPECT_DOUBLE_EQ(all.first_fall, 0.01);
  EXPECT_TRUE(all.monotonic());
}

TEST(SweepSearch, BisectionMidpointOnTheHalfToleranceGrid) {
  EXPECT_DOUBLE_EQ(*bisectionMidpoint(0.0, 0.3, 0.01), 0.15);
  EXPECT_DOUBLE_EQ(*bisectionMidpoint(0.0, 0.0375, 0.01), 0.02);  // 0.01875 rounds to 0.02
  EXPECT_FALSE(bisectionMidpoint(0.04, 0.05, 0.01));               // narrow enough
}

TEST(SweepSearch, ScanMonotoneStopsTwoAboveTheFall) {
  std::vector<double> order;
  const auto s = drive(settings(Mode::Scan), [](double f) { return f < 0.045; }, &order);
  const auto o = s.outcome();
  EXPECT_NEAR(o.limit, 0.04, 1e-12);
  EXPECT_NEAR(o.first_fall, 0.05, 1e-12);
  EXPECT_TRUE(o.monotonic());
  EXPECT_EQ(o.runs, 7);  // 1..4 survive, 5 falls, 6 and 7 beyond
  ASSERT_EQ(order.size(), 7u);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_NEAR(order[i], 0.01 * static_cast<double>(i + 1), 1e-12);
}

TEST(SweepSearch, ScanFindsSurvivalAboveTheFirstFall) {
  // Falls at 3% only: the scan runs 4% and 5% and reports them.
  const auto s = drive(settings(Mode::Scan), [](double f) { return std::abs(f - 0.03) > 1e-6 && f < 0.055; });
  const auto o = s.outcome();
  EXPECT_NEAR(o.limit, 0.02, 1e-12);
  EXPECT_NEAR(o.first_fall, 0.03, 1e-12);
  ASSERT_EQ(o.contradictions.size(), 2u);
  EXPECT_NEAR(o.contradictions[0], 0.04, 1e-12);
  EXPECT_NEAR(o.contradictions[1], 0.05, 1e-12);
  EXPECT_EQ(o.runs, 5);
}

TEST(SweepSearch, ScanAllFallAndAllSurvive) {
  const auto fall = drive(settings(Mode::Scan), [](double) { return false; });
  EXPECT_EQ(fall.outcome().limit, 0);
  EXPECT_NEAR(fall.outcome().first_fall, 0.01, 1e-12);
  EXPECT_EQ(fall.outcome().runs, 3);
  auto s = settings(Mode::Scan);
  s.max = 0.05;
  const auto up = drive(s, [](double) { return true; });
  EXPECT_NEAR(up.outcome().limit, 0.05, 1e-12);
  EXPECT_LT(up.outcome().first_fall, 0);
  EXPECT_EQ(up.outcome().runs, 5);
  const auto zero = drive(settings(Mode::Scan), [](double f) { return f < 0.025; });
  EXPECT_EQ(zero.outcome().runs, 5);  // stops at the fall with beyond 2 ...
  auto s0 = settings(Mode::Scan);
  s0.beyond = 0;
  EXPECT_EQ(drive(s0, [](double f) { return f < 0.025; }).outcome().runs, 3);  // ... at it with 0
}

TEST(SweepSearch, BisectionBracketsTheThreshold) {
  const auto s = drive(settings(Mode::Bisect), [](double f) { return f < 0.0437; });
  EXPECT_TRUE(s.bisectionDone());
  EXPECT_LE(s.bisectionHi() - s.bisectionLo(), 0.01 + 1e-12);
  EXPECT_LT(s.bisectionLo(), 0.0437);
  EXPECT_GE(s.bisectionHi(), 0.0437);
  EXPECT_NEAR(s.outcome().limit, s.bisectionLo(), 1e-12);
  EXPECT_LE(s.outcome().runs, 7);
  // Every fraction on the tolerance/2 grid.
  for (const auto& r : s.results()) EXPECT_NEAR(std::round(r.first / 0.005) * 0.005, r.first, 1e-12);
}

TEST(SweepSearch, BisectionAllSurviveAndAllFall) {
  const auto up = drive(settings(Mode::Bisect), [](double) { return true; });
  EXPECT_EQ(up.outcome().runs, 1);
  EXPECT_NEAR(up.outcome().limit, 0.3, 1e-12);
  const auto down = drive(settings(Mode::Bisect), [](double) { return false; });
  EXPECT_EQ(down.outcome().limit, 0);
  EXPECT_LE(down.bisectionHi(), 0.01 + 1e-12);
}

TEST(SweepSearch, VerifyScansBelowTheBisectionAndCatchesAFall) {
  // The bisection's path: 0.3, 0.15, 0.075 fall, 0.04 survives, 0.06 and 0.05 fall (bracket
  // 0.04-0.05). A hidden fall at 2% only the scan below finds.
  std::set<double> ran;
  const auto s = drive(settings(Mode::Verify), [&](double f) {
    ran.insert(std::round(f * 1e6) / 1e6);
    return f < 0.05 && std::abs(f - 0.02) > 1e-6;
  });
  EXPECT_NEAR(s.bisectionLo(), 0.04, 1e-12);
  EXPECT_NEAR(s.bisectionHi(), 0.05, 1e-12);
  for (double f : {0.01, 0.02, 0.03}) EXPECT_TRUE(ran.count(f)) << f;
  const auto o = s.outcome();
  EXPECT_NEAR(o.limit, 0.01, 1e-12);
  EXPECT_NEAR(o.first_fall, 0.02, 1e-12);
  ASSERT_EQ(o.contradictions.size(), 2u);  // 3% and 4% survived above it
  EXPECT_NEAR(o.contradictions[0], 0.03, 1e-12);
  EXPECT_NEAR(o.contradictions[1], 0.04, 1e-12);
  for (const auto& r : s.results()) EXPECT_LT(r.first, 0.3 + 1e-12);
}

TEST(SweepSearch, VerifyMonotoneKeepsTheBisectionsResult) {
  const auto s = drive(settings(Mode::Verify), [](double f) { return f < 0.05; });
  const auto o = s.outcome();
  EXPECT_NEAR(o.limit, s.bisectionLo(), 1e-12);
  EXPECT_TRUE(o.monotonic());
  EXPECT_EQ(s.remainingEstimate(), 0);
}

TEST(SweepSearch, BadSettingsNameTheField) {
  SearchSettings s;
  s.step = 0;
  EXPECT_THROW(Search{s}, std::invalid_argument);
  try {
    Search{s};
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos) << e.what();
  }
  s = SearchSettings{};
  s.beyond = -1;
  EXPECT_THROW(Search{s}, std::invalid_argument);
}
