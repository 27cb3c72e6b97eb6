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
#include "services/tools/robot_eval/robot_eval.hpp"
#include "common/scenario/scenario.hpp"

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

// Runs the canonical walk of `scheme` with a push of `fraction` toward `direction` at 2.5 s;
// returns walk-launch's exit code (0 survived, 4 fell). The recording is kept if `keep`.
int launch(const std::string& scheme, double fraction, int direction, const std::string& name, bool keep = false) {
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
  if (!keep) fs::remove(dir / "run.mcap");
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

// Physics is the referee of the locked limits (README, "Pushes on the robot"): with its footsteps
// fixed (and for adaptive with footsteps and timing adapted) no controller brings back a LIPM whose
// capture point a push sends beyond walk-lipm --viability's interval [xi_min, xi_max] (true soles).
// From the scheme's own capture point at the push time, on ground truth of its unpushed walk, the
// limit is omega (xi_max - xi) toward +y and omega (xi - xi_min) toward -y, as a fraction of
// sqrt(2 g h) (walk-sweep --physical-limits). README: 7.2 / 9.1% (tracking), 7.8 / 8.4% (preview),
// 9.2 / 7.0% (qp), 21.5 / 10.2% (adaptive). The locked limits must lie below (the robot's angular
// momentum can add a little: tracking survived 7.5% toward +y once, above the grid's limit).
class RobotPhysicalLimit : public ::testing::TestWithParam<std::string> {};

TEST_P(RobotPhysicalLimit, LockedLimitsAreBelowThePhysicalLimit) {
  const std::string scheme = GetParam();
  const std::string name = scheme + "-unpushed";
  ASSERT_EQ(launch(scheme, 0.0, 1, name, true), 0) << "the unpushed walk must survive";
  const auto dir = fs::path(WALK_TEST_OUT_DIR) / ("robot-push-" + name);
  const std::string scenario = kSrc + "/deploy/scenarios/robot-canonical-" + scheme + ".yaml";
  const auto sc = walk::scenario::loadScenarioFile(scenario);
  const double t_push = 2.5;
  const auto via = walk::testing::run({std::string(WALK_BIN_DIR) + "/walk-lipm", "--viability", "--json", "--scenario",
                                       scenario, "--push-time", "2.5"},
                                      120, (dir / "viability.txt").string());
  ASSERT_EQ(via.exit_code, 0) << via.output;
  const auto js = nlohmann::json::parse(via.output);
  const std::string cls = scheme == "adaptive" ? "steps_timing" : "fixed";
  double xi_min = NAN, xi_max = NAN;
  for (const auto& c : js.at("intervals"))
    if (c.at("class") == cls && c.at("cop") == "soles") {
      xi_min = c.at("y").at("min").get<double>();
      xi_max = c.at("y").at("max").get<double>();
    }
  ASSERT_TRUE(std::isfinite(xi_min) && std::isfinite(xi_max)) << js.dump().substr(0, 400);
  const double omega = js.at("omega").get<double>();
  const double unit = std::sqrt(2.0 * sc.mpc.lipm.gravity * sc.push.push.drop_height);
  const auto e = walk::sim::evaluateRobotRecording((dir / "run.mcap").string());
  fs::remove(dir / "run.mcap");
  const auto k = static_cast<std::size_t>(std::lround(t_push / 0.001));
  ASSERT_GT(e.ticks.size(), k);
  ASSERT_NEAR(e.ticks[k].t, t_push, 1e-9);
  const double xi = e.ticks[k].com.y() + e.ticks[k].com_vel.y() / omega;
  const double plus = omega * (xi_max - xi) / unit, minus = omega * (xi - xi_min) / unit;
  std::printf("[%s] capture point at %.1f s %.4f m in [%.4f, %.4f] (%s): physical limit +y %.2f%%, -y %.2f%%; "
              "locked %.1f%%, %.1f%%\n",
              scheme.c_str(), t_push, xi, xi_min, xi_max, cls.c_str(), 100 * plus, 100 * minus,
              100 * kLimitPlusY.at(scheme), 100 * kLimitMinusY.at(scheme));
  EXPECT_LT(kLimitPlusY.at(scheme), plus) << "the locked +y limit beats physics";
  EXPECT_LT(kLimitMinusY.at(scheme), minus) << "the locked -y limit beats physics";
}

INSTANTIATE_TEST_SUITE_P(Schemes, RobotPhysicalLimit, ::testing::Values("tracking", "preview", "qp", "adaptive"));

TEST(RobotPush, AdaptiveSurvivesWhereQpFalls) {
  // The paper's QP with footsteps and timing adapted (the fourth scheme) against the paper's QP,
  // toward +y at adaptive's limit (5.0%; qp's first fall is 4.5%).
  EXPECT_EQ(launch("adaptive", kLimitPlusY.at("adaptive"), 1, "adaptive-at-its-limit"), 0);
  EXPECT_EQ(launch("qp", kLimitPlusY.at("adaptive"), 1, "qp-at-adaptive-limit"), 4);
}

}  // namespace
