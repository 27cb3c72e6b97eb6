// The recording's per-topic checks on a synthetic MCAP file: ticks out of order are counted, and
// the longest wall-clock wait for a new tick is found (the failover of a hot standby).
#include <gtest/gtest.h>

#include <filesystem>

#include "common/dds/topics.hpp"
#include "common/dds/types.hpp"
#include "services/tools/launcher/evaluate.hpp"
#include "common/mcap/mcap.hpp"

namespace {

namespace fs = std::filesystem;

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".mcap")).string();
}

walk::msg::GroundTruth truth(std::uint64_t tick) {
  walk::msg::GroundTruth g;
  g.tick(tick);
  g.time(static_cast<double>(tick) * 0.001);
  g.com_position().z(0.8);
  return g;
}

walk::msg::ComPlan plan(std::uint64_t tick) {
  walk::msg::ComPlan p;
  p.tick(tick);
  p.time(static_cast<double>(tick) * 0.001);
  p.control_period(0.005);
  return p;
}

TEST(Evaluate, CountsTicksOutOfOrderAndFindsTheLongestWaitForANewTick) {
  const std::string path = tempPath("evaluate-test");
  {
    walk::mcap::McapWriter w;
    w.open(path);
    const auto gt = w.addChannel(0, walk::dds::topics::kGroundTruth, "cdr", {});
    const auto cp = w.addChannel(0, walk::dds::topics::kComPlan, "cdr", {});
    // Ground truth 0..20, with ticks 10 and 11 written after 12 (two samples out of order).
    std::uint32_t seq = 0;
    std::uint64_t log = 1'000'000;
    for (std::uint64_t k : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 10, 11, 13, 14, 15, 16, 17, 18, 19, 20}) {
      const auto bytes = walk::dds::encodeCdr(truth(k));
      w.write(gt, seq++, log, log, bytes.data(), bytes.size());
      log += 1'000'000;
    }
    // Plans every 5 ticks, 1 ms apart on the wall clock, tick 10 repeated (a repeat is not a new
    // tick), then tick 15 63 ms after the repeat: 64 ms after tick 10 was first seen.
    seq = 0;
    std::uint64_t t = 100'000'000;
    for (std::uint64_t k : {0, 5, 10, 10, 15, 20}) {
      t += k == 15 ? 63'000'000 : 1'000'000;
      const auto bytes = walk::dds::encodeCdr(plan(k));
      w.write(cp, seq++, t, t, bytes.data(), bytes.size());
    }
    w.close();
  }
  const auto e = walk::launcher::evaluateRecording(path, 0.0);
  fs::remove(path);
  ASSERT_TRUE(e.ticks.count(walk::dds::topics::kGroundTruth));
  const auto& g = e.ticks.at(walk::dds::topics::kGroundTruth);
  EXPECT_EQ(g.count, 21u);
  EXPECT_EQ(g.missing_ticks, 0u);
  EXPECT_EQ(g.duplicates, 0u);
  EXPECT_EQ(g.out_of_order, 1u);  // 10 after 12; 11 after 10 is in order
  const auto& p = e.ticks.at(walk::dds::topics::kComPlan);
  EXPECT_EQ(p.distinct_ticks, 5u);
  EXPECT_EQ(p.duplicates, 1u);
  EXPECT_EQ(p.out_of_order, 0u);
  EXPECT_EQ(p.missing_ticks, 0u);
  EXPECT_EQ(p.max_gap_after_tick, 10u);
  EXPECT_EQ(p.max_gap_ns, 64'000'000u);
  // Waits from the ticks within the window: 10 -> 15 from ticks 7..17, 15 -> 20 from 16..24.
  EXPECT_EQ(p.longestWaitNear(12, 5), 64'000'000u);
  EXPECT_EQ(p.longestWaitNear(20, 4), 0u);          // tick 20 has no next one
  EXPECT_EQ(p.longestWaitNear(16, 4), 1'000'000u);  // 15 -> 20
  EXPECT_EQ(p.longestWaitNear(0, 4), 1'000'000u);   // 0 -> 5
  // The JSON summary carries both.
  EXPECT_NE(e.toJson().find("\"out_of_order\":1"), std::string::npos);
  EXPECT_NE(e.toJson().find("\"max_gap_after_tick\":10"), std::string::npos);
}

}  // namespace
