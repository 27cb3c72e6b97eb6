// Locks in the push sweep's results on the robot (walk-sweep, perturbation model impulse, toward
// +y and -y): each scheme survives a push 2 points below the limit the sweep measured and falls
// at one 3 points above, and the fourth scheme survives where the paper's QP falls.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>
#include <string>

#include "../common/harness.hpp"
#include "scenario/scenario.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSrc = WALK_SOURCE_DIR;

// Largest survivable push per scheme and direction, impulse model, push at 2.5 s, measured by
//   walk-sweep --base deploy/scenarios/robot-canonical-qp.yaml --schemes tracking,preview,qp
//              --models impulse --dirs +y,-y --verify --physical-limits
// and, for adaptive, --base deploy/scenarios/robot-canonical-adaptive.yaml --schemes adaptive
// (README, "Pushes on the robot" and "The fourth scheme on the robot"): bisection, then every 1%
// below it survived. Tracking toward +y is not monotonic above its limit (7.0% falls, 7.5%
// survives), which the 3-point margin above steps over.
const std::map<std::string, double> kLimitPlusY = {
    {"tracking", 0.065}, {"preview", 0.060}, {"qp", 0.035}, {"adaptive", 0.050}};
const std::map<std::string, double> kLimitMinusY = {
    {"tracking", 0.060}, {"preview", 0.035}, {"qp", 0.030}, {"adaptive", 0.040}};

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
  const auto r = walk::testing::run({kSrc + "/deploy/launch.sh", path, "--out", dir.string()}, 300,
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
                         [](const auto& info) {
                           return std::get<0>(info.param) + (std::get<1>(info.param) > 0 ? "PlusY" : "MinusY");
                         });

TEST(RobotPush, AdaptiveSurvivesWhereQpFalls) {
  // The paper's QP with footsteps and timing adapted (the fourth scheme) against the paper's QP,
  // toward +y at adaptive's limit (5.0%; qp's first fall is 4.5%).
  EXPECT_EQ(launch("adaptive", kLimitPlusY.at("adaptive"), 1, "adaptive-at-its-limit"), 0);
  EXPECT_EQ(launch("qp", kLimitPlusY.at("adaptive"), 1, "qp-at-adaptive-limit"), 4);
}

}  // namespace
