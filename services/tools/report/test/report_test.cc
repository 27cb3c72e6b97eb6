#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/dds/types.hpp"
#include "common/mcap/mcap.hpp"
#include "services/tools/report/report.hpp"

namespace walk::report {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()))).string();
}

TEST(Report, CountsRatesAndLatency) {
  const std::string path = tempPath("report") + ".mcap";
  const std::uint64_t t0 = 1'700'000'000'000'000'000ull;
  {
    mcap::McapWriter w;
    w.open(path);
    const auto s1 = w.addSchema("walk::msg::PlantState", "omgidl", "-");
    const auto s2 = w.addSchema("walk::msg::JointCommand", "omgidl", "-");
    const auto c1 = w.addChannel(s1, "plant/state", "cdr");
    const auto c2 = w.addChannel(s2, "wbc/joint_command", "cdr");
    for (std::uint32_t k = 0; k < 100; ++k) {
      msg::PlantState s;
      s.tick(k);
      s.q({0.5 * k, 1.0});
      const auto b = dds::encodeCdr(s);
      const std::uint64_t ts = t0 + 1'000'000ull * k;
      w.write(c1, k, ts, ts, b.data(), b.size());
      msg::JointCommand c;
      c.tick(k);
      const auto bc = dds::encodeCdr(c);
      const std::uint64_t tc = ts + (100 + k) * 1000ull;  // latency 100 + k us
      w.write(c2, k, tc, tc, bc.data(), bc.size());
    }
    w.close();
  }
  const auto rec = recording::read(path);
  const auto r = analyze(rec);
  ASSERT_EQ(r.topics.size(), 2u);
  EXPECT_EQ(r.topics[0].topic, "plant/state");
  EXPECT_EQ(r.topics[0].count, 100u);
  EXPECT_NEAR(r.topics[0].rate_hz, 1000.0, 1e-3);
  EXPECT_EQ(r.topics[0].undecodable, 0u);
  ASSERT_EQ(r.latency.size(), 1u);
  EXPECT_EQ(r.latency[0].topic, "wbc/joint_command");
  EXPECT_EQ(r.latency[0].n, 100u);
  // latencies are 100..199 us: median 149.5, p99 at rank 0.99 * 99 = 98.01 -> 198.01, max 199
  EXPECT_NEAR(r.latency[0].median_us, 149.5, 1e-3);
  EXPECT_NEAR(r.latency[0].p99_us, 198.01, 1e-3);
  EXPECT_NEAR(r.latency[0].max_us, 199.0, 1e-3);

  const std::string dir = tempPath("report_csv");
  const auto files = writeCsv(rec, dir);
  ASSERT_EQ(files.size(), 2u);
  std::ifstream in(dir + "/plant_state.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("log_time_ns,publish_time_ns,", 0), 0u) << header;
  EXPECT_NE(header.find("q.0"), std::string::npos);
  int rows = 0;
  std::string line;
  std::string row7;
  while (std::getline(in, line)) {
    if (rows == 7) row7 = line;
    ++rows;
  }
  EXPECT_EQ(rows, 100);
  EXPECT_NE(row7.find("3.5"), std::string::npos) << row7;  // q[0] = 0.5 * 7
  std::filesystem::remove_all(dir);
  std::remove(path.c_str());
}

TEST(Report, LateralSeriesFromGroundTruthAndPlan) {
  const std::string path = tempPath("report_lateral") + ".mcap";
  {
    mcap::McapWriter w;
    w.open(path);
    const auto cg = w.addChannel(w.addSchema("walk::msg::GroundTruth", "omgidl", "-"), "plant/ground_truth", "cdr");
    const auto cp = w.addChannel(w.addSchema("walk::msg::FootstepPlan", "omgidl", "-"), "planner/footstep_plan", "cdr");
    for (std::uint32_t k = 0; k < 10; ++k) {
      msg::GroundTruth g;
      g.time(0.001 * k);
      g.com_position().y(0.01 * k);
      g.cop().y(-0.02 * k);
      const auto b = dds::encodeCdr(g);
      w.write(cg, k, 1000 + k, 1000 + k, b.data(), b.size());
    }
    msg::FootstepPlan p;
    msg::SupportPhase ph;
    ph.t_start(0.0);
    ph.t_end(2.5);
    ph.y_min(-0.17);
    ph.y_max(0.17);
    p.phases().push_back(ph);
    const auto b = dds::encodeCdr(p);
    w.write(cp, 0, 2000, 2000, b.data(), b.size());
    w.close();
  }
  const auto s = lateralSeries(recording::read(path));
  ASSERT_EQ(s.t_com.size(), 10u);
  EXPECT_EQ(s.com_source, "plant/ground_truth");
  EXPECT_DOUBLE_EQ(s.com_y[4], 0.04);
  EXPECT_DOUBLE_EQ(s.cop_y[4], -0.08);
  ASSERT_EQ(s.t_bounds.size(), 2u);
  EXPECT_DOUBLE_EQ(s.t_bounds[1], 2.5);
  EXPECT_DOUBLE_EQ(s.y_min[0], -0.17);
  std::remove(path.c_str());
}

TEST(Report, QuantileInterpolates) {
  EXPECT_DOUBLE_EQ(quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0}, 0.5), 1.5);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0, 3.0, 4.0}, 1.0), 4.0);
}

}  // namespace
}  // namespace walk::report
