#pragma once
// Kinematics and dynamics of the robot for controllers (no contact). Built from the same
// RobotDescription and builder as the plant, so joint order and names agree.
//
// Conventions (world frame: x forward, y left, z up):
//   q = [base position p (3) [m], base orientation quaternion w x y z (4) world <- base, joints (nj)]
//   v = [base angular velocity (3) [rad/s], base linear velocity of the base origin (3) [m/s],
//        joint rates (nj)], both base velocities expressed in the world frame.
//   nq = 7 + nj, nv = 6 + nj. Spatial quantities are ordered [angular; linear].
// Setup-only: constructors, frameIndex. Loop-safe (no allocation once sized): everything else.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "common/robot/robot_config.hpp"
#include "common/robot/robot_description.hpp"

namespace walk::robot {

/// A wrench [torque (N m); force (N)] in world axes, applied at the origin of a frame.
struct FrameWrench {
  int frame = 0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
};

class RobotModel {
 public:
  explicit RobotModel(const RobotDescription& description);
  /// Loads the URDF named by `config` (ModelError on failure) and remembers the config.
  explicit RobotModel(const RobotConfig& config);
  ~RobotModel();
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;

  const RobotDescription& description() const;
  int nq() const;
  int nv() const;
  int numJoints() const;
  const std::vector<std::string>& jointNames() const;
  double totalMass() const;  ///< [kg]
  /// Setup-only. Throws ModelError naming the frame when absent.
  int frameIndex(const std::string& name) const;

  /// Sets the configuration and velocity (sizes nq, nv; the quaternion is normalized).
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  const Eigen::VectorXd& q() const;
  const Eigen::VectorXd& v() const;

  Eigen::Vector3d comPosition() const;  ///< [m] world
  Eigen::Vector3d comVelocity() const;  ///< [m/s] world
  /// CoM Jacobian, 3 x nv: comVelocity = J v.
  void comJacobian(Eigen::Matrix<double, 3, Eigen::Dynamic>& j) const;
  Eigen::Isometry3d framePose(int frame) const;  ///< world <- frame
  /// Frame Jacobian, 6 x nv, rows [angular; linear] of the frame origin, world axes.
  void frameJacobian(int frame, Eigen::Matrix<double, 6, Eigen::Dynamic>& j) const;
  /// d/dt(J) v for the frame (6), [angular; linear], world axes.
  Eigen::Matrix<double, 6, 1> frameBias(int frame) const;
  /// Joint-space mass matrix, nv x nv.
  void massMatrix(Eigen::MatrixXd& m) const;
  /// Inverse dynamics with gravity (g = 9.81 m/s^2, -z): generalized forces (nv) needed for
  /// accelerations `vd` (nv) with the external wrenches applied. tau.head(6) is the residual
  /// on the floating base (zero when the wrenches are consistent with vd).
  void inverseDynamics(const Eigen::VectorXd& vd, const std::vector<FrameWrench>& wrenches,
                       Eigen::VectorXd& tau) const;
  /// The centre of pressure of the whole model moving with accelerations `vd` (nv) from the
  /// current state, on the horizontal plane z = ground_z: the point of that plane about which the
  /// total contact wrench the motion needs (Newton-Euler of every body, gravity included) has no
  /// horizontal moment: what the paper's Fig. 2 calls the CoP "evaluated with the whole dynamical
  /// model". `lipm` is the approximation (1) on the same motion's CoM: c - (h / g) c_dd with
  /// h = c_z - ground_z and c_dd the CoM acceleration of the motion (total force / mass - g).
  /// Their difference is the motion's angular momentum and vertical CoM effects, which (1) omits.
  /// Throws ModelError if the motion needs an upward force under 1% of the weight (no meaningful
  /// CoP: near free fall).
  struct Cop {
    Eigen::Vector3d whole = Eigen::Vector3d::Zero();
    Eigen::Vector3d lipm = Eigen::Vector3d::Zero();
  };
  Cop wholeBodyCop(const Eigen::VectorXd& vd, double ground_z) const;
  /// The same without the exception, for the loop: false (and `out` unchanged) where
  /// wholeBodyCop throws.
  bool wholeBodyCop(const Eigen::VectorXd& vd, double ground_z, Cop& out) const;

  /// The start posture of the config as a full configuration: joints from the config, base
  /// upright and placed so that the two sole frames' mean is at the world origin (soles at z = 0).
  /// Requires the RobotConfig constructor.
  Eigen::VectorXd startConfiguration() const;
  /// Builds q from the joint angles with the base placed as in startConfiguration.
  Eigen::VectorXd standingConfiguration(const Eigen::VectorXd& joints) const;
  const RobotConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace walk::robot
