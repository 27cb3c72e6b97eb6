// No allocation in walk-mpc's tick beyond the LIPM core's step (lipm_no_malloc_test): the CoM
// state message checked and converted (checkComState, toLipmStates), the step, and the plan
// message built (toComPlanMsg, then tick, time, status and the solver's numbers as
// MpcService::step sets them), for every scheme, on the canonical walk pushed at 2.5 s. Every heap
// allocation of this thread is counted (tests/support/alloc_counter.hpp) over 1400 MPC ticks
// (2 s to 9 s: the push, every step) after 2 s of warm-up. (Later the qp walk's LIPM, pushed
// into relaxation with its footsteps fixed, runs away: its state leaves checkComState's range.)
// The DDS write of the message is not part of it.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "common/lipm/mpc.hpp"
#include "common/service/convert.hpp"
#include "common/service/validate.hpp"
#include "services/mpc/mpc_service.hpp"
#include "tests/support/alloc_counter.hpp"

namespace walk::mpc {
namespace {

using service::vec3;
using testing::AllocationCount;
using testing::CountAllocations;

constexpr int kWarmup = 400;   // MPC ticks (5 ms) before counting
constexpr int kCounted = 1400;

struct SchemeRun {
  AllocationCount input, step, message;
  std::map<lipm::MpcStatus, int> status;
  std::size_t horizon = 0, footsteps = 0;
};

SchemeRun runScheme(lipm::Scheme scheme, double push) {
  const lipm::MpcParams mp = lipm::MpcParams::defaults(scheme);
  lipm::Mpc mpc(mp);
  mpc.setSchedule(lipm::makeWalk(lipm::WalkParams{}));
  const int period = 5;  // plant ticks per MPC tick
  lipm::State x = lipm::State::Zero(), y = lipm::State::Zero();
  lipm::MpcResult result;
  msg::ComState state;
  msg::ComPlan out;
  out.scheme(lipm::to_string(scheme));
  out.control_period(mp.control_period);
  out.horizon().resize(mpc.horizon().t.size());
  std::vector<lipm::Footstep> adapted;
  SchemeRun run;
  for (int k = 0; k < kWarmup + kCounted; ++k) {
    const std::uint64_t tick = static_cast<std::uint64_t>(k * period);
    if (tick == 2500) y(1) += push;
    // The estimator's message of this tick.
    state.tick(tick);
    state.time(static_cast<double>(tick) * 1e-3);
    state.com_position(vec3(x(0), y(0), mp.lipm.com_height));
    state.com_velocity(vec3(x(1), y(1), 0.0));
    state.com_acceleration(vec3(x(2), y(2), 0.0));
    state.cop(vec3(x(0) - mp.lipm.hOverG() * x(2), y(0) - mp.lipm.hOverG() * y(2), 0.0));
    state.stance(2);
    state.quality(1.0);
    const bool counting = k >= kWarmup;
    AllocationCount scratch;
    lipm::MpcStatus st;
    service::AxisStates xy;
    bool valid = false;
    {
      CountAllocations c(counting ? run.input : scratch);
      valid = service::checkComState(state).empty();
      xy = service::toLipmStates(state);
    }
    if (!valid) {
      ADD_FAILURE() << "tick " << tick << ": " << service::checkComState(state);
      break;
    }
    {
      CountAllocations c(counting ? run.step : scratch);
      st = mpc.step(k, xy.x, xy.y, result);
    }
    {
      CountAllocations c(counting ? run.message : scratch);
      toComPlanMsg(mpc, result, mp.lipm.com_height, 1, adapted, out);
      out.tick(tick);
      out.time(state.time());
      out.status(lipm::to_string(st));
      out.solve_time_us(result.solve_us);
      out.iterations(result.iterations);
      out.active_constraints(result.active_constraints);
    }
    if (counting) ++run.status[st];
    x = lipm::integrate(x, result.jerk_x, mp.control_period);
    y = lipm::integrate(y, result.jerk_y, mp.control_period);
  }
  run.horizon = out.horizon().size();
  run.footsteps = out.footsteps().size();
  std::printf("%s: horizon of %zu samples, %zu adapted footsteps; per MPC tick: input %.2f, step %.2f, message %.2f "
              "allocations\n",
              lipm::to_string(scheme), run.horizon, run.footsteps, static_cast<double>(run.input.total()) / kCounted,
              static_cast<double>(run.step.total()) / kCounted, static_cast<double>(run.message.total()) / kCounted);
  EXPECT_EQ(run.input.total(), 0u) << "checkComState and toLipmStates";
  EXPECT_EQ(run.step.total(), 0u) << "Mpc::step: " << run.step.new_calls << " operator new, " << run.step.malloc_calls
                                  << " malloc; WALK_ALLOC_TRACE=5 prints where";
  EXPECT_EQ(run.message.total(), 0u) << "the ComPlan message: " << run.message.new_calls << " operator new, "
                                     << run.message.malloc_calls << " malloc; WALK_ALLOC_TRACE=5 prints where";
  return run;
}

TEST(MpcServiceNoAlloc, QpTick) {
  const SchemeRun r = runScheme(lipm::Scheme::Qp, 0.15);
  EXPECT_GT(r.status.count(lipm::MpcStatus::Relaxed), 0u) << "the push must make the QP relax";
}
TEST(MpcServiceNoAlloc, PreviewTick) {
  const SchemeRun r = runScheme(lipm::Scheme::Preview, 0.1);
  EXPECT_GT(r.horizon, 2u);
}
TEST(MpcServiceNoAlloc, AdaptiveTickWithItsFootsteps) {
  const SchemeRun r = runScheme(lipm::Scheme::Adaptive, 0.3);
  EXPECT_EQ(r.footsteps, 6u) << "the adapted walk goes into the message";
}

}  // namespace
}  // namespace walk::mpc
