#pragma once
// The robot's locked push limits and the physical limit they are held against; used by
// robot_push_test (the limits) and robot_system_test (physics, on the unpushed walk it records).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "common/scenario/scenario.hpp"
#include "services/tools/robot_eval/robot_eval.hpp"
#include "tests/integration/common/harness.hpp"

namespace walk::testing {

// Largest survivable push per scheme and direction, impulse model, push at 2.5 s, measured by
//   walk-sweep --base deploy/scenarios/robot-canonical-qp.yaml --schemes tracking,preview,qp
//              --models impulse --dirs +y,-y --verify --physical-limits
// and, for adaptive, --base deploy/scenarios/robot-canonical-adaptive.yaml --schemes adaptive
// (README, "Pushes on the robot" and "The fourth scheme on the robot"): bisection, then every 1%
// below it survived. Tracking toward +y is not monotonic above its limit (7.0% falls, 7.5%
// survives), which the 3-point margin above steps over. Adaptive since its feet land on contact and
// its MPC takes the sensed touchdowns, keeping the next lift-off's time (walk-wbc
// --land-on-contact, walk-mpc --sensed-touchdown; README, "The fourth scheme on the robot"), by the
// monotonicity scan (walk-sweep --scan): +y 10.0% (11, 12 and 13% fall), -y 7.0% (8, 9 and 10%
// fall); every 1% below survives in both. Before: +y 9.0%, -y 6.0% by bisection with 3.0% falling.
inline const std::map<std::string, double> kLimitPlusY = {
    {"tracking", 0.065}, {"preview", 0.060}, {"qp", 0.035}, {"adaptive", 0.100}};
inline const std::map<std::string, double> kLimitMinusY = {
    {"tracking", 0.060}, {"preview", 0.035}, {"qp", 0.030}, {"adaptive", 0.070}};

// Physics is the referee of the locked limits (README, "Pushes on the robot"): with its footsteps
// fixed (and for adaptive with footsteps and timing adapted) no controller brings back a LIPM whose
// capture point a push sends beyond walk-lipm --viability's interval [xi_min, xi_max] (true soles).
// From the scheme's own capture point at the push time, on ground truth of its unpushed walk `e`
// (of `scenario`), the limit is omega (xi_max - xi) toward +y and omega (xi - xi_min) toward -y,
// as a fraction of sqrt(2 g h) (walk-sweep --physical-limits). README: 7.2 / 9.1% (tracking),
// 7.8 / 8.4% (preview), 9.2 / 7.0% (qp), 21.9 / 9.9% (adaptive). The locked limits must lie
// below (the robot's angular momentum can add a little: tracking survived 7.5% toward +y once,
// above the grid's limit).
inline void expectLockedLimitsBelowThePhysicalLimit(const std::string& scheme, const std::string& scenario,
                                                    const walk::sim::RobotEvaluation& e, const std::string& out_dir) {
  const auto sc = walk::scenario::loadScenarioFile(scenario);
  const double t_push = 2.5;
  const auto via = run({std::string(WALK_BIN_DIR) + "/walk-lipm", "--viability", "--json", "--scenario", scenario,
                        "--push-time", "2.5"},
                       120, (std::filesystem::path(out_dir) / "viability.txt").string());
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

}  // namespace walk::testing
