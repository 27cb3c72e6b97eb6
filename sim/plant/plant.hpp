#pragma once
// Simbody plant of the robot: compliant foot contact on a flat ground (normal +z), joint servos
// inside the plant (tau = tau_ff + Kp (q_ref - q) + Kd (qd_ref - qd), saturated at the URDF
// effort limits), perturbations (impulse or impactor body), sensors and ground truth.
// Stepped in lockstep: one step(command) advances dt = 1 ms.
// Setup-only: constructor, reset, schedulePerturbation. Loop: step and the getters.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "common/lipm/plant_period.hpp"
#include "common/robot/robot_config.hpp"
#include "common/robot/robot_model.hpp"

namespace walk::sim {

/// Servo references for every joint, in the plant's joint order (jointNames()), for the tick
/// [t, t + dt] that step() advances: the position reference is q_ref + qd_ref (time - t).
struct JointCommand {
  std::vector<double> q_ref;   ///< [rad] at the start of the tick
  std::vector<double> qd_ref;  ///< [rad/s]
  std::vector<double> tau_ff;  ///< [N m]
  bool hold = false;           ///< true: ignore the rest, hold the posture of reset() with no feed-forward
};

/// Force [N] and torque [N m], world axes.
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

/// What a real robot measures.
struct Sensors {
  std::uint64_t tick = 0;
  double time = 0.0;                                       ///< [s]
  Eigen::VectorXd q;                                       ///< [rad] joint encoders
  Eigen::VectorXd qd;                                      ///< [rad/s]
  Eigen::Quaterniond imu_orientation = Eigen::Quaterniond::Identity();  ///< world <- IMU (trunk)
  Eigen::Vector3d imu_angular_velocity = Eigen::Vector3d::Zero();       ///< [rad/s] IMU frame
  Eigen::Vector3d imu_linear_acceleration = Eigen::Vector3d::Zero();    ///< [m/s^2] specific force, IMU frame
  /// Wrench the foot applies to the leg at the ankle sensor (ankle frame origin), world axes
  /// (the ground reaction minus the foot's own weight and inertia; +z when standing).
  Wrench ankle_left;
  Wrench ankle_right;
};

/// Exact state for evaluation; controllers must not read it.
struct GroundTruth {
  std::uint64_t tick = 0;
  double time = 0.0;
  Eigen::VectorXd q;  ///< RobotModel convention: [p, quat wxyz, joints]
  Eigen::VectorXd v;  ///< RobotModel convention: [w, v, joint rates], world axes
  Eigen::Vector3d com_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d cop = Eigen::Vector3d::Zero();  ///< CoP of the ground contact forces, z = 0
  double normal_force = 0.0;                      ///< [N] total vertical ground force
  double normal_force_left = 0.0;                 ///< [N] on the left foot
  double normal_force_right = 0.0;
  bool fall = false;         ///< latched: CoM z < 0.5 m, trunk tilt > 45 deg, or a non-foot ground contact
  double trunk_tilt = 0.0;   ///< [rad] angle between trunk z and world z
};

enum class PerturbationModel { Impulse, Impactor };

/// A push on the trunk along a horizontal world direction, applied on the trunk's side facing
/// away from it: (0, 1, 0) pushes toward +y from the -y side, (1, 0, 0) toward +x from behind.
struct Perturbation {
  PerturbationModel model = PerturbationModel::Impulse;
  double mass = 0.0;      ///< [kg] M
  /// World, unit (|d| = 1 within 1e-6), horizontal (|d.z| <= 1e-6).
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();
  double time = 2.5;      ///< [s] start of the impulse, or the impactor's nominal contact time
  double duration = 0.02; ///< [s] impulse only: F = M v / duration during [time, time + duration)
  double speed = 3.1321;  ///< [m/s] v, default sqrt(2 g 0.5)
  /// Impulse: application point in the trunk frame; NaN x picks the trunk side at mid-height.
  Eigen::Vector3d point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

/// What a perturbation did, updated each tick.
struct PerturbationReport {
  Perturbation request;
  bool started = false;
  bool finished = false;
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();  ///< [N s] transferred to the robot so far
};

struct PlantConfig {
  std::string robot_config = robot::defaultRobotConfigPath();
  double dt = kPlantPeriod;          ///< [s] per step()
  double accuracy = 1e-3;            ///< CPodes relative accuracy
  double contact_stiffness = 5e7;    ///< [Pa] Hertz stiffness of soles and ground
  /// [s/m] Hunt-Crossley; 10 left a lightly damped contact mode ringing after each touchdown
  /// (4-5x more integrator steps while stepping in place).
  double contact_dissipation = 100.0;
  double static_friction = 0.9;
  double dynamic_friction = 0.8;
  /// [m/s] stiction-to-sliding transition; 1e-3 made single support 5-10x slower (the
  /// stance foot under yaw/shear loads made CPodes fail error tests) for no visible foot creep.
  double transition_velocity = 1e-2;
  double sphere_radius = 0.01;       ///< [m] sole corner spheres
  bool sole_edge_midpoints = false;  ///< 8 spheres per sole instead of 4
  /// Servo gains per joint [N m/rad], [N m s/rad]; empty: defaultGains() of each effort limit.
  std::vector<double> kp;
  std::vector<double> kd;
  /// Impactor body mass [kg]; > 0 adds the body (its mass is fixed at construction).
  double impactor_mass = 0.0;
  double impactor_radius = 0.1;      ///< [m]
  double impact_dissipation = 0.3;   ///< [s/m] Hunt-Crossley of the trunk and impactor spheres
  double imu_gyro_noise = 0.0;       ///< [rad/s] standard deviation
  double imu_accel_noise = 0.0;      ///< [m/s^2]
  double imu_orientation_noise = 0.0;///< [rad] small-angle standard deviation
  std::uint32_t seed = 1;
};

class Plant {
 public:
  explicit Plant(const PlantConfig& config = PlantConfig());
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  /// Puts the robot at configuration q (RobotModel convention) at rest, t = 0; the servos hold q.
  void reset(const Eigen::VectorXd& q);
  /// reset() to the start posture of the robot config.
  void resetToStart();

  /// Advances dt with `command` held on the servos. Throws std::invalid_argument on wrong sizes.
  void step(const JointCommand& command);

  void schedulePerturbation(const Perturbation& p);
  const std::vector<PerturbationReport>& perturbations() const;

  const Sensors& sensors() const;
  const GroundTruth& groundTruth() const;
  const std::vector<std::string>& jointNames() const;
  int numJoints() const;
  const robot::RobotModel& model() const;  ///< kinematics model of the same URDF
  const PlantConfig& config() const;
  /// CoM of the Simbody plant system (not via RobotModel).
  Eigen::Vector3d systemCom() const;
  /// Robot-only linear momentum [kg m/s].
  Eigen::Vector3d robotMomentum() const;
  /// Impactor position and velocity (world); zeros without an impactor.
  Eigen::Vector3d impactorPosition() const;
  Eigen::Vector3d impactorVelocity() const;

  double time() const;
  std::uint64_t tick() const;
  /// Wall-clock seconds spent in step() per simulated second, and its inverse.
  double wallTimePerSimSecond() const;
  double realTimeFactor() const;
  /// CPU seconds of the stepping thread per simulated second (insensitive to other load).
  double cpuTimePerSimSecond() const;
  /// Integrator statistics since reset: internal steps taken and failed error tests.
  long integratorSteps() const;
  long integratorErrorTestFailures() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Default servo gains for a joint of the given effort limit [N m].
void defaultGains(double effort, double& kp, double& kd);

}  // namespace walk::sim
