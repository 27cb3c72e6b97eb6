// Locks in the push sweep's results on the robot (walk-sweep, perturbation model impulse, toward
// +y and -y): each scheme survives a push 2 points below the limit the sweep measured and falls
// at one 3 points above, and the fourth scheme survives where the paper's QP falls.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/integration/common/harness.hpp"
#include "tests/integration/common/push_limits.hpp"
#include "services/tools/robot_eval/robot_eval.hpp"
#include "common/scenario/scenario.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSrc = WALK_SOURCE_DIR;

using walk::testing::kLimitMinusY;
using walk::testing::kLimitPlusY;

// Runs the canonical walk of `scheme` with a push of `fraction` toward `direction` at 2.5 s;
// returns walk-launch's exit code (0 survived, 4 fell).
int launch(const std::string& scheme, double fraction, int direction, const std::string& name) {
  const auto dir = fs::path(WALK_TEST_OUT_DIR) / ("robot-push-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto sc = walk::scenario::loadScenarioFile(kSrc + "/deploy/scenarios/robot-canonical-" + scheme + ".yaml");
  sc.push.push.fraction = fraction;
  sc.push.push.direction = direction;
  sc.push.model = "impulse";
  sc.name = name;
  const std::string path = (dir / "scenario.yaml").string();
  {
    std::ofstream f(path);
    f << walk::scenario::toYaml(sc);
  }
  // Without walk-viz, which only draws (robot_system_test's launch()).
  const auto r = walk::testing::run({kSrc + "/deploy/launch.sh", path, "--out", dir.string(), "--viz", "off"}, 300,
                                    (dir / "launch.txt").string());
  EXPECT_FALSE(r.timed_out) << r.output;
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 4) << r.output;
  fs::remove(dir / "run.mcap");
  return r.exit_code;
}

class RobotPush : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(RobotPush, SurvivesTwoPointsBelowItsLimitFallsThreeAbove) {
  const auto [scheme, direction] = GetParam();
  const double limit = (direction > 0 ? kLimitPlusY : kLimitMinusY).at(scheme);
  const std::string name = scheme + (direction > 0 ? "-plus-y" : "-minus-y");
  if (limit >= 0.02) {
    EXPECT_EQ(launch(scheme, limit - 0.02, direction, name + "-below"), 0) << "should survive";
  }
  EXPECT_EQ(launch(scheme, limit + 0.03, direction, name + "-above"), 4) << "should fall";
}

INSTANTIATE_TEST_SUITE_P(Schemes, RobotPush,
                         ::testing::Combine(::testing::Values("tracking", "preview", "qp", "adaptive"),
                                            ::testing::Values(1, -1)),
                         [](const auto& p) {
                           return std::get<0>(p.param) + (std::get<1>(p.param) > 0 ? "PlusY" : "MinusY");
                         });

// The locked limits against physics: RobotScheme.CanonicalWalkSurvivesOnTheRobot (robot_system_test), on
// the unpushed walk it records (tests/integration/common/push_limits.hpp).

TEST(RobotPush, AdaptiveSurvivesWhereQpFalls) {
  // The paper's QP with footsteps and timing adapted (the fourth scheme) against the paper's QP,
  // toward +y at adaptive's limit (10.0%; qp's first fall is 4.5%).
  EXPECT_EQ(launch("adaptive", kLimitPlusY.at("adaptive"), 1, "adaptive-at-its-limit"), 0);
  EXPECT_EQ(launch("qp", kLimitPlusY.at("adaptive"), 1, "qp-at-adaptive-limit"), 4);
}

}  // namespace
