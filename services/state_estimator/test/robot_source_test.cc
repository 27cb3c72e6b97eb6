// The robot estimator source against the Simbody plant's ground truth (an independent
// computation: Simbody's own body positions and velocities), on a robot that sways after a push.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/plant/plant.hpp"
#include "common/service/convert.hpp"
#include "services/state_estimator/robot_source.hpp"

namespace walk::estimator {
namespace {

using service::vec3;

msg::Vec3 m3(const Eigen::Vector3d& v) { return vec3(v.x(), v.y(), v.z()); }

msg::PlantState toMsg(const sim::Sensors& s) {
  msg::PlantState m;
  m.tick(s.tick);
  m.time(s.time);
  for (int j = 0; j < s.q.size(); ++j) {
    m.q().push_back(s.q(j));
    m.qd().push_back(s.qd(j));
  }
  msg::Quat q;
  q.w(s.imu_orientation.w());
  q.x(s.imu_orientation.x());
  q.y(s.imu_orientation.y());
  q.z(s.imu_orientation.z());
  m.imu_orientation(q);
  m.imu_angular_velocity(m3(s.imu_angular_velocity));
  m.imu_linear_acceleration(m3(s.imu_linear_acceleration));
  msg::Wrench l, r;
  l.force(m3(s.ankle_left.force));
  l.torque(m3(s.ankle_left.torque));
  r.force(m3(s.ankle_right.force));
  r.torque(m3(s.ankle_right.torque));
  m.ankle_left(l);
  m.ankle_right(r);
  return m;
}

TEST(RobotComSource, MatchesGroundTruthWhileSwayingAfterAPush) {
  sim::Plant plant;
  plant.resetToStart();
  sim::Perturbation p;
  p.mass = 0.02 * plant.model().totalMass();
  p.time = 0.2;
  p.duration = 0.01;
  plant.schedulePerturbation(p);
  RobotComSource src(robot::loadRobotConfig(plant.config().robot_config));
  sim::JointCommand hold;
  hold.hold = true;
  double e_pos = 0, e_vel = 0, e_cop = 0, max_vy = 0;
  int n = 0;
  for (int k = 0; k < 1000; ++k) {
    msg::ComState out;
    ASSERT_EQ(src(toMsg(plant.sensors()), out), "") << "tick " << k;
    const sim::GroundTruth& g = plant.groundTruth();
    const Eigen::Vector3d c(out.com_position().x(), out.com_position().y(), out.com_position().z());
    const Eigen::Vector3d v(out.com_velocity().x(), out.com_velocity().y(), out.com_velocity().z());
    const bool in_push = g.time >= 0.2 && g.time < 0.25;
    if (k > 20 && !in_push) {
      e_pos = std::max(e_pos, (c - g.com_position).norm());
      e_vel = std::max(e_vel, (v - g.com_velocity).norm());
      e_cop = std::max(e_cop, std::hypot(out.cop().x() - g.cop.x(), out.cop().y() - g.cop.y()));
      ++n;
    }
    max_vy = std::max(max_vy, std::fabs(g.com_velocity.y()));
    plant.step(hold);
  }
  std::printf("max errors: CoM %.2f mm, velocity %.2f mm/s, CoP %.2f mm (CoM speed up to %.3f m/s)\n", 1e3 * e_pos,
              1e3 * e_vel, 1e3 * e_cop, max_vy);
  EXPECT_FALSE(plant.groundTruth().fall);
  EXPECT_GT(max_vy, 0.01);  // the push did move the robot
  EXPECT_LT(e_pos, 2e-3);
  EXPECT_LT(e_vel, 2e-2);
  EXPECT_LT(e_cop, 5e-3);
}

TEST(RobotComSource, RejectsAStateOfAnotherRobot) {
  RobotComSource src(robot::loadRobotConfig(robot::defaultRobotConfigPath()));
  msg::PlantState s;
  s.q({0.0, 0.0});
  s.qd({0.0, 0.0});
  msg::ComState out;
  const std::string err = src(s, out);
  EXPECT_NE(err.find("2 joint positions"), std::string::npos) << err;
  EXPECT_NE(err.find("robot model 12"), std::string::npos) << err;
}

}  // namespace
}  // namespace walk::estimator
