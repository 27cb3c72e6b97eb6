// walk-sweep end to end on the reduced plant (deploy/scenarios/canonical-qp.yaml, plant lipm: a
// run takes seconds, not the robot's minute): a monotonicity scan of one combination with the
// physical limit, checked against the runs' own verdicts (their summary.json) and against
// walk-lipm --viability computed independently (its own closed loop up to the push). Every process
// runs under the harness's hard timeout; walk-sweep stops the walk-launch it started.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "tests/integration/common/harness.hpp"

namespace fs = std::filesystem;
using walk::testing::readFile;
using walk::testing::run;

namespace {

const std::string kSrc = WALK_SOURCE_DIR;
const std::string kBin = WALK_BIN_DIR;

std::string outDir(const std::string& name) {
  const auto d = fs::path(WALK_TEST_OUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

}  // namespace

TEST(SweepSystem, ScanOnTheReducedPlantAgreesWithTheRunsAndThePhysicalLimit) {
  const std::string out = outDir("sweep-scan-lipm");
  const double step = 0.04;
  const auto r = run({kBin + "/walk-sweep", "--base", kSrc + "/deploy/scenarios/canonical-qp.yaml", "--schemes", "qp",
                      "--models", "impulse", "--dirs", "+x", "--scan", "--step", "0.04", "--max", "0.2",
                      "--scan-beyond", "1", "--physical-limits", "--jobs", "1", "--out", out + "/sweep"},
                     300, out + "/sweep.txt");
  ASSERT_FALSE(r.timed_out) << r.output;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto js = nlohmann::json::parse(readFile(out + "/sweep/sweep.json"));
  EXPECT_EQ(js.at("mode"), "scan");
  EXPECT_EQ(js.at("plant"), "lipm");
  EXPECT_GT(js.at("wall_s").get<double>(), 0.0);
  ASSERT_EQ(js.at("results").size(), 1u) << js.dump();
  const auto& c = js.at("results")[0];
  EXPECT_EQ(c.at("scheme"), "qp");
  EXPECT_EQ(c.at("direction"), "+x");
  const auto& tried = c.at("tried");
  ASSERT_GE(tried.size(), 2u) << c.dump();
  EXPECT_EQ(c.at("runs").get<std::size_t>(), tried.size());
  // The scan: 4%, 8%, ... in order, each result the run's own verdict, one run beyond the first
  // fall, and the limit and the first fall as the runs say.
  double limit = 0, first_fall = -1;
  std::size_t beyond = 0;
  for (std::size_t i = 0; i < tried.size(); ++i) {
    const double f = tried[i].at("fraction").get<double>();
    EXPECT_NEAR(f, step * static_cast<double>(i + 1), 1e-9);
    std::ostringstream id;
    id << "qp-impulse-plus-x-" << std::fixed << std::setprecision(3) << f;
    const auto summary = nlohmann::json::parse(readFile(out + "/sweep/runs/" + id.str() + "/summary.json"));
    const bool survived = summary.at("survived").get<bool>();
    EXPECT_EQ(tried[i].at("survived").get<bool>(), survived) << id.str();
    if (first_fall < 0 && survived) limit = f;
    if (first_fall >= 0) ++beyond;
    if (first_fall < 0 && !survived) first_fall = f;
  }
  EXPECT_NEAR(c.at("largest_survived").get<double>(), limit, 1e-9);
  if (first_fall > 0) {
    EXPECT_NEAR(c.at("smallest_fell").get<double>(), first_fall, 1e-9);
    EXPECT_EQ(beyond, 1u);
  } else {
    EXPECT_TRUE(c.at("smallest_fell").is_null());
  }
  // The physical limit: walk-lipm's own, from its closed loop's capture point (the distributed
  // reduced plant walks the same CoM to 5e-10 m).
  const auto via = run({kBin + "/walk-lipm", "--viability", "--json", "--scenario",
                        kSrc + "/deploy/scenarios/canonical-qp.yaml"},
                       120, out + "/viability.json");
  ASSERT_EQ(via.exit_code, 0) << via.output;
  const auto vj = nlohmann::json::parse(readFile(out + "/viability.json"));
  double expected = NAN;
  for (const auto& s : vj.at("schemes"))
    if (s.at("scheme") == "qp")
      for (const auto& l : s.at("limits"))
        if (l.at("class") == "fixed" && l.at("cop") == "soles" && l.at("direction") == "+x")
          expected = l.at("fraction").get<double>();
  ASSERT_TRUE(std::isfinite(expected));
  ASSERT_TRUE(c.at("physical_limit").is_number()) << c.dump();
  EXPECT_NEAR(c.at("physical_limit").get<double>(), expected, 1e-4);
  EXPECT_NEAR(c.at("ratio").get<double>(), limit / expected, 1e-3);
  EXPECT_LE(limit, expected) << "a run survived more than physics allows";
  const std::string md = readFile(out + "/sweep/sweep.md");
  EXPECT_NE(md.find("monotonicity scan"), std::string::npos) << md;
  EXPECT_NE(md.find("| qp | impulse | +x |"), std::string::npos) << md;
  EXPECT_GT(fs::file_size(out + "/sweep/sweep.png"), 1000u);
  // A progress line per run on stderr.
  EXPECT_NE(r.output.find("qp impulse +x"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(run 1 of ~"), std::string::npos) << r.output;
}

TEST(SweepSystem, BadDirectionsAndSchemesAreNamed) {
  const std::string out = outDir("sweep-bad-input");
  const std::string base = kSrc + "/deploy/scenarios/canonical-qp.yaml";
  const auto d = run({kBin + "/walk-sweep", "--base", base, "--dirs", "+y,z", "--out", out + "/a"}, 30, out + "/a.txt");
  EXPECT_EQ(d.exit_code, 2) << d.output;
  EXPECT_NE(d.output.find("--dirs: unknown direction 'z'"), std::string::npos) << d.output;
  EXPECT_NE(d.output.find("+y, -y, +x, -x"), std::string::npos) << d.output;
  const auto s = run({kBin + "/walk-sweep", "--base", base, "--schemes", "qp,walk", "--out", out + "/b"}, 30,
                     out + "/b.txt");
  EXPECT_EQ(s.exit_code, 2) << s.output;
  EXPECT_NE(s.output.find("--schemes: unknown scheme 'walk'"), std::string::npos) << s.output;
  EXPECT_NE(s.output.find("adaptive"), std::string::npos) << s.output;
  EXPECT_FALSE(fs::exists(out + "/a/runs")) << "a run started despite the bad input";
  EXPECT_FALSE(fs::exists(out + "/b/runs")) << "a run started despite the bad input";
}
