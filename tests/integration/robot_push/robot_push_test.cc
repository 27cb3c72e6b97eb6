// Locks in the push sweep's results on the robot (walk-sweep, default perturbation model impulse):
// each scheme survives a push 2 points below the limit the sweep measured and falls at one 2 points
// above, and the ordering between the schemes that the sweep found holds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "../common/harness.hpp"
#include "scenario/scenario.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSrc = WALK_SOURCE_DIR;

// Largest survivable push per scheme measured by
//   walk-sweep --base deploy/scenarios/robot-canonical-preview.yaml --max 0.3
// (README, "Pushes on the robot"), impulse model, push toward +y at 2.5 s: tracking 6.5%,
// preview 5.5%, qp 4.0% (qp is not monotonic there: 3% and 3.5% fall, 1, 2 and 4% survive).
const std::map<std::string, double> kMeasuredLimit = {{"tracking", 0.065}, {"preview", 0.055}, {"qp", 0.04}};

int launch(const std::string& scheme, double fraction, const std::string& name) {
  const auto dir = fs::path(WALK_TEST_OUT_DIR) / ("robot-push-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto sc = walk::scenario::loadScenarioFile(kSrc + "/deploy/scenarios/robot-canonical-" + scheme + ".yaml");
  sc.push.push.fraction = fraction;
  sc.push.push.direction = 1;
  sc.push.model = "impulse";
  sc.name = name;
  const std::string path = (dir / "scenario.yaml").string();
  {
    std::ofstream f(path);
    f << walk::scenario::toYaml(sc);
  }
  const auto r = walk::testing::run({kSrc + "/deploy/launch.sh", path, "--out", dir.string()}, 300,
                                    (dir / "launch.txt").string());
  EXPECT_FALSE(r.timed_out) << r.output;
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 4) << r.output;
  fs::remove(dir / "run.mcap");
  return r.exit_code;
}

class RobotPush : public ::testing::TestWithParam<std::string> {};

TEST_P(RobotPush, SurvivesTwoPointsBelowItsLimitFallsTwoAbove) {
  const std::string scheme = GetParam();
  const double limit = kMeasuredLimit.at(scheme);
  if (limit >= 0.02) {
    EXPECT_EQ(launch(scheme, limit - 0.02, scheme + "-below"), 0) << "should survive";
  }
  EXPECT_EQ(launch(scheme, limit + 0.02, scheme + "-above"), 4) << "should fall";
}

INSTANTIATE_TEST_SUITE_P(Schemes, RobotPush, ::testing::Values("tracking", "preview", "qp"));

TEST(RobotPush, OrderingOfTheSchemes) {
  // The sweep's ordering on the robot: tracking >= preview > qp. At preview's limit (5.5%)
  // preview survives and qp falls. Tracking and preview are within the sweep's tolerance of each
  // other in the other direction (-y: 5.5% and 4.0%), so only preview > qp is asserted.
  EXPECT_EQ(launch("preview", kMeasuredLimit.at("preview"), "preview-at-its-limit"), 0);
  EXPECT_EQ(launch("qp", kMeasuredLimit.at("preview"), "qp-at-preview-limit"), 4);
}

}  // namespace
