#pragma once
// The estimator's source for the multibody robot: CoM state from joint encoders, the trunk IMU
// and the ankle force/torque sensors, never from ground truth.
//
//   base orientation  the IMU orientation times the fixed IMU-in-base rotation; base angular
//                     velocity the gyro rotated into the world;
//   base position     kinematics anchored on the feet in contact (ankle vertical force above a
//                     threshold, with hysteresis), weighted by their vertical forces; a foot's
//                     anchor is its sole position (on the flat floor, z = 0) estimated from the
//                     other foot at its touchdown; at the first sample both feet are on the
//                     ground, soles centred on the origin (the start posture's convention);
//   base velocity     the one that keeps the anchored soles still;
//   CoM               RobotModel's CoM and CoM Jacobian at that configuration, complementary
//                     filtered (position predicted with the filtered velocity);
//   CoM acceleration  sum of the ground reactions (ankle forces plus the feet's weight) / m - g,
//                     low-pass filtered;
//   CoP               moment of the ground reactions about the origin / vertical force;
//   stance            touchdowns and lift-offs from the same forces, with lighter thresholds.
// Setup-only: constructor. Loop-safe: operator() (no allocation once sized).

#include <string>

#include <Eigen/Dense>

#include "common/robot/robot_config.hpp"
#include "common/robot/robot_model.hpp"
#include "walk_types.h"

namespace walk::estimator {

struct RobotSourceSettings {
  double contact_on = 60.0;      ///< [N] ankle vertical force above which a foot is in contact
  double contact_off = 30.0;     ///< [N] below which it is not
  /// Touchdown and lift-off as published (ComState.stance): a foot touches the ground once its
  /// vertical force (ankle sensor plus the foot's weight: about 0-5 N in the air, its inertia)
  /// exceeds touch_on, and leaves it below touch_off. Lighter than the anchoring's thresholds
  /// above: a touchdown is seen within a few ms of the first load, before the foot carries weight.
  double touch_on = 10.0;        ///< [N]
  double touch_off = 5.0;        ///< [N]
  double position_filter = 0.0;  ///< [s] time constant of the CoM position correction (0: none)
  double velocity_filter = 0.002;///< [s] CoM velocity low-pass (0: none)
  double acceleration_filter = 0.005;  ///< [s] CoM acceleration low-pass (0: none)
  double gravity = 9.81;
};

class RobotComSource {
 public:
  /// Setup-only. Throws robot::ModelError for a bad robot config.
  explicit RobotComSource(const robot::RobotConfig& config, const RobotSourceSettings& settings = {});
  /// One plant state -> CoM position, velocity, acceleration, measured CoP and the stance seen
  /// by the force sensors. Returns "" or the reason (wrong joint count, NaN). Loop-safe.
  std::string operator()(const msg::PlantState& s, msg::ComState& out);

  /// The estimated configuration and velocity (RobotModel conventions) of the last sample.
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  const robot::RobotModel& model() const { return model_; }

 private:
  robot::RobotModel model_;
  RobotSourceSettings st_;
  int sole_[2] = {0, 0}, ankle_[2] = {0, 0};
  double foot_mass_[2] = {0, 0};
  Eigen::Isometry3d ankle_to_foot_com_[2];  // translation: foot CoM in the ankle frame
  Eigen::Matrix3d imu_in_base_ = Eigen::Matrix3d::Identity();
  Eigen::VectorXd q_, v_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jf_;
  Eigen::Vector3d anchor_[2];
  bool contact_[2] = {true, true};
  bool touch_[2] = {true, true};   // touching the ground (ComState.stance)
  bool first_ = true;
  double last_time_ = 0.0;
  Eigen::Vector3d base_ = Eigen::Vector3d::Zero(), base_vel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_ = Eigen::Vector3d::Zero(), com_vel_ = Eigen::Vector3d::Zero(),
                  com_acc_ = Eigen::Vector3d::Zero();
};

}  // namespace walk::estimator
