#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sim/plant/plant.hpp"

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
  p.direction = Eigen::Vector3d::UnitY();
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

// An impulse push of M = 5% of the robot at v = sqrt(2 g 0.5) for 10 ms toward `direction`, on
// the robot standing with the servos holding: the robot's linear momentum [kg m/s] before the
// push minus after it, with the request and its report.
struct ImpulseRun {
  Perturbation request;
  PerturbationReport report;
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();
};

ImpulseRun runImpulsePush(const Eigen::Vector3d& direction) {
  Plant plant;
  ImpulseRun run;
  Perturbation& p = run.request;
  p.model = PerturbationModel::Impulse;
  p.mass = 0.05 * plant.model().totalMass();
  p.direction = direction;
  p.time = 0.5;
  p.duration = 0.01;
  p.speed = std::sqrt(2 * kG * 0.5);
  plant.schedulePerturbation(p);
  JointCommand hold;
  hold.hold = true;
  while (plant.time() < p.time - 1e-9) plant.step(hold);
  const Eigen::Vector3d p0 = plant.robotMomentum();
  while (plant.time() < p.time + p.duration - 1e-9) plant.step(hold);
  run.dp = plant.robotMomentum() - p0;
  run.report = plant.perturbations()[0];
  return run;
}

TEST(Plant, ImpulsePushTowardPlusXChangesMomentumByMv) {
  const ImpulseRun r = runImpulsePush(Eigen::Vector3d::UnitX());
  const double mv = r.request.mass * r.request.speed;
  // The ground friction takes a little back during the 10 ms; the lateral test allows 5 % too.
  EXPECT_NEAR(r.dp.x(), mv, 0.05 * mv);
  EXPECT_LT(std::abs(r.dp.y()), 0.02 * mv);
  EXPECT_NEAR(r.report.impulse.x(), mv, 1e-9);
  EXPECT_EQ(r.report.impulse.y(), 0.0);
  std::printf("+x impulse: M v = %.3f N s, robot dp = (%.3f, %.3f, %.3f) N s\n", mv, r.dp.x(), r.dp.y(), r.dp.z());
}

TEST(Plant, ImpulsePushTowardMinusXChangesMomentumByMinusMv) {
  const ImpulseRun r = runImpulsePush(-Eigen::Vector3d::UnitX());
  const double mv = r.request.mass * r.request.speed;
  EXPECT_NEAR(r.dp.x(), -mv, 0.05 * mv);
  EXPECT_LT(std::abs(r.dp.y()), 0.02 * mv);
  EXPECT_NEAR(r.report.impulse.x(), -mv, 1e-9);
  EXPECT_EQ(r.report.impulse.y(), 0.0);
  std::printf("-x impulse: M v = %.3f N s, robot dp = (%.3f, %.3f, %.3f) N s\n", mv, r.dp.x(), r.dp.y(), r.dp.z());
}

// The impactor of 5% of 58 kg launched toward `direction` at the trunk of the robot standing with
// the servos holding, stepped until the contact is over.
struct ImpactorRun {
  Perturbation request;
  PerturbationReport report;
  Eigen::Vector3d launch_velocity = Eigen::Vector3d::Zero();  ///< 10 ms after the launch
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();  ///< robot momentum change over the contact
  bool touched = false;
  double contact_time = 0.0;
  double robot_mass = 0.0;
};

ImpactorRun runImpactor(const Eigen::Vector3d& direction) {
  PlantConfig c;
  c.impactor_mass = 0.05 * 58.0;
  Plant plant(c);
  ImpactorRun run;
  run.robot_mass = plant.model().totalMass();
  Perturbation& p = run.request;
  p.model = PerturbationModel::Impactor;
  p.mass = c.impactor_mass;
  p.direction = direction;
  p.time = 0.5;
  plant.schedulePerturbation(p);
  JointCommand hold;
  hold.hold = true;
  while (plant.time() < p.time - 0.06) plant.step(hold);
  const Eigen::Vector3d p0 = plant.robotMomentum();
  while (plant.time() < p.time - 0.04) plant.step(hold);
  run.launch_velocity = plant.impactorVelocity();
  // Step until the impactor's velocity stops changing (contact over).
  Eigen::Vector3d v_prev = plant.impactorVelocity();
  double t_touch = 0.0;
  for (int k = 0; k < 300; ++k) {
    plant.step(hold);
    const Eigen::Vector3d v = plant.impactorVelocity();
    const bool changing = (v - v_prev).norm() > 1e-6;
    v_prev = v;
    if (changing && !run.touched) t_touch = plant.time();
    if (changing) run.touched = true;
    if (run.touched && !changing) break;
  }
  run.contact_time = plant.time() - t_touch;
  run.report = plant.perturbations()[0];
  run.dp = plant.robotMomentum() - p0;
  return run;
}

