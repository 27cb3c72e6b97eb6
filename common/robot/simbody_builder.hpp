#pragma once
// The one RobotDescription -> Simbody builder, shared by the plant (with contact and servos) and
// by RobotModel (kinematics and dynamics only), so both have the same bodies and joint order.

#include <vector>

#ifdef NDEBUG
#error "Simbody 3.7 headers need NDEBUG undefined here: link the walk_simbody target"
#endif
#include <Simbody.h>

#include "common/robot/robot_description.hpp"

namespace walk::robot {

/// Simbody handles of a robot built into a matter subsystem.
struct SimbodyRobot {
  std::vector<SimTK::MobilizedBodyIndex> mobods;  ///< one per RobotDescription body
  SimTK::QIndex root_q;                           ///< first q of the Free root (quaternion w x y z, then position)
  SimTK::UIndex root_u;                           ///< first u of the root ([angular; linear], Ground frame)
  std::vector<SimTK::QIndex> joint_q;             ///< q index of joint j (valid after realizeTopology)
  std::vector<SimTK::UIndex> joint_u;             ///< u index of joint j
};

/// Adds the robot to `matter`: a Free mobilizer for the root, Pin (revolute, continuous) or Slider
/// (prismatic) for each joint, mass properties re-expressed about each body origin. Indices in the
/// returned struct are filled by `fillIndices` once the system's topology is realized.
SimbodyRobot addRobot(const RobotDescription& d, SimTK::SimbodyMatterSubsystem& matter);

/// Reads the q/u indices of each mobilizer; call after `system.realizeTopology()`.
void fillIndices(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state,
                 SimbodyRobot& robot);

/// Simbody mass properties (inertia about the body origin) of a described body.
SimTK::MassProperties massProperties(const BodyDescription& b);

inline SimTK::Transform toTransform(const Eigen::Isometry3d& x) {
  const Eigen::Matrix3d& r = x.linear();
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r(i, j);
  const Eigen::Vector3d p = x.translation();
  return SimTK::Transform(SimTK::Rotation(m, true), SimTK::Vec3(p.x(), p.y(), p.z()));
}

inline SimTK::Vec3 toVec3(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d toEigen(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }
inline Eigen::Matrix3d toEigen(const SimTK::Rotation& r) {
  Eigen::Matrix3d m;
  const SimTK::Mat33& a = r.asMat33();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = a(i, j);
  return m;
}
inline Eigen::Isometry3d toEigen(const SimTK::Transform& x) {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.linear() = toEigen(x.R());
  e.translation() = toEigen(x.p());
  return e;
}

}  // namespace walk::robot
