// No allocation in the whole-body controller's tick: the CoM reference (ComReferenceGenerator:
// a tick, a plan taken), WholeBodyController::step (with the dynamics filter's lookahead, or
// without it and with a swing re-planned in flight), the feed-forward from measured wrenches, the
// CoP tracking and the pipeline's save and restore, along the canonical walk driven by the LIPM
// core's plans (qp, or adaptive with its adapted footsteps), pushed at 2.5 s.
// Every heap allocation of this thread is counted (tests/support/alloc_counter.hpp: operator new
// and the malloc family, so Eigen's, std::vector's and Simbody's alike), after a warm-up of 2.4 s
// and over the 2000 ticks from 2.4 s to 4.4 s: the push, the first two lift-offs and touchdowns,
// 400 plans.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <vector>

#include "common/lipm/mpc.hpp"
#include "common/reference/com_reference.hpp"
#include "common/robot/wbc.hpp"
#include "tests/support/alloc_counter.hpp"

namespace walk::robot {
namespace {

using testing::AllocationCount;
using testing::CountAllocations;

constexpr int kPeriod = 5;             // plant ticks per MPC tick
constexpr int kWarmup = 2400;          // ticks before counting
constexpr int kCounted = 2000;         // ticks counted
constexpr std::int64_t kPushTick = 2500;

Footstep toRobot(const lipm::Footstep& f) {
  Footstep s;
  s.side = f.side == lipm::Stance::Left ? Side::Left : Side::Right;
  s.position = Eigen::Vector3d(f.x, f.y, 0.0);
  s.yaw = f.yaw;
  s.liftoff_time = f.liftoff_time;
  s.touchdown_time = f.touchdown_time;
  return s;
}

// The MPC's plan as the reference generator takes it; `out` keeps its horizon's size.
void toReferencePlan(const lipm::Mpc& mpc, const lipm::MpcResult& r, double z, reference::ComPlan& out) {
  const lipm::HorizonPrediction& h = mpc.horizon();
  out.jerk = Eigen::Vector2d(r.jerk_x, r.jerk_y);
  out.horizon.resize(h.t.size());
  for (std::size_t i = 0; i < h.t.size(); ++i) {
    out.horizon[i].t = h.t[i];
    out.horizon[i].position = Eigen::Vector3d(h.x[i](0), h.y[i](0), z);
    out.horizon[i].velocity = Eigen::Vector3d(h.x[i](1), h.y[i](1), 0.0);
    out.horizon[i].acceleration = Eigen::Vector3d(h.x[i](2), h.y[i](2), 0.0);
  }
}

struct Counts {
  AllocationCount mpc, reference, wbc_step, measured_wrenches, cop_tracking, save_restore, replan, landing;
  int plans = 0, replans = 0, relaxed = 0, liftoffs = 0, touchdowns = 0, landings = 0;
};

// The walk with `scheme`'s plans; the dynamics filter on for qp, off for adaptive (as walk-wbc).
Counts runWalk(lipm::Scheme scheme) {
  const RobotConfig cfg = loadRobotConfig(defaultRobotConfigPath());
  WbcSettings ws;
  ws.dynamics_filter.enabled = scheme != lipm::Scheme::Adaptive;
  WholeBodyController wbc(cfg, ws);
  wbc.reset(wbc.model().startConfiguration());
  const double z = wbc.model().comPosition().z();
  lipm::MpcParams mp = lipm::MpcParams::defaults(scheme);
  mp.lipm.com_height = z;
  lipm::Mpc mpc(mp);
  const lipm::SupportSchedule schedule = lipm::makeWalk(lipm::WalkParams{});
  FootstepPlan plan, adapted;
  for (const lipm::Footstep& f : schedule.footsteps()) plan.steps.push_back(toRobot(f));
  wbc.setPlan(plan);
  const Eigen::Vector3d c0 = wbc.model().comPosition();
  lipm::State x = lipm::State::Zero(), y = lipm::State::Zero();
  x(0) = c0.x();
  y(0) = c0.y();
  mpc.setSchedule(schedule, x, y);

  reference::ReferenceParams rp;
  const reference::ComReferenceGenerator generator(rp);
  reference::ReferenceState ref;
  reference::ComPlan plan_msg;
  lipm::MpcResult result;
  std::vector<lipm::Footstep> adapted_lipm;
  WholeBodyController::Snapshot snapshot;
  WbcInput in;
  in.q = wbc.referenceConfiguration();
  in.v = Eigen::VectorXd::Zero(wbc.model().nv());
  const double mg = 9.81 * wbc.model().totalMass();
  Counts c;
  bool in_contact_before[2] = {true, true};
  const auto counted = [](std::int64_t k, AllocationCount& into, auto&& f) {
    if (k < kWarmup) {
      f();
    } else {
      CountAllocations scope(into);
      f();
    }
  };
  double sensed_until = -1.0;
  for (std::int64_t k = 0; k < kWarmup + kCounted; ++k) {
    const double t = static_cast<double>(k) * kPlantPeriod;
    if (scheme == lipm::Scheme::Adaptive) {
      // Every swing foot touches down 40 ms early: walk-wbc lands it (landOnContact, with a
      // settle) and the MPC takes the touchdown from the estimator (senseContact).
      double fz[2] = {-50.0, -50.0};
      for (const Footstep& s : wbc.plan().steps)
        if (t > s.touchdown_time - 0.04 && t < s.touchdown_time) fz[static_cast<int>(s.side)] = 100.0;
      bool landed = false;
      counted(k, c.landing, [&] { landed = wbc.landOnContact(fz, t, 10.0, 0.02, 0.01); });
      if (landed) {
        sensed_until = t + 0.01;
        if (k >= kWarmup) ++c.landings;
      }
      mpc.senseContact(t <= sensed_until);
    }
    if (k % kPeriod == 0) {
      // The MPC on its own cart-table state (the robot's estimated one in the system), pushed once.
      if (k == kPushTick) y(1) += 0.3;
      lipm::MpcStatus st = lipm::MpcStatus::Ok;
      counted(k, c.mpc, [&] { st = mpc.step(k / kPeriod, x, y, result); });
      if (k >= kWarmup) {
        ++c.plans;
        c.relaxed += st == lipm::MpcStatus::Relaxed;
      }
      x = lipm::integrate(x, result.jerk_x, mp.control_period);
      y = lipm::integrate(y, result.jerk_y, mp.control_period);
      counted(k, c.reference, [&] {
        generator.update(ref, reference::Event::advanceTo(static_cast<std::uint64_t>(k)));
        toReferencePlan(mpc, result, z, plan_msg);
        generator.update(ref, reference::Event::planAt(static_cast<std::uint64_t>(k), plan_msg));
      });
      if (const lipm::AdaptiveMpc* a = mpc.adaptive()) {
        // The adapted footsteps re-target the swing foot in flight (walk-wbc's applyAdaptedSteps).
        counted(k, c.replan, [&] {
          a->adaptedFootsteps(adapted_lipm);
          adapted.steps.resize(adapted_lipm.size());
          for (std::size_t i = 0; i < adapted_lipm.size(); ++i) adapted.steps[i] = toRobot(adapted_lipm[i]);
          if (adapted.steps.size() == wbc.plan().steps.size() && wbc.replan(adapted, t + kPlantPeriod) && k >= kWarmup)
            ++c.replans;
        });
      }
    } else {
      counted(k, c.reference,
              [&] { generator.update(ref, reference::Event::advanceTo(static_cast<std::uint64_t>(k))); });
    }
    in.time = t;
    in.lookahead_valid = ref.mode == reference::ReferenceMode::kTracking;
    in.com.position = Eigen::Vector3d(ref.x(0), ref.y(0), ref.z);
    in.com.velocity = Eigen::Vector3d(ref.x(1), ref.y(1), 0.0);
    in.com.acceleration = Eigen::Vector3d(ref.x(2), ref.y(2), 0.0);
    if (k % kPeriod == 0) {
      // The pipeline's dropped command: a step computed and undone.
      counted(k, c.save_restore, [&] {
        wbc.save(snapshot);
        wbc.step(in);
        wbc.restore(snapshot);
      });
    }
    const WbcOutput* out = nullptr;
    counted(k, c.wbc_step, [&] { out = &wbc.step(in); });
    // Ankle wrenches as the sensors would give them: the weight on the planned stance at the ZMP.
    Eigen::Vector3d f[2], tq[2];
    for (int i = 0; i < 2; ++i) {
      const bool on = out->stance == 2 || out->stance == i;
      f[i] = Eigen::Vector3d(0, 0, on ? (out->stance == 2 ? 0.5 : 1.0) * mg : 0.0);
      tq[i] = Eigen::Vector3d::Zero();
      const bool contact = wbc.target(static_cast<Side>(i), t).in_contact;
      if (k >= kWarmup && contact != in_contact_before[i]) ++(contact ? c.touchdowns : c.liftoffs);
      in_contact_before[i] = contact;
    }
    counted(k, c.measured_wrenches, [&] { wbc.feedForwardWithMeasuredWrenches(f, tq); });
    counted(k, c.cop_tracking, [&] {
      wbc.trackCop(out->zmp.head<2>() + Eigen::Vector2d(0.005, -0.003), f, tq, Eigen::Quaterniond::Identity(),
                   ref.mode == reference::ReferenceMode::kTracking);
    });
  }
  EXPECT_EQ(ref.mode, reference::ReferenceMode::kTracking);
  EXPECT_EQ(c.plans, kCounted / kPeriod);
  EXPECT_GE(c.liftoffs, 2) << "the counted ticks must hold lift-offs";
  EXPECT_GE(c.touchdowns, 2) << "and touchdowns";
  std::printf("%s: %d plans (%d relaxed), %d lift-offs, %d touchdowns, %d swings re-planned in flight\n",
              lipm::to_string(scheme), c.plans, c.relaxed, c.liftoffs, c.touchdowns, c.replans);
  return c;
}

// Nothing outside Simbody's libraries; Simbody's own (RobotModel's kinematics and dynamics call
// it) are printed per tick.
void expectNone(const char* what, const AllocationCount& a) {
  std::printf("  %-52s %8.2f allocations per tick, %8.2f of them in Simbody\n", what,
              static_cast<double>(a.total()) / kCounted, static_cast<double>(a.in_simbody) / kCounted);
  EXPECT_EQ(a.outsideSimbody(), 0u) << what << ": " << a.new_calls << " operator new and " << a.malloc_calls
                                    << " malloc calls (" << a.bytes << " bytes), " << a.in_simbody
                                    << " of them in Simbody, in " << kCounted
                                    << " ticks; WALK_ALLOC_TRACE=5 prints where";
}

TEST(NoAlloc, WholeBodyControllerTickWithTheDynamicsFilter) {
  const Counts c = runWalk(lipm::Scheme::Qp);
  EXPECT_GT(c.relaxed, 0) << "the push must have made the QP relax (its widening path counted)";
  expectNone("the LIPM core's step (qp)", c.mpc);
  expectNone("the CoM reference", c.reference);
  expectNone("WholeBodyController::step", c.wbc_step);
  expectNone("feedForwardWithMeasuredWrenches", c.measured_wrenches);
  expectNone("trackCop", c.cop_tracking);
  expectNone("save, step, restore", c.save_restore);
}

TEST(NoAlloc, WholeBodyControllerTickWithSwingsReplannedInFlight) {
  const Counts c = runWalk(lipm::Scheme::Adaptive);
  EXPECT_GT(c.replans, 0) << "the adaptive plans must have re-targeted a swing";
  expectNone("the LIPM core's step (adaptive)", c.mpc);
  expectNone("the CoM reference", c.reference);
  expectNone("WholeBodyController::step", c.wbc_step);
  expectNone("feedForwardWithMeasuredWrenches", c.measured_wrenches);
  expectNone("trackCop", c.cop_tracking);
  expectNone("save, step, restore", c.save_restore);
  expectNone("the adapted footsteps and WholeBodyController::replan", c.replan);
  EXPECT_GT(c.landings, 0) << "the counted ticks must hold a sensed landing";
  expectNone("WholeBodyController::landOnContact", c.landing);
}

TEST(NoAlloc, RobotModelCallsAllocateOnlyInsideSimbody) {
  // Where the controller's Simbody allocations come from: RobotModel's calls, one by one, each
  // on buffers already sized (nothing outside Simbody), with Simbody's own count per call.
  const RobotConfig cfg = loadRobotConfig(defaultRobotConfigPath());
  RobotModel model(cfg);
  const Eigen::VectorXd q = model.startConfiguration();
  Eigen::VectorXd v = Eigen::VectorXd::Constant(model.nv(), 0.01), vd = Eigen::VectorXd::Zero(model.nv());
  Eigen::VectorXd tau(model.nv());
  Eigen::Matrix<double, 3, Eigen::Dynamic> jc(3, model.nv());
  Eigen::Matrix<double, 6, Eigen::Dynamic> jf(6, model.nv());
  Eigen::MatrixXd m(model.nv(), model.nv());
  const int sole = model.frameIndex(cfg.left.sole_frame);
  std::vector<FrameWrench> wrenches(2);
  wrenches[0].frame = sole;
  wrenches[1].frame = model.frameIndex(cfg.right.sole_frame);
  RobotModel::Cop cop;
  struct Call {
    const char* name;
    std::function<void()> f;
  };
  const Call calls[] = {
      {"setState", [&] { model.setState(q, v); }},
      {"comPosition", [&] { (void)model.comPosition(); }},
      {"comJacobian", [&] { model.comJacobian(jc); }},
      {"framePose", [&] { (void)model.framePose(sole); }},
      {"frameJacobian", [&] { model.frameJacobian(sole, jf); }},
      {"frameBias", [&] { (void)model.frameBias(sole); }},
      {"massMatrix", [&] { model.massMatrix(m); }},
      {"inverseDynamics", [&] { model.inverseDynamics(vd, wrenches, tau); }},
      {"wholeBodyCop", [&] { model.wholeBodyCop(vd, 0.0, cop); }},
  };
  for (const Call& c : calls) {
    c.f();  // sizes the buffers
    AllocationCount a;
    {
      CountAllocations scope(a);
      for (int i = 0; i < 10; ++i) c.f();
    }
    std::printf("  RobotModel::%-16s %6.1f allocations per call, %6.1f of them in Simbody\n", c.name,
                static_cast<double>(a.total()) / 10, static_cast<double>(a.in_simbody) / 10);
    EXPECT_EQ(a.outsideSimbody(), 0u) << c.name;
  }
}

}  // namespace
}  // namespace walk::robot
