#include <cmath>

#include <gtest/gtest.h>

#include "plant/plant.hpp"

namespace walk::sim {
namespace {

constexpr double kG = 9.81;

TEST(Plant, StandsStillHoldingTheStartPosture) {
  Plant plant;
  const double mg = plant.model().totalMass() * kG;
  JointCommand hold;
  hold.hold = true;
  double fz_sum = 0.0;
  int fz_n = 0;
  for (int k = 0; k < 2000; ++k) {
    plant.step(hold);
    const GroundTruth& t = plant.groundTruth();
    ASSERT_FALSE(t.fall) << "t = " << t.time;
    // Both soles span x in [-0.12, 0.12], y in [-0.17, 0.17] (centres at +-0.10, 0.14 wide).
    if (t.time > 0.2) {
      ASSERT_LT(std::abs(t.cop.x()), 0.12) << "t = " << t.time;
      ASSERT_LT(std::abs(t.cop.y()), 0.17) << "t = " << t.time;
      fz_sum += t.normal_force;
      ++fz_n;
    }
  }
  EXPECT_EQ(plant.tick(), 2000u);
  EXPECT_NEAR(plant.time(), 2.0, 1e-9);
  const GroundTruth& t = plant.groundTruth();
  EXPECT_NEAR(t.normal_force, mg, 0.01 * mg);
  EXPECT_NEAR(fz_sum / fz_n, mg, 0.01 * mg);
  EXPECT_NEAR(t.com_position.z(), 0.80, 0.006);
  EXPECT_LT(t.com_velocity.norm(), 1e-3);
  EXPECT_LT(t.trunk_tilt, 0.01);
  // Sensors: standing IMU measures +g up, ankle sensors carry the weight above the feet.
  const Sensors& s = plant.sensors();
  EXPECT_LT((s.imu_linear_acceleration - Eigen::Vector3d(0, 0, kG)).norm(), 0.05);
  EXPECT_LT(s.imu_angular_velocity.norm(), 1e-3);
  const double feet = (1.3) * 2 * kG;  // foot bodies below the sensors
  EXPECT_NEAR(s.ankle_left.force.z() + s.ankle_right.force.z(), mg - feet, 0.01 * mg);
  EXPECT_NEAR(s.ankle_left.force.z(), s.ankle_right.force.z(), 0.02 * mg);
  std::printf("standing: %.2f x real time (%.3f s wall, %.3f s cpu per simulated s), integrator steps %ld\n",
              plant.realTimeFactor(), plant.wallTimePerSimSecond(), plant.cpuTimePerSimSecond(),
              plant.integratorSteps());
}

TEST(Plant, SystemCoMMatchesRobotModelKinematics) {
  Plant plant;
  JointCommand hold;
  hold.hold = true;
  robot::RobotModel model(robot::loadRobotConfig(plant.config().robot_config));
  for (int k = 0; k < 50; ++k) plant.step(hold);
  const GroundTruth& t = plant.groundTruth();
  model.setState(t.q, t.v);
  EXPECT_LT((plant.systemCom() - model.comPosition()).norm(), 1e-9);
  EXPECT_LT((t.com_velocity - model.comVelocity()).norm(), 1e-9);
}

TEST(Plant, ImpulsePushChangesCoMVelocityByMvOverm) {
  Plant plant;
  const double m = plant.model().totalMass();
  Perturbation p;
  p.model = PerturbationModel::Impulse;
  p.mass = 0.05 * m;
  p.direction = 1;
  p.time = 0.5;
  p.duration = 0.01;
  p.speed = std::sqrt(2 * kG * 0.5);
  plant.schedulePerturbation(p);
  JointCommand hold;
  hold.hold = true;
  while (plant.time() < p.time - 1e-9) plant.step(hold);
  const double vy0 = plant.groundTruth().com_velocity.y();
  while (plant.time() < p.time + p.duration - 1e-9) plant.step(hold);
  const double dvy = plant.groundTruth().com_velocity.y() - vy0;
  const double expected = p.mass * p.speed / m;
  EXPECT_NEAR(dvy, expected, 0.05 * expected);
  EXPECT_NEAR(plant.perturbations()[0].impulse.y(), p.mass * p.speed, 1e-9);
}

TEST(Plant, ImpactorTransfersMomentumToTheRobot) {
  PlantConfig c;
  c.impactor_mass = 0.05 * 58.0;
  Plant plant(c);
  const double m = plant.model().totalMass();
  Perturbation p;
  p.model = PerturbationModel::Impactor;
  p.mass = c.impactor_mass;
  p.direction = -1;
  p.time = 0.5;
  plant.schedulePerturbation(p);
  JointCommand hold;
  hold.hold = true;
  while (plant.time() < p.time - 0.06) plant.step(hold);
  const Eigen::Vector3d p0 = plant.robotMomentum();
  // Flies toward -y at v until it hits the trunk.
  while (plant.time() < p.time - 0.04) plant.step(hold);
  EXPECT_NEAR(plant.impactorVelocity().y(), -p.speed, 1e-6);
  // Step until the impactor's velocity stops changing (contact over).
  Eigen::Vector3d v_prev = plant.impactorVelocity();
  bool touched = false;
  double t_touch = 0.0;
  for (int k = 0; k < 300; ++k) {
    plant.step(hold);
    const Eigen::Vector3d v = plant.impactorVelocity();
    const bool changing = (v - v_prev).norm() > 1e-6;
    v_prev = v;
    if (changing && !touched) t_touch = plant.time();
    if (changing) touched = true;
    if (touched && !changing) break;
  }
  const double contact_time = plant.time() - t_touch;
  ASSERT_TRUE(touched);
  const PerturbationReport& r = plant.perturbations()[0];
  EXPECT_TRUE(r.started);
  // Momentum given to the robot = momentum lost by the impactor: between M v (plastic) and
  // 2 M v (elastic), toward -y.
  EXPECT_LT(r.impulse.y(), -0.9 * p.mass * p.speed);
  EXPECT_GT(r.impulse.y(), -2.0 * p.mass * p.speed);
  const Eigen::Vector3d dp = plant.robotMomentum() - p0;
  // The robot gains that momentum less what the ground friction takes back during the contact
  // (tens of ms with compliant contact): same sign, at least 60 %.
  EXPECT_LT(dp.y(), 0.6 * r.impulse.y());
  EXPECT_GT(dp.y(), 1.05 * r.impulse.y());
  std::printf("impactor %.1f kg at %.2f m/s: impulse %.2f N s (M v = %.2f), contact %.3f s, robot dp %.2f N s, dv_com %.3f m/s\n",
              p.mass, p.speed, r.impulse.y(), p.mass * p.speed, contact_time, dp.y(), dp.y() / m);
}

TEST(Plant, ImuNoiseIsSeededGaussian) {
  PlantConfig c;
  c.imu_gyro_noise = 0.01;
  c.imu_accel_noise = 0.05;
  c.seed = 7;
  Plant a(c), b(c);
  c.seed = 8;
  Plant other(c);
  c.imu_gyro_noise = 0.0;
  c.imu_accel_noise = 0.0;
  Plant clean(c);  // noise does not touch the dynamics: clean is the same motion
  JointCommand hold;
  hold.hold = true;
  double sum = 0, sum2 = 0;
  const int n = 400;
  bool differs = false;
  for (int k = 0; k < n; ++k) {
    a.step(hold);
    b.step(hold);
    other.step(hold);
    clean.step(hold);
    ASSERT_EQ(a.sensors().imu_angular_velocity, b.sensors().imu_angular_velocity);
    differs |= a.sensors().imu_angular_velocity != other.sensors().imu_angular_velocity;
    const double w = a.sensors().imu_linear_acceleration.x() - clean.sensors().imu_linear_acceleration.x();
    sum += w;
    sum2 += w * w;
  }
  EXPECT_TRUE(differs);
  const double mean = sum / n;
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.05, 0.01);
}

TEST(Plant, RejectsBadCommandSizes) {
  Plant plant;
  JointCommand c;
  c.q_ref.assign(3, 0.0);
  EXPECT_THROW(plant.step(c), std::invalid_argument);
}

}  // namespace
}  // namespace walk::sim
