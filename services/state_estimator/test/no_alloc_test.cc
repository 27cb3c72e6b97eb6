// No allocation in walk-estimator's tick on the robot (RobotComSource: kinematics anchored on the
// feet in contact, touchdowns and lift-offs from the ankle sensors), and what the Simbody plant's
// step allocates, on the canonical qp walk in one process: the plant, the estimator's source, the
// LIPM core's qp on the estimated state (the model's acceleration fed back), the CoM reference
// and the whole-body controller with its dynamics filter, as the services chain them in lockstep,
// pushed by 2% of the robot's mass at 2.5 s. After 2.4 s of warm-up every heap allocation of this
// thread is counted (tests/support/alloc_counter.hpp) over the 2000 ticks from 2.4 s to 4.4 s:
// the push, two lift-offs and two touchdowns seen by the estimator. And the reduced plant's path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/lipm/mpc.hpp"
#include "common/reference/com_reference.hpp"
#include "common/robot/wbc.hpp"
#include "common/service/convert.hpp"
#include "common/service/validate.hpp"
#include "services/state_estimator/estimator.hpp"
#include "services/state_estimator/robot_source.hpp"
#include "sim/plant/plant.hpp"
#include "tests/support/alloc_counter.hpp"

namespace walk::estimator {
namespace {

using service::vec3;
using testing::AllocationCount;
using testing::CountAllocations;

msg::Vec3 m3(const Eigen::Vector3d& v) { return vec3(v.x(), v.y(), v.z()); }

// The plant's sensors into a message sized once (walk-plant's publishTick does the same).
void toMsg(const sim::Sensors& s, msg::PlantState& m) {
  m.tick(s.tick);
  m.time(s.time);
  m.q().resize(static_cast<std::size_t>(s.q.size()));
  m.qd().resize(static_cast<std::size_t>(s.qd.size()));
  for (int j = 0; j < s.q.size(); ++j) {
    m.q()[static_cast<std::size_t>(j)] = s.q(j);
    m.qd()[static_cast<std::size_t>(j)] = s.qd(j);
  }
  m.imu_orientation().w(s.imu_orientation.w());
  m.imu_orientation().x(s.imu_orientation.x());
  m.imu_orientation().y(s.imu_orientation.y());
  m.imu_orientation().z(s.imu_orientation.z());
  m.imu_angular_velocity(m3(s.imu_angular_velocity));
  m.imu_linear_acceleration(m3(s.imu_linear_acceleration));
  m.ankle_left().force(m3(s.ankle_left.force));
  m.ankle_left().torque(m3(s.ankle_left.torque));
  m.ankle_right().force(m3(s.ankle_right.force));
  m.ankle_right().torque(m3(s.ankle_right.torque));
}

TEST(EstimatorNoAlloc, RobotSourceTickOnAWalkingRobotAndThePlantsStep) {
  constexpr int kWarmup = 2400, kCounted = 2000, kPeriod = 5;
  sim::Plant plant;
  plant.resetToStart();
  sim::Perturbation push;
  push.mass = 0.02 * plant.model().totalMass();
  push.time = 2.5;
  push.duration = 0.01;
  plant.schedulePerturbation(push);
  const robot::RobotConfig cfg = robot::loadRobotConfig(plant.config().robot_config);
  RobotComSource source(cfg);
  robot::WbcSettings ws;
  ws.dynamics_filter.enabled = true;
  robot::WholeBodyController wbc(cfg, ws);
  wbc.reset(wbc.model().standingConfiguration(plant.sensors().q));
  const double z = wbc.model().comPosition().z();
  ws.dynamics_filter.com_height = z;
  lipm::MpcParams mp = lipm::MpcParams::defaults(lipm::Scheme::Qp);
  mp.lipm.com_height = z;
  lipm::Mpc mpc(mp);
  const lipm::SupportSchedule schedule = lipm::makeWalk(lipm::WalkParams{});
  robot::FootstepPlan steps;
  for (const lipm::Footstep& f : schedule.footsteps()) {
    robot::Footstep s;
    s.side = f.side == lipm::Stance::Left ? robot::Side::Left : robot::Side::Right;
    s.position = Eigen::Vector3d(f.x, f.y, 0.0);
    s.yaw = f.yaw;
    s.liftoff_time = f.liftoff_time;
    s.touchdown_time = f.touchdown_time;
    steps.steps.push_back(s);
  }
  wbc.setPlan(steps);
  mpc.setSchedule(schedule);
  const reference::ComReferenceGenerator generator{reference::ReferenceParams{}};
  reference::ReferenceState ref;
  reference::ComPlan plan;
  lipm::MpcResult result;
  bool have_result = false;
  robot::WbcInput in;
  in.q = wbc.referenceConfiguration();
  in.v = Eigen::VectorXd::Zero(wbc.model().nv());
  sim::JointCommand cmd;
  msg::PlantState state;
  state.joint_names(plant.jointNames());
  msg::ComState com;
  AllocationCount estimator, plant_step, scratch;
  int touchdowns = 0, liftoffs = 0, last_stance = 2;
  for (int k = 0; k < kWarmup + kCounted; ++k) {
    const bool counting = k >= kWarmup;
    toMsg(plant.sensors(), state);
    std::string err;
    {
      CountAllocations c(counting ? estimator : scratch);
      com.tick(state.tick());
      com.time(state.time());
      err = source(state, com);
      if (err.empty()) err = service::checkComState(com);
    }
    ASSERT_EQ(err, "") << "tick " << k;
    if (counting && com.stance() != last_stance) ++(com.stance() == 2 ? touchdowns : liftoffs);
    last_stance = com.stance();
    // The rest of the chain, not counted here (robot_no_alloc_test, mpc_service_no_alloc_test).
    generator.update(ref, reference::Event::advanceTo(static_cast<std::uint64_t>(k)));
    if (k % kPeriod == 0) {
      service::AxisStates xy = service::toLipmStates(com);
      if (have_result) {
        xy.x(2) = result.next_x(2);
        xy.y(2) = result.next_y(2);
      }
      mpc.step(k / kPeriod, xy.x, xy.y, result);
      have_result = true;
      const lipm::HorizonPrediction& h = mpc.horizon();
      plan.jerk = Eigen::Vector2d(result.jerk_x, result.jerk_y);
      plan.horizon.resize(h.t.size());
      for (std::size_t i = 0; i < h.t.size(); ++i) {
        plan.horizon[i].t = h.t[i];
        plan.horizon[i].position = Eigen::Vector3d(h.x[i](0), h.y[i](0), z);
        plan.horizon[i].velocity = Eigen::Vector3d(h.x[i](1), h.y[i](1), 0.0);
        plan.horizon[i].acceleration = Eigen::Vector3d(h.x[i](2), h.y[i](2), 0.0);
      }
      generator.update(ref, reference::Event::planAt(static_cast<std::uint64_t>(k), plan));
    }
    in.time = plant.time();
    in.lookahead_valid = true;
    in.com.position = Eigen::Vector3d(ref.x(0), ref.y(0), ref.z);
    in.com.velocity = Eigen::Vector3d(ref.x(1), ref.y(1), 0.0);
    in.com.acceleration = Eigen::Vector3d(ref.x(2), ref.y(2), 0.0);
    const robot::WbcOutput& out = wbc.step(in);
    cmd.q_ref = out.q_ref;
    cmd.qd_ref = out.qd_ref;
    cmd.tau_ff = out.tau_ff;
    {
      CountAllocations c(counting ? plant_step : scratch);
      plant.step(cmd);
    }
  }
  const sim::GroundTruth& g = plant.groundTruth();
  std::printf("at %.1f s: CoM (%.3f, %.3f) m, %s; estimator's touchdowns %d, lift-offs %d\n", g.time,
              g.com_position.x(), g.com_position.y(), g.fall ? "fell" : "walking", touchdowns, liftoffs);
  std::printf("per tick: estimator %.2f allocations (%.2f in Simbody); plant step %.1f allocations (%.1f in "
              "Simbody, %.1f kB)\n",
              static_cast<double>(estimator.total()) / kCounted, static_cast<double>(estimator.in_simbody) / kCounted,
              static_cast<double>(plant_step.total()) / kCounted, static_cast<double>(plant_step.in_simbody) / kCounted,
              static_cast<double>(plant_step.bytes) / kCounted / 1024.0);
  EXPECT_FALSE(g.fall);
  EXPECT_GT(g.com_position.x(), 0.15) << "the robot walked";
  EXPECT_GE(liftoffs, 2) << "the counted ticks must hold lift-offs";
  EXPECT_GE(touchdowns, 2) << "and touchdowns";
  EXPECT_EQ(estimator.outsideSimbody(), 0u)
      << "RobotComSource: " << estimator.new_calls << " operator new, " << estimator.malloc_calls << " malloc, "
      << estimator.in_simbody << " of them in Simbody; WALK_ALLOC_TRACE=5 prints where";
  EXPECT_EQ(plant_step.outsideSimbody(), 0u)
      << "Plant::step outside Simbody: " << plant_step.outsideSimbody() << "; WALK_ALLOC_TRACE=5 prints where";
}

TEST(EstimatorNoAlloc, ReducedPlantTick) {
  // The reduced plant's path of Estimator::step: the cart encoders and IMU (cartComSource), the
  // CoP of the ankle wrenches (copFromWrenches), the stance of the footstep plan's phase, the
  // check; 2000 ticks through the canonical walk's single and double supports.
  const lipm::SupportSchedule schedule = lipm::makeWalk(lipm::WalkParams{});
  msg::PlantState s;
  s.joint_names({"cart_x", "cart_y"});
  s.q().assign(2, 0.0);
  s.qd().assign(2, 0.0);
  msg::ComState out;
  AllocationCount count, scratch;
  int stances = 0, last = -1;
  for (int k = 0; k < 100 + 2000; ++k) {
    const double t = 2.4 + 1e-3 * k;
    s.tick(static_cast<std::uint64_t>(k));
    s.time(t);
    s.q()[0] = 0.1 * t;
    s.q()[1] = 0.05 * std::sin(4.0 * t);
    s.qd()[1] = 0.2 * std::cos(4.0 * t);
    s.imu_linear_acceleration(vec3(0.0, -0.8 * std::sin(4.0 * t), 9.81));
    s.ankle_left().force(vec3(0.0, 0.0, 300.0 + 200.0 * std::sin(4.0 * t)));
    s.ankle_right().force(vec3(0.0, 0.0, 300.0 - 200.0 * std::sin(4.0 * t)));
    std::string err;
    bool contact = false;
    {
      CountAllocations c(k >= 100 ? count : scratch);
      out.tick(s.tick());
      out.time(s.time());
      const bool cart = s.joint_names().size() == 2 && s.joint_names()[0] == "cart_x";
      if (cart) err = cartComSource(s, out, 0.8);
      double zx = 0, zy = 0, fz = 0;
      contact = copFromWrenches(s.ankle_left(), s.ankle_left_position(), s.ankle_right(), s.ankle_right_position(),
                                zx, zy, fz);
      out.cop(vec3(zx, zy, 0.0));
      out.stance(static_cast<int32_t>(schedule.phases()[static_cast<std::size_t>(schedule.phaseAt(t))].stance));
      if (err.empty()) err = service::checkComState(out);
    }
    ASSERT_EQ(err, "") << "tick " << k;
    ASSERT_TRUE(contact);
    stances += out.stance() != last;
    last = out.stance();
  }
  EXPECT_GE(stances, 4) << "the ticks went through single and double supports";
  EXPECT_EQ(count.total(), 0u) << count.new_calls << " operator new, " << count.malloc_calls << " malloc";
}

}  // namespace
}  // namespace walk::estimator
