#pragma once
// Robot description read from URDF: the kinematic tree with welded (fixed-joint) links merged into
// their parents. Plain data (Eigen), no urdfdom or Simbody types, so every consumer shares it.

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace walk::robot {

/// Thrown for a missing, malformed or physically impossible robot description.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class JointType { Floating, Revolute, Continuous, Prismatic };

/// Position [rad or m], velocity [rad/s or m/s] and effort [N m or N] limits from URDF <limit>.
struct JointLimits {
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;
  double effort = 0.0;
};

/// One rigid body of the merged tree. Body 0 is the floating root; body i > 0 is moved by joint
/// i - 1 relative to its parent body.
struct BodyDescription {
  std::string name;                        ///< URDF link that owns the body frame
  int parent = -1;                         ///< index of the parent body, -1 for the root
  std::string joint;                       ///< URDF joint name ("" for the root)
  JointType type = JointType::Floating;
  Eigen::Isometry3d parent_to_joint = Eigen::Isometry3d::Identity();  ///< body frame in parent at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                    ///< unit joint axis, body frame
  JointLimits limits;
  double mass = 0.0;                                    ///< [kg], merged links included
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        ///< [m] centre of mass in the body frame
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();  ///< [kg m^2] about the CoM, body axes
  std::vector<std::string> links;                       ///< URDF links merged into this body
};

/// Every URDF link as a frame fixed on a body (welded links included).
struct FrameDescription {
  std::string name;
  int body = 0;
  Eigen::Isometry3d body_to_frame = Eigen::Isometry3d::Identity();  ///< frame pose in the body frame
};

/// A URDF <collision> box, placed on a body.
struct CollisionBox {
  std::string link;
  int body = 0;
  Eigen::Isometry3d body_to_box = Eigen::Isometry3d::Identity();  ///< box centre pose in the body frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();                 ///< [m] full edge lengths
};

/// A URDF <visual> geometry (or the link's <collision> geometry where it has no visual), placed
/// on a link: for drawing the robot. Sizes are full extents, in the shape's frame: a box's edge
/// lengths; a cylinder's (2 r, 2 r, length) along its z axis; a sphere's (2 r, 2 r, 2 r).
struct VisualShape {
  enum class Kind { Box, Cylinder, Sphere };
  Kind kind = Kind::Box;
  std::string link;
  Eigen::Isometry3d link_to_shape = Eigen::Isometry3d::Identity();  ///< shape centre pose in the link frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();                   ///< [m]
};

struct RobotDescription {
  std::string name;
  std::vector<BodyDescription> bodies;
  std::vector<FrameDescription> frames;
  std::vector<CollisionBox> boxes;
  std::vector<VisualShape> visuals;  ///< boxes, cylinders and spheres; meshes are left out

  int numJoints() const { return static_cast<int>(bodies.size()) - 1; }
  double totalMass() const;
  /// Index into `frames`; throws ModelError naming the frame when absent.
  int frameIndex(const std::string& name) const;
  /// Index of the joint (body index - 1); throws ModelError naming the joint when absent.
  int jointIndex(const std::string& name) const;
  /// The collision box of `link`; throws ModelError when the link has none.
  const CollisionBox& collisionBox(const std::string& link) const;
};

/// Parses and validates a URDF file. Throws ModelError for a missing file, a parse error, a
/// negative mass, an inertia that is not positive semi-definite or breaks the triangle
/// inequality, a massless moving body, or an unsupported joint type; the message names the link.
RobotDescription loadUrdfFile(const std::string& path);

/// As loadUrdfFile, from URDF text; `source` names it in error messages.
RobotDescription parseUrdf(const std::string& xml, const std::string& source);

}  // namespace walk::robot
