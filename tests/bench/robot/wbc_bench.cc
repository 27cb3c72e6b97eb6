// The whole-body controller's tick (WholeBodyController::step) along the canonical walk's
// footsteps, without (arg 0) and with (arg 1, the default: lookahead and feedback) the dynamics
// filter, whose lookahead is a second whole-body step per tick; arg 2 the lookahead without the
// feedback, arg 3 the feedback alone (the adaptive scheme's): what each costs inside walk-wbc's
// 1 ms period.
//   build/bin/walk_wbc_bench [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "common/robot/wbc.hpp"

namespace {

using walk::robot::Footstep;
using walk::robot::FootstepPlan;
using walk::robot::Side;

void WbcStep(benchmark::State& state) {
  const walk::robot::RobotConfig cfg = walk::robot::loadRobotConfig(walk::robot::defaultRobotConfigPath());
  walk::robot::WbcSettings s;
  s.dynamics_filter.enabled = state.range(0) != 0;
  if (state.range(0) == 2) s.dynamics_filter.residual_gain = 0.0;
  if (state.range(0) == 3) s.dynamics_filter.lookahead = false;
  walk::robot::WholeBodyController wbc(cfg, s);
  const Eigen::Vector3d l = wbc.target(Side::Left, 0.0).position, r = wbc.target(Side::Right, 0.0).position;
  FootstepPlan plan;
  Eigen::Vector3d feet[2] = {l, r};
  for (int k = 0; k < 6; ++k) {
    const int swing = k % 2;
    Footstep f;
    f.side = swing == 0 ? Side::Left : Side::Right;
    f.position = Eigen::Vector3d(feet[1 - swing].x() + 0.2, feet[swing].y(), 0.0);
    f.liftoff_time = 2.5 + 0.8 * k;
    f.touchdown_time = f.liftoff_time + 0.7;
    plan.steps.push_back(f);
    feet[swing] = f.position;
  }
  wbc.setPlan(plan);
  walk::robot::WbcInput in;
  in.lookahead_valid = true;
  const double z = wbc.model().comPosition().z();
  long k = 0;
  for (auto _ : state) {
    // A CoM swaying between the feet, the ticks going through the walk's single supports.
    const double t = 2.5 + 1e-3 * static_cast<double>(k % 4800);
    in.time = t;
    in.com.position = Eigen::Vector3d(0.25 * (t - 2.5), 0.05 * std::sin(3.93 * (t - 2.5)), z);
    in.com.velocity = Eigen::Vector3d(0.25, 0.05 * 3.93 * std::cos(3.93 * (t - 2.5)), 0);
    benchmark::DoNotOptimize(wbc.step(in).q_ref.data());
    ++k;
  }
}
BENCHMARK(WbcStep)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