TEST(Plant, ImpactorTransfersMomentumToTheRobot) {
  const ImpactorRun run = runImpactor(-Eigen::Vector3d::UnitY());
  const Perturbation& p = run.request;
  const PerturbationReport& r = run.report;
  // Flies toward -y at v until it hits the trunk.
  EXPECT_NEAR(run.launch_velocity.y(), -p.speed, 1e-6);
  ASSERT_TRUE(run.touched);
  EXPECT_TRUE(r.started);
  // Momentum given to the robot = momentum lost by the impactor: between M v (plastic) and
  // 2 M v (elastic), toward -y.
  EXPECT_LT(r.impulse.y(), -0.9 * p.mass * p.speed);
  EXPECT_GT(r.impulse.y(), -2.0 * p.mass * p.speed);
  const Eigen::Vector3d& dp = run.dp;
  // The robot gains that momentum less what the ground friction takes back during the contact
  // (tens of ms with compliant contact): same sign, at least 60 %.
  EXPECT_LT(dp.y(), 0.6 * r.impulse.y());
  EXPECT_GT(dp.y(), 1.05 * r.impulse.y());
  std::printf("impactor %.1f kg at %.2f m/s: impulse %.2f N s (M v = %.2f), contact %.3f s, robot dp %.2f N s, dv_com %.3f m/s\n",
              p.mass, p.speed, r.impulse.y(), p.mass * p.speed, run.contact_time, dp.y(), dp.y() / run.robot_mass);
}

TEST(Plant, ImpactorTowardPlusXComesFromBehindAndTransfersMomentumAlongPlusX) {
  const ImpactorRun run = runImpactor(Eigen::Vector3d::UnitX());
  const Perturbation& p = run.request;
  const PerturbationReport& r = run.report;
  const double mv = p.mass * p.speed;
  // Flies toward +x at v, level, until it hits the trunk from behind.
  EXPECT_LT((run.launch_velocity - Eigen::Vector3d(p.speed, 0, 0)).norm(), 1e-6);
  ASSERT_TRUE(run.touched);
  EXPECT_TRUE(r.started);
  EXPECT_GT(r.impulse.x(), 0.9 * mv);
  EXPECT_LT(r.impulse.x(), 2.0 * mv);
  EXPECT_LT(std::abs(r.impulse.y()), 0.05 * mv);
  const Eigen::Vector3d& dp = run.dp;
  EXPECT_GT(dp.x(), 0.6 * r.impulse.x());
  EXPECT_LT(dp.x(), 1.05 * r.impulse.x());
  EXPECT_LT(std::abs(dp.y()), 0.05 * mv);
  std::printf("impactor toward +x: impulse (%.2f, %.2f, %.2f) N s (M v = %.2f), contact %.3f s, robot dp (%.2f, %.2f) N s\n",
              r.impulse.x(), r.impulse.y(), r.impulse.z(), mv, run.contact_time, dp.x(), dp.y());
}

TEST(Plant, RefusesAPushDirectionThatIsNotAHorizontalUnitVector) {
  Plant plant;
  struct Case {
    Eigen::Vector3d direction;
    const char* named;  // how the error must name the value
  };
  const Case bad[] = {
      {Eigen::Vector3d(0, 0, 1), "(0, 0, 1)"},
      {Eigen::Vector3d(0.6, 0, 0.8), "(0.6, 0, 0.8)"},
      {Eigen::Vector3d(1, 1, 0), "(1, 1, 0)"},
      {Eigen::Vector3d(0, 0, 0), "(0, 0, 0)"},
      {Eigen::Vector3d(std::nan(""), 0, 0), "(nan, 0, 0)"},
  };
  for (const Case& c : bad) {
    Perturbation p;
    p.mass = 2.9;
    p.direction = c.direction;
    try {
      plant.schedulePerturbation(p);
      ADD_FAILURE() << "accepted direction " << c.named;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("Perturbation::direction = ") + c.named), std::string::npos) << what;
      EXPECT_NE(what.find("horizontal unit vector"), std::string::npos) << what;
    }
  }
  EXPECT_TRUE(plant.perturbations().empty());
  Perturbation diagonal;
  diagonal.mass = 2.9;
  diagonal.direction = Eigen::Vector3d(0.6, -0.8, 0);
  EXPECT_NO_THROW(plant.schedulePerturbation(diagonal));
  EXPECT_EQ(plant.perturbations().size(), 1u);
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
